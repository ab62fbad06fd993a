#include "grid_spec.h"

#include <cctype>
#include <cstdio>
#include <set>

#include "framework/host/error.h"
#include "framework/host/json_file.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_setup.h"

namespace srl::experiment {

using host::ApplySetting;
using host::Error;
namespace {

constexpr const char* kFormat = "safe-rl-bench grid 1";

// An axis entry: "name" or {"name": ..., "label": ..., "set": {...}, "seeds": [...]};
// settings need a label. Seeds of an entry replace the spec's for its runs.
struct AxisEntry {
  std::string name, label;
  nlohmann::json set = nlohmann::json::object();
  std::vector<uint64_t> seeds;  // empty: the spec's
};

// What a grid keeps in its output folder beside the environments' folders.
const std::set<std::string> kGridFiles = {"grid-status.json", "logs", "slurm", ".lock"};
constexpr const char* kGridFileList = "grid-status.json, logs, slurm, .lock";

bool SafeLabel(const std::string& label) {
  if (label.empty() || label == "." || label == "..") return false;
  for (char c : label) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '=')) return false;
  }
  return true;
}

std::vector<AxisEntry> ReadAxis(const nlohmann::json& spec, const char* key, bool required, bool named) {
  if (!spec.contains(key)) {
    if (required) throw Error(std::string("grid spec: \"") + key + "\" is missing");
    return {AxisEntry{}};
  }
  const nlohmann::json& list = spec.at(key);
  if (!list.is_array() || list.empty())
    throw Error(std::string("grid spec: \"") + key + "\" must be a non-empty array");
  std::vector<AxisEntry> entries;
  std::set<std::string> labels;
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& item = list[i];
    const std::string where = std::string("grid spec: ") + key + "[" + std::to_string(i) + "]";
    AxisEntry e;
    if (item.is_string() && named) {
      e.name = e.label = item.get<std::string>();
    } else if (item.is_object()) {
      for (const auto& [k, v] : item.items()) {
        if (k != "name" && k != "label" && k != "set" && k != "seeds") {
          throw Error(where + " has unknown key \"" + host::Abbreviated(k) + "\"");
        }
      }
      if (named) {
        if (!item.contains("name") || !item["name"].is_string()) throw Error(where + " needs a string \"name\"");
        e.name = item["name"].get<std::string>();
      }
      if (item.contains("label") && !item["label"].is_string()) throw Error(where + ": \"label\" must be a string");
      e.label = item.value("label", e.name);
      if (item.contains("set")) {
        if (!item["set"].is_object()) throw Error(where + ": \"set\" must be an object of --set keys");
        e.set = item["set"];
        if (e.set.contains("seed")) throw Error(where + ": \"seed\" comes from \"seeds\", not \"set\"");
      }
      if (item.contains("seeds")) e.seeds = ReadSeeds(item["seeds"], "grid spec", where + ": \"seeds\"");
    } else {
      throw Error(where + (named ? " must be a name or an object" : " must be an object with a label"));
    }
    if (!SafeLabel(e.label))
      throw Error(where + ": label \"" + host::Abbreviated(e.label) + "\" must be a non-empty [A-Za-z0-9._=-] name");
    // an environment's label is a folder beside the grid's own files
    if (std::string(key) == "envs" && kGridFiles.count(e.label) > 0) {
      throw Error(where + ": label \"" + e.label + "\" is the name of one of the grid's own files (" + kGridFileList +
                  ") in its output folder");
    }
    if (!labels.insert(e.label).second) throw Error(where + ": label \"" + e.label + "\" is used twice");
    entries.push_back(std::move(e));
  }
  return entries;
}

// The runs of a grid with these axes and spec seeds, counted without expanding it. Over the
// combinations of the axes taken so far, `combinations` counts them and `seeds` the seeds
// they pass on (an entry's own seeds replace those of the entries around it).
double CountRuns(const std::vector<const std::vector<AxisEntry>*>& axes, size_t spec_seeds) {
  double combinations = 1, seeds = static_cast<double>(spec_seeds);
  for (const std::vector<AxisEntry>* axis : axes) {
    double own = 0, inheriting = 0;
    for (const AxisEntry& e : *axis) {
      if (e.seeds.empty()) {
        ++inheriting;
      } else {
        own += static_cast<double>(e.seeds.size());
      }
    }
    seeds = own * combinations + inheriting * seeds;
    combinations *= static_cast<double>(axis->size());
  }
  return seeds;
}

void Append(std::vector<std::pair<std::string, nlohmann::json>>& sets, const nlohmann::json& set) {
  for (const auto& [key, value] : set.items()) sets.emplace_back(key, value);
}

}  // namespace

std::vector<uint64_t> ReadSeeds(const nlohmann::json& list, const std::string& spec_name, const std::string& what) {
  if (!list.is_array() || list.empty()) throw Error(what + " must be a non-empty array of non-negative integers");
  std::vector<uint64_t> seeds;
  std::set<uint64_t> seen;
  for (const nlohmann::json& s : list) {
    if (!s.is_number_integer() || (!s.is_number_unsigned() && s.get<int64_t>() < 0)) {
      throw Error(spec_name + ": seed " + host::AbbreviatedJson(s) + " is not a non-negative integer");
    }
    if (!seen.insert(s.get<uint64_t>()).second) throw Error(spec_name + ": seed " + s.dump() + " is listed twice");
    seeds.push_back(s.get<uint64_t>());
  }
  return seeds;
}

std::filesystem::path GridOutput(const nlohmann::json& spec, const std::filesystem::path& base) {
  if (!spec.is_object()) throw Error("grid spec must be a JSON object");
  if (!spec.contains("format") || spec["format"] != kFormat)
    throw Error(std::string("grid spec: \"format\" must be \"") + kFormat + "\"");
  if (!spec.contains("out")) throw Error("grid spec: \"out\" (the output folder) is missing");
  if (!spec["out"].is_string() || spec["out"].get<std::string>().empty())
    throw Error("grid spec: \"out\" (the output folder) must be a non-empty string");
  const std::filesystem::path out = spec["out"].get<std::string>();
  return out.is_absolute() ? out : base / out;
}

std::vector<GridRun> ExpandGrid(const nlohmann::json& spec, const std::filesystem::path& base) {
  const std::filesystem::path out = GridOutput(spec, base);
  for (const auto& [k, v] : spec.items()) {
    static const std::set<std::string> known{"format", "out",  "description", "seeds",
                                             "set",    "envs", "algos",       "settings"};
    if (!known.count(k)) throw Error("grid spec has unknown key \"" + host::Abbreviated(k) + "\"");
  }
  if (!spec.contains("seeds")) throw Error("grid spec: \"seeds\" must be a non-empty array of non-negative integers");
  const std::vector<uint64_t> seeds = ReadSeeds(spec["seeds"], "grid spec", "grid spec: \"seeds\"");
  const nlohmann::json common = spec.value("set", nlohmann::json::object());
  if (!common.is_object()) throw Error("grid spec: \"set\" must be an object of --set keys");
  for (const char* reserved : {"seed"}) {
    if (common.contains(reserved))
      throw Error(std::string("grid spec: \"") + reserved + "\" comes from \"seeds\", not \"set\"");
  }
  const bool has_settings = spec.contains("settings");
  const std::vector<AxisEntry> envs = ReadAxis(spec, "envs", true, true),
                               settings = ReadAxis(spec, "settings", false, false),
                               algos = ReadAxis(spec, "algos", true, true);
  // refused before a run is made: a million seeds would take gigabytes to list
  const double count = CountRuns({&envs, &settings, &algos}, seeds.size());
  if (count > kMaxGridRuns) {
    char text[64];
    std::snprintf(text, sizeof text, "%.0f", count);
    throw Error(std::string("grid spec: it makes ") + text + " runs; a grid has at most " +
                std::to_string(kMaxGridRuns) + " (split it into several specs)");
  }
  std::vector<GridRun> runs;
  runs.reserve(static_cast<size_t>(count));
  for (const AxisEntry& env : envs) {
    for (const AxisEntry& setting : settings) {
      for (const AxisEntry& algo : algos) {
        // the innermost axis entry with seeds of its own decides
        const std::vector<uint64_t>& run_seeds = !algo.seeds.empty()      ? algo.seeds
                                                 : !setting.seeds.empty() ? setting.seeds
                                                 : !env.seeds.empty()     ? env.seeds
                                                                          : seeds;
        for (uint64_t seed : run_seeds) {
          GridRun run;
          run.algo = algo.name;
          run.env = env.name;
          run.seed = seed;
          // later entries win: common, then environment, setting and algorithm
          Append(run.sets, common);
          Append(run.sets, env.set);
          Append(run.sets, setting.set);
          Append(run.sets, algo.set);
          std::filesystem::path rel = env.label;
          if (has_settings) rel /= setting.label;
          rel /= algo.label;
          rel /= "seed-" + std::to_string(seed);
          run.dir = out / rel;
          run.name = rel.generic_string();
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

nlohmann::json GridRunUserConfig(const GridRun& run) {
  nlohmann::json user = nlohmann::json::object();
  for (const auto& [key, value] : run.sets) ApplySetting(user, key, value);
  user["seed"] = run.seed;
  return user;
}

GridRunState StateOf(const GridRun& run) {
  if (!host::NonFolderAt(run.dir).empty()) return GridRunState::kBlocked;
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(run.dir, ec))) return GridRunState::kNew;
  if (std::filesystem::exists(host::RunPaths{run.dir}.summary(), ec)) return GridRunState::kFinished;
  if (std::filesystem::exists(host::RunPaths{run.dir}.config(), ec)) return GridRunState::kResume;
  return GridRunState::kBlocked;
}

std::string BlockedReason(const GridRun& run) {
  const std::string obstacle = host::NonFolderAt(run.dir);
  return "'" + run.dir.string() + "' " +
         (obstacle.empty() ? "exists but holds no run (no config.json)" : "is no run directory: " + obstacle);
}

const char* StateName(GridRunState state) {
  switch (state) {
    case GridRunState::kNew:
      return "new";
    case GridRunState::kFinished:
      return "finished";
    case GridRunState::kResume:
      return "resume";
    case GridRunState::kBlocked:
      return "blocked";
  }
  return "?";
}

}  // namespace srl::experiment
