// A run's trained policy, read from one of its checkpoints for `eval` and `export`: the
// run's recorded setup rebuilt and its state restored, without touching the run.
#ifndef SRL_HOST_TRAINED_RUN_H_
#define SRL_HOST_TRAINED_RUN_H_

#include <filesystem>
#include <memory>
#include <string>

#include "plugin_registry.h"
#include "run_files.h"
#include "run_setup.h"
#include "trainer.h"

namespace srl::host {

struct TrainedRun {
  RunPaths paths;
  RunConfigFile recorded;            // config.json
  RunSetup setup;                    // what config.json resolves to, with the recorded plugins
  std::string checkpoint_label;      // "latest" or "iteration-K"
  std::filesystem::path checkpoint;  // the file read
  std::unique_ptr<Trainer> trainer;  // restored from `checkpoint`; writes nothing
};

// Run `root` as checkpoint `which` left it: "latest" (checkpoint/state.bin) or an iteration K
// the run kept (keep_checkpoints). Throws Error naming the problem: no run there, no such
// checkpoint (with the ones there are), a checkpoint of another build or configuration.
TrainedRun OpenTrainedRun(const PluginRegistry& registry, const std::filesystem::path& root, const std::string& which);

// The run's environment settings with `overrides` (an object of env keys) put over them,
// resolved against the environment's schema; throws Error naming a refused key or value.
nlohmann::json EnvConfigWith(const TrainedRun& run, const nlohmann::json& overrides);

}  // namespace srl::host

#endif  // SRL_HOST_TRAINED_RUN_H_
