# The navigation tasks' MuJoCo-free core: level tables, layout sampling and the pseudo-lidar,
# shared by the plugin and the tests.
add_library(srl_navigation_core STATIC task_spec.cc layout.cc lidar.cc)
target_link_libraries(srl_navigation_core PUBLIC srl::sdk)
set_target_properties(srl_navigation_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The world in MuJoCo and the environments over it, shared by the plugin and the tests.
add_library(srl_navigation_envs STATIC navigation_env.cc robots.cc scene.cc settings.cc)
target_include_directories(srl_navigation_envs PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(srl_navigation_envs PUBLIC srl_navigation_core srl_mujoco_runtime)
set_target_properties(srl_navigation_envs PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

srl_add_plugin(srl_navigation SOURCES plugin.cc LIBRARIES srl_navigation_envs)
