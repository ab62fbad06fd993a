srl_add_plugin(srl_classic SOURCES cartsafe.cc gridnav.cc plugin.cc)
