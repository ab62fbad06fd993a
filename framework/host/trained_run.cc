#include "trained_run.h"

#include <algorithm>
#include <cstdio>
#include <tuple>
#include <vector>

#include "config_schema.h"
#include "error.h"
#include "json_file.h"

namespace srl::host {
namespace {

// The iterations of the checkpoints `paths` kept, ascending.
std::vector<int64_t> KeptIterations(const RunPaths& paths) {
  std::vector<int64_t> kept;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(paths.checkpoint_dir(), ec)) {
    const std::string name = entry.path().filename().string();
    long long k = 0;
    if (std::sscanf(name.c_str(), "iteration-%lld.bin", &k) == 1 && paths.kept_checkpoint(k) == entry.path()) {
      kept.push_back(k);
    }
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

// The file of checkpoint `which` and its label.
std::pair<std::filesystem::path, std::string> CheckpointFile(const RunPaths& paths, const std::string& which) {
  std::error_code ec;
  if (which == "latest") {
    if (!std::filesystem::is_regular_file(paths.checkpoint(), ec)) {
      throw Error("run '" + paths.root.string() + "' has no checkpoint (" + paths.checkpoint().string() + ")");
    }
    return {paths.checkpoint(), "latest"};
  }
  nlohmann::json k;
  if (!StrictJsonProblem(which, k).empty() || !k.is_number_integer() || k.get<int64_t>() < 1) {
    throw Error("--checkpoint '" + Abbreviated(which) + "' is neither 'latest' nor a positive iteration");
  }
  const std::filesystem::path file = paths.kept_checkpoint(k.get<int64_t>());
  if (!std::filesystem::is_regular_file(file, ec)) {
    std::string kept;
    for (int64_t i : KeptIterations(paths)) kept += (kept.empty() ? "" : ", ") + std::to_string(i);
    throw Error("run '" + paths.root.string() + "' kept no checkpoint of iteration " +
                std::to_string(k.get<int64_t>()) +
                " (kept: " + (kept.empty() ? std::string("none; host key keep_checkpoints chooses them") : kept) + ")");
  }
  return {file, "iteration-" + std::to_string(k.get<int64_t>())};
}

}  // namespace

TrainedRun OpenTrainedRun(const PluginRegistry& registry, const std::filesystem::path& root, const std::string& which) {
  TrainedRun run;
  run.paths.root = root;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(run.paths.config(), ec)) {
    throw Error("'" + root.string() + "' is not a run directory (it has no config.json)");
  }
  std::tie(run.checkpoint, run.checkpoint_label) = CheckpointFile(run.paths, which);
  try {
    run.recorded = ReadRunConfig(run.paths.config());
  } catch (const RunFileError& e) {
    throw Error("cannot read run '" + root.string() + "': " + e.what());
  }
  run.setup = ResolveRecordedRunSetup(registry, run.recorded);
  run.trainer = std::make_unique<Trainer>(run.setup, run.paths);
  run.trainer->Inspect(run.checkpoint);
  return run;
}

nlohmann::json EnvConfigWith(const TrainedRun& run, const nlohmann::json& overrides) {
  nlohmann::json config = run.setup.env_config;
  for (const auto& [key, value] : overrides.items()) config[key] = value;
  const std::string owner = "environment '" + std::string(run.setup.env.component->name) + "'";
  return ResolveConfig(ParseSchema(run.setup.env.component->config_schema, owner), config, owner);
}

}  // namespace srl::host
