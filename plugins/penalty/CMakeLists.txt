srl_add_plugin(srl_penalty SOURCES penalty.cc)
