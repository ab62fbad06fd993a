srl_add_plugin(srl_crpo SOURCES crpo.cc)
