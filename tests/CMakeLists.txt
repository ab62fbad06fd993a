find_package(GTest REQUIRED)
include(GoogleTest)

# srl_add_test(<name> SOURCES <files...> [LIBRARIES <libs...>])
function(srl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARG_LIBRARIES})
  # the sanitizer pass compiles the tests' own code at -O0 (SRL_TEST_COMPILE_OPTIONS): what
  # they test lives in the libraries, built as the pass says, and -O0 halves their compile
  if(SRL_TEST_COMPILE_OPTIONS)
    target_compile_options(${name} PRIVATE ${SRL_TEST_COMPILE_OPTIONS})
  endif()
  # a test may reach any file of the tree (envs/..., framework/...); plugins see the SDK only
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SRL_TEST_PLUGIN_DIR="${SRL_PLUGIN_OUTPUT_DIR}"
    SRL_TEST_BAD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/bad_plugins"
    SRL_TEST_ODD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/odd_plugins"
    SRL_TEST_FAULTY_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/faulty_plugins"
    SRL_TEST_IMPOSTOR_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/impostor_plugins"
    SRL_CLI_PATH="$<TARGET_FILE:safe-rl-bench>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(envs)
add_subdirectory(plugins)
add_subdirectory(host)
add_subdirectory(algorithms)

# The installed package and the out-of-tree examples (tests/install/install_test.sh).
add_test(NAME Install.ExamplesBuildAndTrainAgainstAMovedInstall
  COMMAND ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# COST: the two long tests start first, so that the short ones fill the other core beside them
set_tests_properties(Install.ExamplesBuildAndTrainAgainstAMovedInstall PROPERTIES TIMEOUT 600 COST 1000)

# The pages against the build: the versions and formats they state, the paths and links
# they name (tests/docs/pages_test.py); skipped (exit 77) outside a git checkout.
add_test(NAME Docs.PagesStateTheBuildsVersionsAndNameTrackedPaths
  COMMAND ${PROJECT_SOURCE_DIR}/tests/docs/pages_test.py $<TARGET_FILE:safe-rl-bench> ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.PagesStateTheBuildsVersionsAndNameTrackedPaths PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)

# The figures of the README pages against the committed runs and records they are made from
# (benchmarks/readme_numbers.py --check: every generated block as the script writes it, the
# paper leaderboard against its runs); reads about 240 committed runs, a few seconds.
add_test(NAME Docs.ReadmeFiguresAreTheCommittedRunsFigures
  COMMAND ${PROJECT_SOURCE_DIR}/benchmarks/readme_numbers.py --check --root ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.ReadmeFiguresAreTheCommittedRunsFigures PROPERTIES TIMEOUT 60)

# grid --backend slurm on a real single-node Slurm cluster (tests/slurm/); skipped (exit 77)
# with a message where munge and Slurm are missing or cannot start.
add_test(NAME Slurm.GridEndToEndOnARealCluster COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Slurm.GridEndToEndOnARealCluster PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 COST 2000)
