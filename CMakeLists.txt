cmake_minimum_required(VERSION 3.22)
project(safe_rl_bench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SRL_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(SRL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SRL_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)

add_compile_options(-Wall -Wextra)
# sqrt without errno lets loops such as Adam's vectorize; results are unchanged (IEEE sqrt)
add_compile_options(-fno-math-errno)
if(SRL_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options($<$<CONFIG:Release>:-march=native>)
  # GCC 12 reports false uninitialized-use warnings inside its own AVX-512 intrinsics
  # when Eigen vectorizes; they drown real warnings, so they are off for that compiler
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt REQUIRED)

include(GNUInstallDirs)
# every plugin library of the build lands here; the host searches it first
set(SRL_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/lib/plugins")
set(SRL_INSTALL_PLUGIN_DIR "${CMAKE_INSTALL_FULL_LIBDIR}/safe-rl-bench/plugins")
include(cmake/SrlPlugin.cmake)

add_subdirectory(framework)
add_subdirectory(envs)
add_subdirectory(plugins)

if(SRL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SRL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
