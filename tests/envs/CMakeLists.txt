srl_add_test(classic_env_test
  SOURCES cartsafe_test.cc gridnav_test.cc
  LIBRARIES srl_sdk)
target_sources(classic_env_test PRIVATE
  ${PROJECT_SOURCE_DIR}/envs/classic/cartsafe.cc ${PROJECT_SOURCE_DIR}/envs/classic/gridnav.cc)
