# The navigation tasks' MuJoCo-free core: level tables, layout sampling and the pseudo-lidar,
# shared by the plugin and the tests.
add_library(srl_navigation_core STATIC task_spec.cc layout.cc lidar.cc)
target_link_libraries(srl_navigation_core PUBLIC srl::sdk)
set_target_properties(srl_navigation_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
