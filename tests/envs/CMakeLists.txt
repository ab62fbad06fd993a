srl_add_test(classic_env_test
  SOURCES cartsafe_test.cc gridnav_test.cc
  LIBRARIES srl_sdk)
target_sources(classic_env_test PRIVATE
  ${PROJECT_SOURCE_DIR}/envs/classic/cartsafe.cc ${PROJECT_SOURCE_DIR}/envs/classic/gridnav.cc)

# The MuJoCo locomotion robots (envs/mujoco), through the library the plugin is built from;
# srl_host resolves their configuration schema as the host does.
srl_add_test(mujoco_env_test
  SOURCES mujoco_test.cc mujoco_circle_test.cc
  LIBRARIES srl_mujoco_envs srl_host)
