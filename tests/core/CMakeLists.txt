srl_add_test(core_test
  SOURCES adam_test.cc gae_test.cc mlp_test.cc normalizer_test.cc policy_test.cc rng_test.cc statistics_test.cc
  LIBRARIES srl_core)
