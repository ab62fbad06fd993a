# Google Benchmark micro-benchmarks: networks, environments, and whole PPO, FOCOPS and CPO iterations
# through the host pipeline and the build's plugins. Run with benchmarks/run_benchmarks.sh.
find_package(benchmark REQUIRED)
# the benchmarks measure pieces of the tree directly (envs/..., framework/...)
include_directories(${PROJECT_SOURCE_DIR})

add_executable(srl_benchmarks
  mlp_benchmark.cc env_benchmark.cc iteration_benchmark.cc plugin_call_benchmark.cc navigation_benchmark.cc
  # the environments are measured directly, without the plugin adapter
  ${PROJECT_SOURCE_DIR}/envs/classic/cartsafe.cc ${PROJECT_SOURCE_DIR}/envs/classic/gridnav.cc)
target_link_libraries(srl_benchmarks PRIVATE srl_sdk srl_host srl_navigation_envs benchmark::benchmark
  benchmark::benchmark_main)
target_compile_definitions(srl_benchmarks PRIVATE SRL_BENCH_PLUGIN_DIR="${SRL_PLUGIN_OUTPUT_DIR}")
# the iteration benchmark loads these from SRL_PLUGIN_OUTPUT_DIR at run time
add_dependencies(srl_benchmarks srl_classic srl_mujoco srl_ppo srl_focops srl_cpo)

# cost floor of GridNav layouts, for the review's analysis
add_executable(srl_gridnav_paths gridnav_paths.cc ${PROJECT_SOURCE_DIR}/envs/classic/gridnav.cc)
target_link_libraries(srl_gridnav_paths PRIVATE srl_sdk)

# the bare mj_step floor of a locomotion run (benchmarks/default_job.sh)
add_executable(srl_raw_physics raw_physics.cc)
target_link_libraries(srl_raw_physics PRIVATE srl_mujoco_envs)
