# srl_add_plugin(<target> SOURCES <files...> [LIBRARIES <libs...>])
# Builds a safe-rl-bench plugin: a MODULE library with hidden visibility whose only
# export is srl_get_plugin_info, placed in the build's plugin folder and installed.
function(srl_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE srl::sdk ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${SRL_PLUGIN_OUTPUT_DIR}")
  install(TARGETS ${target} LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/safe-rl-bench/plugins")
endfunction()
