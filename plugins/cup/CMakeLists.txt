srl_add_plugin(srl_cup SOURCES cup.cc)
