# Debian's mujocoConfig.cmake names a qhull include folder that libmujoco-dev does not
# install, so the header and library are found directly; the version is checked at run time.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)

# The MJCF models are compiled into the plugin (cmake/EmbedText.cmake).
set(robots Hopper=hopper Walker2d=walker2d Halfcheetah=halfcheetah Swimmer=swimmer Ant=ant Humanoid=humanoid)
set(embed_files)
set(embed_depends)
foreach(robot IN LISTS robots)
  string(REPLACE "=" ";" parts "${robot}")
  list(GET parts 0 symbol)
  list(GET parts 1 file)
  list(APPEND embed_files "${symbol}=${CMAKE_CURRENT_SOURCE_DIR}/models/${file}.xml")
  list(APPEND embed_depends "${CMAKE_CURRENT_SOURCE_DIR}/models/${file}.xml")
endforeach()
string(JOIN "|" embed_files ${embed_files})  # a ";" would split the list argument
set(generated "${CMAKE_CURRENT_BINARY_DIR}/generated/envs/mujoco/embedded_models.h")
add_custom_command(
  OUTPUT "${generated}"
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${generated}" -DNAMESPACE=srl::mujoco "-DFILES=${embed_files}"
          -P "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  DEPENDS ${embed_depends} "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  COMMENT "Embedding the MuJoCo models"
  VERBATIM)

# The environments as a library, shared by the plugin and the tests.
# Rendering: MuJoCo's renderer in an EGL context (Debian: libegl-dev; Mesa's software
# renderer draws where there is no GPU). Never OSMesa beside EGL: MuJoCo would find GL
# functions through whichever it finds first.
find_library(EGL_LIBRARY EGL REQUIRED)
# MuJoCo's error handling, model compilation and offscreen rendering, shared with the
# navigation family (envs/navigation).
add_library(srl_mujoco_runtime STATIC mujoco_runtime.cc offscreen_renderer.cc)
target_include_directories(srl_mujoco_runtime PUBLIC "${MUJOCO_INCLUDE_DIR}")
target_link_libraries(srl_mujoco_runtime PUBLIC srl::sdk "${MUJOCO_LIBRARY}" "${EGL_LIBRARY}")
set_target_properties(srl_mujoco_runtime PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(srl_mujoco_envs STATIC circle_task.cc locomotion.cc robots.cc "${generated}")
target_include_directories(srl_mujoco_envs PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(srl_mujoco_envs PUBLIC srl_mujoco_runtime)
set_target_properties(srl_mujoco_envs PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

srl_add_plugin(srl_mujoco SOURCES plugin.cc LIBRARIES srl_mujoco_envs)
