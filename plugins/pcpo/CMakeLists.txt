srl_add_plugin(srl_pcpo SOURCES pcpo.cc)
