srl_add_test(host_test
  SOURCES config_schema_test.cc plugin_registry_test.cc suggest_test.cc checkpoint_test.cc
          policy_server_test.cc run_directory_test.cc run_files_test.cc trainer_state_test.cc fenced_array_test.cc
  LIBRARIES srl_host)
add_dependencies(host_test srl_classic srl_ppo test_wrong_major test_newer_minor test_older_minor test_no_entry test_bad_env
  test_unresolved test_shadowing)

# what the tests that drive the binary share, compiled once rather than into each of them
add_library(srl_cli_runner STATIC cli_runner.cc)
target_compile_definitions(srl_cli_runner PRIVATE SRL_CLI_PATH="$<TARGET_FILE:safe-rl-bench>")
target_compile_options(srl_cli_runner PRIVATE ${SRL_TEST_COMPILE_OPTIONS})
target_link_libraries(srl_cli_runner PUBLIC nlohmann_json::nlohmann_json)

srl_add_test(cli_test SOURCES cli_test.cc LIBRARIES srl_cli_runner srl::sdk)
add_dependencies(cli_test safe-rl-bench srl_classic srl_ppo test_bad_env test_bad_spec test_wrong_major test_older_minor)

srl_add_test(pipeline_test SOURCES pipeline_test.cc LIBRARIES srl_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(pipeline_test safe-rl-bench srl_classic srl_ppo srl_focops srl_cpo srl_mujoco)

# the learning regressions and the crash sweep: the normal pass runs them, the sanitizer
# pass (SRL_BUILD_SLOW_TESTS=OFF) does not build them
if(SRL_BUILD_SLOW_TESTS)
  srl_add_test(learning_test SOURCES learning_test.cc LIBRARIES srl_cli_runner nlohmann_json::nlohmann_json)
  add_dependencies(learning_test safe-rl-bench srl_classic srl_navigation srl_ppo srl_ppo_lagrangian srl_focops srl_cpo
    srl_trpo_lagrangian srl_pcpo srl_pid_lagrangian srl_unconstrained srl_penalty srl_crpo srl_rcpo srl_cup)
  srl_add_test(crash_test SOURCES crash_test.cc LIBRARIES srl_cli_runner nlohmann_json::nlohmann_json)
  add_dependencies(crash_test safe-rl-bench srl_classic srl_ppo)
endif()

srl_add_test(grid_spec_test SOURCES grid_spec_test.cc LIBRARIES srl_cli_runner srl_experiment)
target_compile_definitions(grid_spec_test PRIVATE SRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

srl_add_test(grid_cli_test SOURCES grid_cli_test.cc LIBRARIES srl_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(grid_cli_test safe-rl-bench srl_classic srl_ppo srl_focops test_bad_env test_faulty_env)

srl_add_test(leaderboard_test SOURCES leaderboard_test.cc LIBRARIES srl_experiment)
target_compile_definitions(leaderboard_test PRIVATE SRL_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

srl_add_test(tune_test SOURCES tune_test.cc LIBRARIES srl_cli_runner srl_experiment)
add_dependencies(tune_test safe-rl-bench srl_classic srl_focops)

srl_add_test(trace_test SOURCES trace_test.cc LIBRARIES srl_cli_runner srl_host)
add_dependencies(trace_test safe-rl-bench srl_classic srl_ppo)

srl_add_test(bad_input_test SOURCES bad_input_test.cc LIBRARIES srl_cli_runner nlohmann_json::nlohmann_json)
target_compile_definitions(bad_input_test PRIVATE SRL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(bad_input_test safe-rl-bench srl_classic srl_ppo srl_focops srl_cpo srl_ppo_lagrangian
  srl_trpo_lagrangian srl_pcpo srl_mujoco test_bad_env test_bad_spec test_wrong_major)

srl_add_test(check_test SOURCES check_test.cc LIBRARIES srl_cli_runner)
add_dependencies(check_test srl_classic srl_mujoco srl_navigation srl_focops srl_cpo srl_pcpo srl_ppo srl_ppo_lagrangian
  srl_trpo_lagrangian srl_pid_lagrangian srl_unconstrained srl_penalty srl_crpo srl_rcpo srl_cup test_unseeded_env test_forgetful_algo test_older_minor test_wrong_major test_bad_env)

srl_add_test(exported_policy_test SOURCES exported_policy_test.cc LIBRARIES srl_host)

# examples/run_policy built as a user would: srl/policy.h and the compiler alone
add_executable(srl_run_policy ${PROJECT_SOURCE_DIR}/examples/run_policy/run_policy.cc)
target_include_directories(srl_run_policy PRIVATE ${PROJECT_SOURCE_DIR}/framework/include)
srl_add_test(eval_cli_test SOURCES eval_cli_test.cc LIBRARIES srl_cli_runner srl_host)
target_compile_definitions(eval_cli_test PRIVATE SRL_RUN_POLICY_PATH="$<TARGET_FILE:srl_run_policy>"
  SRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(eval_cli_test safe-rl-bench srl_classic srl_ppo srl_mujoco srl_run_policy test_faulty_env)

srl_add_test(plugin_fault_test SOURCES plugin_fault_test.cc LIBRARIES srl_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(plugin_fault_test safe-rl-bench srl_classic srl_ppo test_faulty_env test_faulty_algo test_aborting_load
  test_classic_impostor)
