# The C ABI and the C++ SDK that plugin authors include: headers only, on their own include
# path, with nothing of the host to include or link (framework/include is all a plugin sees).
add_library(srl_sdk INTERFACE)
add_library(srl::sdk ALIAS srl_sdk)
set_target_properties(srl_sdk PROPERTIES EXPORT_NAME sdk)
target_compile_features(srl_sdk INTERFACE cxx_std_20)
target_include_directories(srl_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(srl_sdk INTERFACE nlohmann_json::nlohmann_json)

# Core numerics: networks, optimizer, policies, normalizer, GAE, RNG.
add_library(srl_core STATIC
  core/adam.cc core/gae.cc core/mlp.cc core/normalizer.cc core/policy.cc
  core/statistics.cc)
target_include_directories(srl_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(srl_core PUBLIC srl_sdk Eigen3::Eigen)

# Host: plugin loading, the training pipeline, run directories.
# the host commit recorded in every run, refreshed at each build
set(SRL_COMMIT_HEADER "${CMAKE_BINARY_DIR}/generated/srl_commit.h")
add_custom_target(srl_commit_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SRL_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteCommit.cmake
  BYPRODUCTS ${SRL_COMMIT_HEADER}
  COMMENT "Recording the host commit")

add_library(srl_host STATIC
  host/checkpoint.cc host/config_schema.cc host/env_instance.cc host/algo_instance.cc host/json_file.cc host/machine.cc
  host/host_config.cc host/plugin_registry.cc host/policy_server.cc host/progress_log.cc
  host/run_directory.cc host/run_files.cc host/run_setup.cc host/sampler.cc host/suggest.cc host/thread_pool.cc host/trace.cc host/trainer.cc host/critics.cc host/run_counters.cc host/progress_row.cc host/memory_estimate.cc
  host/evaluation.cc host/policy_export.cc host/trained_run.cc host/fatal_signal.cc host/fenced_array.cc host/library_probe.cc host/child_process.cc)
# The episode statistics are sums of products (sum_t gamma^t c_t). GCC fuses a product and
# a sum into one FMA or not depending on how a function was inlined (-ffp-contract=fast is
# its default), which would make a run's bits depend on how the sampler's code is arranged;
# off, every product is rounded before it is added.
set_source_files_properties(host/sampler.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_source_files_properties(host/machine.cc PROPERTIES COMPILE_DEFINITIONS "SRL_BUILD_TARGET=\"${SRL_BUILD_TARGET}\"")
target_include_directories(srl_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(srl_host srl_commit_header)
target_link_libraries(srl_host PUBLIC srl_core nlohmann_json::nlohmann_json Boost::headers
  Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(srl_host PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE SRL_BUILD_DIR="${CMAKE_BINARY_DIR}"
          SRL_BUILD_PLUGIN_DIR="${SRL_PLUGIN_OUTPUT_DIR}"
          SRL_PLUGIN_DIR_FROM_BINARY="${SRL_PLUGIN_DIR_FROM_BINARY}")

# Experiments: many runs (grid and tune specs, the leaderboard over run directories).
add_library(srl_experiment STATIC experiment/grid_spec.cc experiment/leaderboard.cc experiment/tune_spec.cc)
target_include_directories(srl_experiment PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(srl_experiment srl_commit_header)
target_link_libraries(srl_experiment PUBLIC srl_host)

add_executable(safe-rl-bench app/main.cc app/check_command.cc app/cli.cc app/eval_command.cc app/export_command.cc
  app/grid_command.cc app/grid_status_command.cc app/render_command.cc app/shell.cc app/slurm_backend.cc app/progress_display.cc app/training_processes.cc app/tune_command.cc)
target_link_libraries(safe-rl-bench PRIVATE srl_experiment CLI11::CLI11 NLopt::nlopt)
target_include_directories(safe-rl-bench PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(safe-rl-bench srl_commit_header)
target_compile_definitions(safe-rl-bench PRIVATE SRL_VERSION="${PROJECT_VERSION}")
install(TARGETS safe-rl-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/srl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
