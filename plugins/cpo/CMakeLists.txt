srl_add_plugin(srl_cpo SOURCES cpo.cc cpo_dual.cc)
