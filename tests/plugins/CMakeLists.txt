# Deliberately broken plugins for the host's refusal tests, and an environment that
# returns non-finite values. They land outside the normal plugin folder.
foreach(bad wrong_major newer_minor older_minor no_entry bad_env bad_spec unseeded_env forgetful_algo)
  add_library(test_${bad} MODULE ${bad}.cc)
  target_link_libraries(test_${bad} PRIVATE srl::sdk)
  set_target_properties(test_${bad} PROPERTIES PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bad_plugins")
endforeach()

# Plugins for the registry's discovery tests, in a folder of their own.
foreach(odd unresolved shadowing batch_probe)
  add_library(test_${odd} MODULE ${odd}.cc)
  target_link_libraries(test_${odd} PRIVATE srl::sdk)
  set_target_properties(test_${odd} PROPERTIES PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/odd_plugins")
endforeach()

# Plugins with the faults a plugin author can make (a crash in a call, a write of the
# wrong size, load-time code that aborts), for the host's containment tests.
foreach(faulty faulty_env faulty_algo aborting_load)
  add_library(test_${faulty} MODULE ${faulty}.cc)
  target_link_libraries(test_${faulty} PRIVATE srl::sdk)
  set_target_properties(test_${faulty} PROPERTIES PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/faulty_plugins")
endforeach()
# A library named like the bundled `classic` plugin, in a folder of its own.
add_library(test_classic_impostor MODULE faulty_env.cc)
target_link_libraries(test_classic_impostor PRIVATE srl::sdk)
target_compile_definitions(test_classic_impostor PRIVATE FAULTY_ENV_PLUGIN_NAME="classic")
set_target_properties(test_classic_impostor PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/impostor_plugins")
