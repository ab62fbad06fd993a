srl_add_plugin(srl_ppo SOURCES ppo.cc)
