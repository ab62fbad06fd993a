cmake_minimum_required(VERSION 3.22)
# The version follows the plugin ABI's major.minor (framework/include/srl/abi/srl_plugin.h):
# the installed package of version X.Y builds plugins for ABI X.Y.
project(safe_rl_bench VERSION 1.6.0 LANGUAGES CXX)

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
option(SRL_BUILD_SLOW_TESTS "Build the learning regressions and the crash sweep too" ON)
option(SRL_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(SRL_BUILD_FUZZERS "Build the libFuzzer targets (clang; see scripts/fuzz.sh)" OFF)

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
# the CPU the Release build is compiled for, recorded with every run (framework/host/machine.cc):
# GCC names what -march=native resolves to on this machine
set(SRL_NATIVE_TARGET "native")
if(SRL_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target OUTPUT_VARIABLE srl_target_help
                  ERROR_QUIET)
  if(srl_target_help MATCHES "-march=[ \t]+([^ \t\n]+)")
    set(SRL_NATIVE_TARGET "native (${CMAKE_MATCH_1})")
  endif()
endif()
if(SRL_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(SRL_BUILD_TARGET "$<IF:$<CONFIG:Release>,${SRL_NATIVE_TARGET},generic>")
else()
  set(SRL_BUILD_TARGET "generic")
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
# an installed binary finds the installed plugins relative to itself, so the prefix can move
set(SRL_INSTALL_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/safe-rl-bench/plugins")
file(RELATIVE_PATH SRL_PLUGIN_DIR_FROM_BINARY "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${SRL_INSTALL_PLUGIN_SUBDIR}")
set(SRL_SDK_TARGET srl::sdk)
include(cmake/SrlPlugin.cmake)

add_subdirectory(framework)
add_subdirectory(envs)
add_subdirectory(plugins)

# The installed package: find_package(SafeRLBench), pkg-config's safe-rl-bench, the man page
# and bash completion.
include(CMakePackageConfigHelpers)
set(SRL_CMAKE_PACKAGE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/SafeRLBench")
install(TARGETS srl_sdk EXPORT SafeRLBenchTargets)
install(EXPORT SafeRLBenchTargets NAMESPACE SafeRLBench:: DESTINATION "${SRL_CMAKE_PACKAGE_DIR}")
configure_package_config_file(cmake/SafeRLBenchConfig.cmake.in "${CMAKE_BINARY_DIR}/SafeRLBenchConfig.cmake"
  INSTALL_DESTINATION "${SRL_CMAKE_PACKAGE_DIR}" PATH_VARS SRL_INSTALL_PLUGIN_SUBDIR)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/SafeRLBenchConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES "${CMAKE_BINARY_DIR}/SafeRLBenchConfig.cmake" "${CMAKE_BINARY_DIR}/SafeRLBenchConfigVersion.cmake"
  cmake/SrlPlugin.cmake DESTINATION "${SRL_CMAKE_PACKAGE_DIR}")
file(RELATIVE_PATH SRL_PREFIX_FROM_PKGCONFIG "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(cmake/safe-rl-bench.pc.in "${CMAKE_BINARY_DIR}/safe-rl-bench.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/safe-rl-bench.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
configure_file(docs/safe-rl-bench.1.in "${CMAKE_BINARY_DIR}/safe-rl-bench.1" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/safe-rl-bench.1" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
install(FILES scripts/completion/safe-rl-bench.bash DESTINATION "${CMAKE_INSTALL_DATADIR}/bash-completion/completions"
  RENAME safe-rl-bench)

if(SRL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SRL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SRL_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
