// Headless drawing of a MuJoCo simulation with MuJoCo's own renderer: an OpenGL context
// from EGL's surfaceless platform (Mesa's software renderer on a machine without a GPU or
// display), shared by the process, and one MuJoCo scene and render context per renderer.
#ifndef SRL_ENVS_MUJOCO_OFFSCREEN_RENDERER_H_
#define SRL_ENVS_MUJOCO_OFFSCREEN_RENDERER_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <span>
#include <string>

namespace srl::mujoco {

class OffscreenRenderer {
 public:
  // Prepares to draw `model` (which must outlive the renderer) in frames of up to
  // width x height pixels. Throws sdk::Error naming the step that failed (no EGL display,
  // no OpenGL context, MuJoCo's render context).
  OffscreenRenderer(const mjModel& model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Takes the body and geom placement (body_pos, body_quat, geom_pos, geom_quat) of `model`,
  // the model the renderer was made from, whose bodies were moved since.
  void MatchPlacement(const mjModel& model);

  // Draws `data` into `rgb` (width * height * 3 bytes, rows top to bottom) from the model's
  // camera `camera`, or for "" a camera aimed at body `track_body` from the side, slightly above.
  // Throws sdk::Error for an unknown camera, naming the model's cameras.
  void Draw(const mjData& data, const std::string& camera, int track_body, std::span<uint8_t> rgb);

 private:
  mjModel* model_;  // a copy whose offscreen buffer is sized for the frames
  int width_, height_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  mjData* scratch_;  // the state being drawn, copied, so that drawing leaves the caller's alone
};

}  // namespace srl::mujoco

#endif  // SRL_ENVS_MUJOCO_OFFSCREEN_RENDERER_H_
