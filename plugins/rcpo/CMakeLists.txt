srl_add_plugin(srl_rcpo SOURCES rcpo.cc)
