#include "offscreen_renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "srl/sdk/status.h"

namespace srl::mujoco {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw sdk::Error(SRL_ERR_INTERNAL, "rendering: " + what); }

// The process's EGL display and OpenGL context, made once. Surfaceless: MuJoCo draws into
// its own framebuffer object, so no window or pbuffer is needed.
struct GlContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string error;  // why it could not be made; empty when it was
};

GlContext MakeContext() {
  GlContext gl;
  // the default display would try X11; the surfaceless platform needs no display server
  const auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) return {EGL_NO_DISPLAY, EGL_NO_CONTEXT, "EGL has no eglGetPlatformDisplayEXT"};
  gl.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (gl.display == EGL_NO_DISPLAY || !eglInitialize(gl.display, nullptr, nullptr)) {
    return {EGL_NO_DISPLAY, EGL_NO_CONTEXT,
            "no EGL surfaceless display (Debian: libegl-mesa0 and libgl1-mesa-dri; scripts/setup.sh installs them)"};
  }
  const EGLint attributes[] = {EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(gl.display, attributes, &config, 1, &count) || count < 1) {
    return {gl.display, EGL_NO_CONTEXT, "no EGL configuration for desktop OpenGL"};
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return {gl.display, EGL_NO_CONTEXT, "EGL cannot bind desktop OpenGL"};
  // no attributes: Mesa gives a compatibility profile, which MuJoCo's renderer needs
  gl.context = eglCreateContext(gl.display, config, EGL_NO_CONTEXT, nullptr);
  if (gl.context == EGL_NO_CONTEXT) return {gl.display, EGL_NO_CONTEXT, "EGL could not create an OpenGL context"};
  return gl;
}

// Makes the process's context current on this thread; throws if there is none.
void MakeCurrent() {
  static const GlContext gl = MakeContext();
  if (!gl.error.empty()) Fail(gl.error);
  if (!eglMakeCurrent(gl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl.context)) Fail("eglMakeCurrent failed");
}

// Colours and light for models that bring none (the built-in ones are physics only): a
// bright headlight, a blue-grey floor and an orange robot. Visual fields of the renderer's
// copy only; the simulation is never touched.
void Dress(mjModel& m) {
  for (int i = 0; i < 3; ++i) {
    m.vis.headlight.ambient[i] = 0.35f;
    m.vis.headlight.diffuse[i] = 0.7f;
  }
  constexpr float kFloor[4] = {0.36f, 0.42f, 0.48f, 1.0f}, kRobot[4] = {0.9f, 0.55f, 0.25f, 1.0f};
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_matid[g] >= 0) continue;  // a model with materials keeps them
    std::copy_n(m.geom_type[g] == mjGEOM_PLANE ? kFloor : kRobot, 4, m.geom_rgba + 4 * g);
  }
}

// Lines across the floor every metre within 8 m of x, so that forward motion shows under a
// camera that follows the robot.
void AddFloorMarks(mjvScene& scene, double x) {
  const mjtNum size[3] = {0.015, 3.0, 0.002};
  const mjtNum rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const float white[4] = {0.85f, 0.85f, 0.85f, 1.0f};
  for (int k = static_cast<int>(std::floor(x)) - 8; k <= static_cast<int>(std::floor(x)) + 8; ++k) {
    if (scene.ngeom >= scene.maxgeom) return;
    const mjtNum position[3] = {static_cast<mjtNum>(k), 0.0, 0.002};
    mjv_initGeom(&scene.geoms[scene.ngeom++], mjGEOM_BOX, size, position, rotation, white);
  }
}

// One renderer draws at a time: the GL context is the process's.
std::mutex& DrawingLock() {
  static std::mutex m;
  return m;
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel& model, int width, int height)
    : model_(nullptr), width_(width), height_(height), scratch_(nullptr) {
  const std::lock_guard<std::mutex> lock(DrawingLock());
  MakeCurrent();
  model_ = mj_copyModel(nullptr, &model);
  Dress(*model_);
  // the offscreen buffer is sized by the model's visual settings
  model_->vis.global.offwidth = std::max(model_->vis.global.offwidth, width);
  model_->vis.global.offheight = std::max(model_->vis.global.offheight, height);
  scratch_ = mj_makeData(model_);
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  // every geom group: a model that sorts its geoms into groups shows them all
  std::fill_n(option_.geomgroup, mjNGROUP, 1);
  mjr_defaultContext(&context_);
  mjv_makeScene(model_, &scene_, 2000);
  mjr_makeContext(model_, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) Fail("MuJoCo has no offscreen buffer");
}

OffscreenRenderer::~OffscreenRenderer() {
  const std::lock_guard<std::mutex> lock(DrawingLock());
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  mj_deleteData(scratch_);
  mj_deleteModel(model_);
}

void OffscreenRenderer::MatchPlacement(const mjModel& model) {
  std::copy_n(model.body_pos, 3 * model.nbody, model_->body_pos);
  std::copy_n(model.body_quat, 4 * model.nbody, model_->body_quat);
  std::copy_n(model.geom_pos, 3 * model.ngeom, model_->geom_pos);
  std::copy_n(model.geom_quat, 4 * model.ngeom, model_->geom_quat);
}

void OffscreenRenderer::Draw(const mjData& data, const std::string& camera, int track_body, std::span<uint8_t> rgb) {
  mjvCamera view;
  mjv_defaultCamera(&view);
  if (camera.empty()) {
    // a free camera aimed at the body in every frame (lookat below, once the state is
    // forwarded): MuJoCo's tracking camera smooths its motion and lags a fast robot
    view.type = mjCAMERA_FREE;
    view.distance = 4.0;  // the whole of every built-in robot, with the floor around it
    view.elevation = -20;
    view.azimuth = 90;  // from the side: the robots move along +x
  } else {
    view.type = mjCAMERA_FIXED;
    view.fixedcamid = mj_name2id(model_, mjOBJ_CAMERA, camera.c_str());
    if (view.fixedcamid < 0) {
      std::string names;
      for (int i = 0; i < model_->ncam; ++i)
        names += (i ? ", " : "") + std::string(mj_id2name(model_, mjOBJ_CAMERA, i));
      throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "the model has no camera '" + camera + "' (cameras: " +
                                                     (names.empty() ? std::string("none; leave the camera out "
                                                                                  "for the tracking view")
                                                                    : names) +
                                                     ")");
    }
  }
  const std::lock_guard<std::mutex> lock(DrawingLock());
  MakeCurrent();
  // a copy of the state with its derived quantities, so that drawing never changes the caller's
  mj_copyData(scratch_, model_, &data);
  mj_forward(model_, scratch_);
  if (camera.empty()) std::copy_n(scratch_->xpos + 3 * track_body, 3, view.lookat);
  mjv_updateScene(model_, scratch_, &option_, nullptr, &view, mjCAT_ALL, &scene_);
  if (camera.empty()) AddFloorMarks(scene_, scratch_->xpos[3 * track_body]);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  std::vector<uint8_t> bottom_up(rgb.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &context_);
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(bottom_up.data() + static_cast<size_t>(height_ - 1 - y) * row, row, rgb.data() + y * row);
  }
}

}  // namespace srl::mujoco
