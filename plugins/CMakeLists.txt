add_subdirectory(ppo)
