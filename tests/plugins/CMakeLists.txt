# srl_add_test_plugin(<name> <source> <folder>): the test plugin test_<name>, built from
# <source> into build/tests/<folder>, outside the normal plugin folder.
function(srl_add_test_plugin name source folder)
  add_library(test_${name} MODULE ${source})
  target_link_libraries(test_${name} PRIVATE srl::sdk)
  set_target_properties(test_${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/${folder}")
endfunction()

# Deliberately broken plugins for the host's refusal tests, and an environment that
# returns non-finite values.
foreach(bad wrong_major newer_minor older_minor no_entry bad_env bad_spec unseeded_env forgetful_algo)
  srl_add_test_plugin(${bad} ${bad}.cc bad_plugins)
endforeach()

# Plugins for the registry's discovery tests, in a folder of their own.
foreach(odd unresolved shadowing batch_probe)
  srl_add_test_plugin(${odd} ${odd}.cc odd_plugins)
endforeach()

# Plugins with the faults a plugin author can make (a crash in a call, a write of the
# wrong size, load-time code that aborts), for the host's containment tests.
foreach(faulty faulty_env faulty_algo aborting_load)
  srl_add_test_plugin(${faulty} ${faulty}.cc faulty_plugins)
endforeach()
# A library named like the bundled `classic` plugin, in a folder of its own.
srl_add_test_plugin(classic_impostor faulty_env.cc impostor_plugins)
target_compile_definitions(test_classic_impostor PRIVATE FAULTY_ENV_PLUGIN_NAME="classic")
