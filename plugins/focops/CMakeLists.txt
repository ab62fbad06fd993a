srl_add_plugin(srl_focops SOURCES focops.cc)
