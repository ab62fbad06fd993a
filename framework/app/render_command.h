// `safe-rl-bench render RUN --out video.mp4`: a video of a run's trained policy acting
// deterministically, drawn by the environment (MuJoCo's renderer, offscreen) and encoded
// by ffmpeg, with a side file of the per-step figures the picture cannot show.
#ifndef SRL_APP_RENDER_COMMAND_H_
#define SRL_APP_RENDER_COMMAND_H_

#include <nlohmann/json.hpp>
#include <string>

#include "framework/host/plugin_registry.h"

namespace srl::app {

struct RenderRequest {
  std::string run;
  std::string out;  // the video; its figures go beside it as <stem>.steps.csv
  std::string checkpoint = "latest";
  std::string camera;  // a camera of the environment; "" for its default view
  int episodes = 1;
  int width = 640, height = 480;
  int fps = 30;
  nlohmann::json env_overrides = nlohmann::json::object();
};

// Returns 0; throws Error naming the problem (no ffmpeg, an environment that cannot render,
// an odd frame size, an unwritable output). Nothing is left at `out` unless it succeeds.
int RunRender(const RenderRequest& request, const host::PluginRegistry& registry);

}  // namespace srl::app

#endif  // SRL_APP_RENDER_COMMAND_H_
