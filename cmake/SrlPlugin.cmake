# srl_add_plugin(<target> SOURCES <files...> [LIBRARIES <libs...>])
# Builds a safe-rl-bench plugin: a MODULE library named exactly <target> (no "lib"), with
# hidden visibility so that its only export is srl_get_plugin_info, linked to the SDK
# (${SRL_SDK_TARGET}: srl::sdk in this tree, SafeRLBench::sdk through find_package) and
# installed into <prefix>/${SRL_INSTALL_PLUGIN_SUBDIR}, where the installed host looks.
# In this tree the library is also written to ${SRL_PLUGIN_OUTPUT_DIR}.
function(srl_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${SRL_SDK_TARGET} ${ARG_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(SRL_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${SRL_PLUGIN_OUTPUT_DIR}")
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION "${SRL_INSTALL_PLUGIN_SUBDIR}")
endfunction()
