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
