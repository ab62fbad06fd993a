add_subdirectory(classic)
add_subdirectory(mujoco)
add_subdirectory(navigation)
