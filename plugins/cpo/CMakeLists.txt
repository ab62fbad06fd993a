srl_add_plugin(srl_cpo SOURCES cpo.cc)
target_link_libraries(srl_cpo PRIVATE srl_cpo_math)

# the closed-form dual and the acceptance test, also linked into the tests
add_library(srl_cpo_math STATIC cpo_dual.cc)
target_link_libraries(srl_cpo_math PUBLIC srl::sdk)
target_include_directories(srl_cpo_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
