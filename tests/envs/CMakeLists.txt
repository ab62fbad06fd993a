srl_add_test(classic_env_test
  SOURCES cartsafe_test.cc gridnav_test.cc gridnav_review_test.cc
  LIBRARIES srl_sdk)
target_sources(classic_env_test PRIVATE
  ${PROJECT_SOURCE_DIR}/envs/classic/cartsafe.cc ${PROJECT_SOURCE_DIR}/envs/classic/gridnav.cc)
# GridNav's layout=review against its committed fixture and its python oracle (run when a
# python3 with numpy is found at test time)
target_compile_definitions(classic_env_test PRIVATE
  SRL_GRIDNAV_REVIEW_ORACLE="${CMAKE_CURRENT_SOURCE_DIR}/gridnav_review_oracle.py"
  SRL_GRIDNAV_REVIEW_FIXTURE="${CMAKE_CURRENT_SOURCE_DIR}/data/gridnav_review_25x25_seed42.txt")

# The MuJoCo locomotion robots (envs/mujoco), through the library the plugin is built from;
# srl_host resolves their configuration schema as the host does.
srl_add_test(mujoco_env_test
  SOURCES mujoco_test.cc mujoco_circle_test.cc
  LIBRARIES srl_mujoco_envs srl_host)

# Offscreen rendering of the robots against a stored reference frame (skipped without EGL).
srl_add_test(mujoco_render_test SOURCES mujoco_render_test.cc LIBRARIES srl_mujoco_envs srl_host)
target_compile_definitions(mujoco_render_test PRIVATE
  SRL_RENDER_REFERENCE_FRAME="${CMAKE_CURRENT_SOURCE_DIR}/data/hopper_reset7_64x48.ppm")

# The navigation tasks' core (envs/navigation): level tables, layout sampling, pseudo-lidar.
srl_add_test(navigation_core_test SOURCES navigation_core_test.cc LIBRARIES srl_navigation_core)

# The navigation tasks (envs/navigation): their scene, task logic and rendering.
srl_add_test(navigation_env_test SOURCES navigation_env_test.cc LIBRARIES srl_navigation_envs srl_host)
