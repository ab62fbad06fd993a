find_package(NLopt REQUIRED)
srl_add_test(algorithm_test
  SOURCES cpo_dual_test.cc focops_test.cc lagrange_multiplier_test.cc penalty_test.cc pid_lagrange_multiplier_test.cc
    trust_region_test.cc
  LIBRARIES srl_host srl_cpo_math NLopt::nlopt)
target_include_directories(algorithm_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
