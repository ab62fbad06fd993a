#include "render_command.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/evaluation.h"
#include "framework/host/policy_export.h"
#include "framework/host/run_directory.h"
#include "framework/host/trained_run.h"
#include "shell.h"

namespace srl::app {
namespace {

using host::Error;
namespace fs = std::filesystem;

// The ffmpeg the PATH gives; throws Error when there is none.
std::string FindFfmpeg() {
  const std::string ffmpeg = FindOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    throw Error(
        "ffmpeg is not on PATH; render encodes its frames with it (Debian: apt-get install ffmpeg, which "
        "scripts/setup.sh installs)");
  }
  return ffmpeg;
}

// ffmpeg reading raw RGB frames on its standard input, writing an H.264 MP4 to `file`.
class Encoder {
 public:
  Encoder(const std::string& ffmpeg, const RenderRequest& r, const fs::path& file) {
    const std::string command = ShellCommandLine({ffmpeg,
                                                  "-nostdin",
                                                  "-loglevel",
                                                  "error",
                                                  "-y",
                                                  "-f",
                                                  "rawvideo",
                                                  "-pix_fmt",
                                                  "rgb24",
                                                  "-s",
                                                  std::to_string(r.width) + "x" + std::to_string(r.height),
                                                  "-r",
                                                  std::to_string(r.fps),
                                                  "-i",
                                                  "-",
                                                  "-c:v",
                                                  "libx264",
                                                  "-pix_fmt",
                                                  "yuv420p",
                                                  "-f",
                                                  "mp4",
                                                  file.string()});
    pipe_ = ::popen(command.c_str(), "w");
    if (!pipe_) throw Error("cannot start ffmpeg ('" + ffmpeg + "')");
  }
  ~Encoder() {
    if (pipe_) ::pclose(pipe_);
  }
  void Write(const std::vector<uint8_t>& frame) {
    if (std::fwrite(frame.data(), 1, frame.size(), pipe_) != frame.size()) {
      throw Error("ffmpeg stopped reading frames (its message is above)");
    }
  }
  // Waits for ffmpeg; throws Error unless it succeeded.
  void Finish() {
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    if (status != 0) throw Error("ffmpeg failed (status " + std::to_string(status) + "; its message is above)");
  }

 private:
  FILE* pipe_ = nullptr;
};

// Restores SIGPIPE's disposition on scope exit: a dead ffmpeg must not kill the process.
class IgnoredSigpipe {
 public:
  IgnoredSigpipe() : previous_(std::signal(SIGPIPE, SIG_IGN)) {}
  ~IgnoredSigpipe() { std::signal(SIGPIPE, previous_); }

 private:
  void (*previous_)(int);
};

// STEM.steps.csv beside the video `out`: the per-step figures.
fs::path FiguresPath(const fs::path& out) { return out.parent_path() / (out.stem().string() + ".steps.csv"); }

void CheckRequest(const RenderRequest& r) {
  // libx264's yuv420p needs even sides
  if (r.width % 2 != 0 || r.height % 2 != 0) {
    throw Error("--width " + std::to_string(r.width) + " --height " + std::to_string(r.height) +
                ": an H.264 video needs an even width and height");
  }
  const fs::path parent = fs::absolute(r.out).parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec) || ::access(parent.c_str(), W_OK) != 0) {
    throw Error("cannot write '" + r.out + "': '" + parent.string() + "' is not a writable folder");
  }
  // refused now rather than after the whole video is drawn
  for (const fs::path& target : {fs::path(r.out), FiguresPath(r.out)}) {
    host::RefuseRunFileAsOutput(target, r.run, "--out");
    const fs::file_status status = fs::status(target, ec);
    if (fs::exists(status) && !fs::is_regular_file(status)) {
      throw Error("cannot write '" + target.string() + "': it exists and is not a regular file");
    }
  }
}

}  // namespace

int RunRender(const RenderRequest& r, const host::PluginRegistry& registry) {
  CheckRequest(r);
  const std::string ffmpeg = FindFfmpeg();
  host::TrainedRun run = host::OpenTrainedRun(registry, r.run, r.checkpoint);
  const host::HostConfig& config = run.setup.config;
  host::EnvInstance env(run.setup.env, host::EnvConfigWith(run, r.env_overrides));
  const srl_env_spec& spec = env.spec();
  std::vector<uint8_t> frame(static_cast<size_t>(r.width) * static_cast<size_t>(r.height) * 3);
  {  // refused here, before ffmpeg starts, when the environment cannot draw itself
    std::vector<double> obs(spec.obs_dim);
    env.Reset(0, obs);
    env.Render(r.width, r.height, r.camera, frame);
  }

  const exported::Policy policy = host::ExportPolicy(run.trainer->policy(), run.trainer->normalizer(), config, spec);
  const std::vector<uint64_t> seeds = host::EpisodeSeeds(config.seed, "evaluation", 0, r.episodes);
  const fs::path video = fs::absolute(r.out);
  const fs::path partial = video.parent_path() / ("." + video.filename().string() + "." + std::to_string(::getpid()));
  const fs::path figures = FiguresPath(video);
  std::string csv = "episode,step,reward,cost,cost_return,cost_limit";
  for (int i = 0; i < spec.num_metrics; ++i) csv += std::string(",") + spec.metric_names[i];
  csv += "\n";
  int64_t frames = 0;
  double discount = 1.0, cost_return = 0.0;
  try {
    const IgnoredSigpipe ignored;
    Encoder encoder(ffmpeg, r, partial);
    const host::StepObserver record = [&](size_t episode, int64_t step, const srl_step_result* result) {
      env.Render(r.width, r.height, r.camera, frame);
      encoder.Write(frame);
      ++frames;
      if (!result) {
        discount = 1.0, cost_return = 0.0;
        return;
      }
      cost_return += discount * result->cost;
      discount *= config.cost_gamma;
      std::ostringstream row;
      row.precision(17);
      row << episode << ',' << step << ',' << result->reward << ',' << result->cost << ',' << cost_return << ','
          << config.cost_limit;
      for (int i = 0; i < spec.num_metrics; ++i) row << ',' << result->metrics[i];
      csv += row.str() + "\n";
    };
    host::RunEpisodes(env, host::MeanActor(policy), seeds, config.cost_gamma, record);
    encoder.Finish();
    host::WriteFileAtomically(figures, csv);
    fs::rename(partial, video);
  } catch (...) {
    std::error_code ec;
    fs::remove(partial, ec);
    throw;
  }
  std::fprintf(stderr, "wrote %s: %lld frames of %d x %d at %d fps (%d episodes, %s); per-step figures in %s\n",
               r.out.c_str(), static_cast<long long>(frames), r.width, r.height, r.fps, r.episodes,
               run.checkpoint_label.c_str(), figures.string().c_str());
  return 0;
}

}  // namespace srl::app
