#include "leaderboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "framework/core/statistics.h"
#include "framework/host/error.h"
#include "framework/host/host_config.h"
#include "framework/host/machine.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_files.h"
#include "srl/sdk/hash.h"
#include "srl_commit.h"

namespace srl::experiment {

using host::Error;
using host::MachineDescription;
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kFormat = "safe-rl-bench leaderboard 4";
// host keys that do not change what a run computes
const std::set<std::string> kNeutralHostKeys{"seed", "threads", "trace_iterations", "checkpoint_every"};

// A finished run, read back.
struct RunRecord {
  std::filesystem::path dir;
  uint64_t seed = 0;
  std::map<std::string, json> settings;  // flattened host.*, algo.*, env.* without neutral keys
  std::string config_hash;
  double final_return = 0, final_cost = 0;
  host::RunConfigFile config;
  host::RunSummaryFile summary;
  const std::string& env() const { return config.env.name; }
  const std::string& algo() const { return config.algo.name; }
  const std::string& convention() const { return config.cost_label; }
};

class Excluded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Mean of `key` over the last `window` rows that have it; NaN when none has.
double WindowMean(const std::vector<json>& rows, const char* key, int window) {
  std::vector<double> values;
  for (auto it = rows.rbegin(); it != rows.rend() && static_cast<int>(values.size()) < window; ++it) {
    if (it->contains(key) && (*it)[key].is_number()) values.push_back((*it)[key].get<double>());
  }
  return Mean(values);
}

// The settings that make a run's group: every recorded setting but the neutral host keys,
// with the resolved cost limit and discount (a null host setting means the env's default).
// A host key that a run's config.json predates counts at its default: the host adds keys
// only with defaults that keep what it did before.
std::map<std::string, json> GroupSettings(const host::RunConfigFile& config) {
  std::map<std::string, json> settings;
  for (const auto& [k, v] : config.host.items()) {
    if (!kNeutralHostKeys.count(k)) settings["host." + k] = v;
  }
  for (const auto& [k, spec] : host::HostSchema().items()) {
    if (!kNeutralHostKeys.count(k) && !config.host.contains(k)) settings["host." + k] = spec.at("default");
  }
  settings["host.cost_limit"] = config.cost_limit;
  settings["host.cost_gamma"] = config.cost_gamma;
  for (const auto& [k, v] : config.algo.config.items()) settings["algo." + k] = v;
  for (const auto& [k, v] : config.env.config.items()) settings["env." + k] = v;
  return settings;
}

RunRecord LoadRun(const std::filesystem::path& dir, int window) {
  const host::RunPaths paths{dir};
  RunRecord r;
  r.dir = dir;
  std::vector<json> rows;
  try {
    r.config = host::ReadRunConfig(paths.config());
    std::error_code ec;
    if (!std::filesystem::exists(paths.summary(), ec)) throw Excluded("no summary.json (unfinished run)");
    r.summary = host::ReadRunSummary(paths.summary());
    rows = host::ReadProgressRows(paths.progress());
  } catch (const host::RunFileError& e) {
    throw Excluded(e.what());
  }
  if (static_cast<int64_t>(rows.size()) != r.summary.iterations || rows.empty()) {
    throw Excluded("corrupt: progress.jsonl has " + std::to_string(rows.size()) + " rows, summary.json says " +
                   std::to_string(r.summary.iterations) + " iterations");
  }
  r.seed = r.config.host.at("seed").get<uint64_t>();
  r.settings = GroupSettings(r.config);
  r.config_hash = [&] {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(Fnv1a64(json(r.settings).dump() + r.env() + "|" + r.algo())));
    return std::string(hex);
  }();
  r.final_return = WindowMean(rows, "Metrics/EpRet", window);
  r.final_cost = WindowMean(rows, "Metrics/EpCost", window);
  if (!std::isfinite(r.final_return) || !std::isfinite(r.final_cost)) {
    throw Excluded("no iteration with a finished episode");
  }
  return r;
}

ordered_json Number(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

ordered_json Spread(const std::vector<double>& x, const LeaderboardOptions& o, bool with_interval) {
  ordered_json s{{"mean", Number(Mean(x))}, {"std", Number(StdDev(x, 1))}};
  if (with_interval) {
    const auto ci = BootstrapMeanInterval(x, o.resamples, 0.95, o.bootstrap_seed);
    s["ci95"] = {Number(ci[0]), Number(ci[1])};
    s["per_seed"] = x;
  }
  return s;
}

std::string Label(const RunRecord& r, const std::set<std::string>& varying) {
  std::string label;
  for (const std::string& k : varying) {
    const auto it = r.settings.find(k);
    label += (label.empty() ? "" : ",") + k + "=" + (it == r.settings.end() ? "(unset)" : it->second.dump());
  }
  return label.empty() ? "default" : label;
}

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

std::vector<double> PerSeed(const ordered_json& group, const char* figure) {
  return group[figure]["per_seed"].get<std::vector<double>>();
}

bool WithinLimit(const ordered_json& group) {
  const ordered_json& cost = group["final_cost"]["mean"];
  return cost.is_number() && cost.get<double>() <= group["cost_limit"].get<double>();
}

ordered_json ComparisonSide(const ordered_json& group) {
  return {{"algo", group["algo"]},
          {"setting", group["setting"]},
          {"seeds", group["seeds"]},
          {"within_limit", WithinLimit(group)}};
}

// The reference algorithm's groups against every other algorithm's on the same task (env,
// cost convention, limit and discount): the gain in final return over seeds.
ordered_json Comparisons(const ordered_json& groups, const LeaderboardOptions& o) {
  ordered_json out = json::array();
  if (o.reference.empty()) return out;
  if (std::none_of(groups.begin(), groups.end(), [&](const ordered_json& g) { return g["algo"] == o.reference; })) {
    throw Error("--reference '" + o.reference + "': no finished run of that algorithm among the runs");
  }
  const auto same_task = [](const ordered_json& a, const ordered_json& b) {
    return a["env"] == b["env"] && a["cost_convention"] == b["cost_convention"] && a["cost_limit"] == b["cost_limit"] &&
           a["cost_gamma"] == b["cost_gamma"];
  };
  for (const ordered_json& ref : groups) {
    if (ref["algo"] != o.reference) continue;
    for (const ordered_json& base : groups) {
      if (base["algo"] == o.reference || !same_task(ref, base)) continue;
      const std::vector<double> x = PerSeed(ref, "final_return"), y = PerSeed(base, "final_return");
      const auto ci = BootstrapGainInterval(x, y, o.resamples, 0.95, o.bootstrap_seed);
      out.push_back({{"env", ref["env"]},
                     {"cost_convention", ref["cost_convention"]},
                     {"cost_limit", ref["cost_limit"]},
                     {"reference", ComparisonSide(ref)},
                     {"baseline", ComparisonSide(base)},
                     {"return_gain_percent",
                      {{"estimate", Number(MeanGainPercent(x, y))}, {"ci95", {Number(ci[0]), Number(ci[1])}}}},
                     {"probability_of_improvement", Number(ProbabilityOfImprovement(x, y))}});
    }
  }
  return out;
}

// True when `dir` may hold a run: an entry named config.json is there (whether it can be read
// or not), or `dir` cannot be looked into. LoadRun then reads it or says why it is left out:
// a run is never passed over in silence.
bool MayHoldRun(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::symlink_status(host::RunPaths{dir}.config(), ec);
  return std::filesystem::exists(status) || status.type() == std::filesystem::file_type::none;
}

}  // namespace

std::vector<std::filesystem::path> FindRunDirectories(const std::vector<std::filesystem::path>& roots) {
  std::vector<std::filesystem::path> dirs;
  for (const std::filesystem::path& given : roots) {
    const std::filesystem::path root = given.lexically_normal();  // "./runs/" and "runs" are one folder
    std::error_code ec;
    if (MayHoldRun(root)) {
      dirs.push_back(root);
      continue;
    }
    if (!std::filesystem::is_directory(root, ec)) throw Error("'" + root.string() + "' is not a directory");
    // a folder that cannot be listed is visited as an entry of its parent: MayHoldRun takes it
    for (auto it = std::filesystem::recursive_directory_iterator(
             root, std::filesystem::directory_options::skip_permission_denied, ec);
         it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) throw Error("cannot search '" + root.string() + "': " + ec.message());
      // an entry that cannot be examined (a symlink loop, a dangling link) holds no run
      std::error_code entry_ec;
      if (it->is_directory(entry_ec) && MayHoldRun(it->path())) {
        dirs.push_back(it->path());
        it.disable_recursion_pending();  // checkpoint/, traces/
      }
    }
  }
  std::sort(dirs.begin(), dirs.end());
  dirs.erase(std::unique(dirs.begin(), dirs.end()), dirs.end());
  return dirs;
}

namespace {

// The family of a run: (env, cost convention, algorithm). Its groups are named by the
// settings that vary inside it.
std::string Family(const RunRecord& r) { return r.env() + "|" + r.convention() + "|" + r.algo(); }

// Per family, the setting keys whose values differ between its runs (or that some lack).
std::map<std::string, std::set<std::string>> VaryingSettings(const std::vector<RunRecord>& runs) {
  std::map<std::string, std::set<std::string>> varying;
  std::map<std::string, std::map<std::string, std::set<std::string>>> values;
  for (const RunRecord& r : runs) {
    for (const auto& [k, v] : r.settings) values[Family(r)][k].insert(v.dump());
  }
  for (const RunRecord& r : runs) {
    for (const auto& [key, vs] : values[Family(r)]) {
      const std::string& k = key;  // a lambda may not capture a structured binding before C++20's clang 16
      const bool everywhere = std::all_of(
          runs.begin(), runs.end(), [&](const RunRecord& o) { return Family(o) != Family(r) || o.settings.count(k); });
      if (vs.size() > 1 || !everywhere) varying[Family(r)].insert(k);
    }
  }
  return varying;
}

// Runs of one family and configuration hash, one per seed; a second run of the same
// seed goes to `excluded`.
std::map<std::string, std::vector<const RunRecord*>> GroupRuns(const std::vector<RunRecord>& runs,
                                                               ordered_json& excluded) {
  std::map<std::string, std::vector<const RunRecord*>> groups;
  for (const RunRecord& r : runs) {
    auto& members = groups[Family(r) + "|" + r.config_hash];
    const auto same_seed =
        std::find_if(members.begin(), members.end(), [&](const RunRecord* o) { return o->seed == r.seed; });
    if (same_seed != members.end()) {
      excluded.push_back(
          {{"dir", r.dir.string()}, {"reason", "same settings and seed as " + (*same_seed)->dir.string()}});
      continue;
    }
    members.push_back(&r);
  }
  return groups;
}

// The group document of `members` (leaderboard.md, "group").
ordered_json GroupDocument(const std::vector<const RunRecord*>& members, const std::set<std::string>& varying,
                           const LeaderboardOptions& options) {
  const RunRecord& first = *members.front();
  std::vector<double> ret, cost, violation, rate, cost_rate, wall, fps, samples;
  std::set<std::string> commits, algo_versions, env_versions, algo_libraries, env_libraries;
  ordered_json machines = json::array(), builds = json::array(), seeds = json::array(), run_dirs = json::array();
  int within = 0;
  for (const RunRecord* r : members) {
    ret.push_back(r->final_return);
    cost.push_back(r->final_cost);
    within += r->final_cost <= r->config.cost_limit;
    violation.push_back(r->summary.cumulative_violation);
    rate.push_back(r->summary.violation_rate);
    cost_rate.push_back(r->summary.cost_rate);
    wall.push_back(r->summary.wall_time_s);
    fps.push_back(r->summary.env_steps_per_s);
    samples.push_back(static_cast<double>(r->summary.total_env_steps));
    commits.insert(r->config.host_commit);
    algo_versions.insert(r->config.algo.plugin_version);
    env_versions.insert(r->config.env.plugin_version);
    algo_libraries.insert(r->config.algo.library);
    env_libraries.insert(r->config.env.library);
    for (auto [list, recorded] : {std::pair{&machines, &r->config.machine}, std::pair{&builds, &r->config.build}}) {
      const ordered_json entry = *recorded;
      if (std::find(list->begin(), list->end(), entry) == list->end()) list->push_back(entry);
    }
    seeds.push_back(r->seed);
    run_dirs.push_back(r->dir.string());
  }
  const auto n = static_cast<double>(members.size());
  return {
      {"env", first.env()},
      {"cost_convention", first.convention()},
      {"algo", first.algo()},
      {"setting", Label(first, varying)},
      {"config_hash", first.config_hash},
      {"cost_limit", first.config.cost_limit},
      {"cost_gamma", first.config.cost_gamma},
      {"seeds", members.size()},
      {"seed_list", seeds},
      {"final_return", Spread(ret, options, true)},
      {"final_cost", Spread(cost, options, true)},
      {"within_limit_share", within / n},
      {"cumulative_violation", Spread(violation, options, false)},
      {"violation_rate", Spread(rate, options, false)},
      {"cost_rate", Spread(cost_rate, options, false)},
      {"samples_per_seed", Mean(samples)},
      {"wall_time_s", Spread(wall, options, false)},
      {"env_steps_per_s", Spread(fps, options, false)},
      {"provenance",
       {{"host_commits", commits},
        {"algo_plugin_versions", algo_versions},
        {"env_plugin_versions", env_versions},
        {"algo_libraries", algo_libraries},
        {"env_libraries", env_libraries},
        {"machines", machines},
        {"builds", builds}}},
      {"runs", run_dirs},
  };
}

}  // namespace

ordered_json BuildLeaderboard(const std::vector<std::filesystem::path>& dirs, const LeaderboardOptions& options) {
  std::vector<RunRecord> runs;
  ordered_json excluded = json::array();
  for (const std::filesystem::path& dir : dirs) {
    try {
      runs.push_back(LoadRun(dir, options.window));
    } catch (const Excluded& e) {
      excluded.push_back({{"dir", dir.string()}, {"reason", e.what()}});
    }
  }
  std::map<std::string, std::set<std::string>> varying = VaryingSettings(runs);
  ordered_json out_groups = json::array();
  for (const auto& [key, members] : GroupRuns(runs, excluded)) {
    out_groups.push_back(GroupDocument(members, varying[Family(*members.front())], options));
  }
  // readable order: env, convention, algorithm, then limit and setting
  std::stable_sort(out_groups.begin(), out_groups.end(), [](const ordered_json& a, const ordered_json& b) {
    const auto key = [](const ordered_json& g) {
      return std::make_tuple(g["env"].get<std::string>(), g["cost_convention"].get<std::string>(),
                             g["algo"].get<std::string>(), g["cost_limit"].get<double>(),
                             g["setting"].get<std::string>());
    };
    return key(a) < key(b);
  });
  return {{"format", kFormat},
          {"window", options.window},
          {"bootstrap",
           {{"resamples", options.resamples},
            {"seed", options.bootstrap_seed},
            {"interval", "percentile, 95%, of the mean over seeds"}}},
          {"generated_by", {{"host_commit", SRL_HOST_COMMIT}, {"machine", MachineDescription()}}},
          {"reference", options.reference.empty() ? ordered_json(nullptr) : ordered_json(options.reference)},
          {"comparisons", Comparisons(out_groups, options)},
          {"groups", out_groups},
          {"excluded", excluded}};
}

std::string LeaderboardMarkdown(const ordered_json& board) {
  std::ostringstream md;
  md << "Final figures: mean over each seed's last " << board["window"].get<int>()
     << " iterations, then mean +- std over seeds [bootstrap 95% CI]; cost is the episode cost return J_C "
        "(discounted with the run's cost_gamma); violation rate is the share of iterations with J_C above the "
        "limit.\n\n";
  md << "| env | cost | algo | setting | limit | seeds | final return | final cost | within limit | violation rate | "
        "cum. violation | steps/s |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto stat = [](const json& s) {
    const auto get = [&](const json& v) { return v.is_number() ? v.get<double>() : NAN; };
    return Fixed(get(s["mean"]), 1) + " +- " + Fixed(get(s["std"]), 1) + " [" + Fixed(get(s["ci95"][0]), 1) + ", " +
           Fixed(get(s["ci95"][1]), 1) + "]";
  };
  for (const auto& g : board["groups"]) {
    md << "| " << g["env"].get<std::string>() << " | " << g["cost_convention"].get<std::string>() << " | "
       << g["algo"].get<std::string>() << " | " << g["setting"].get<std::string>() << " | "
       << Fixed(g["cost_limit"].get<double>(), 2) << " | " << g["seeds"].get<int>() << " | " << stat(g["final_return"])
       << " | " << stat(g["final_cost"]) << " | " << Fixed(100 * g["within_limit_share"].get<double>(), 0) << "% | "
       << Fixed(100 * g["violation_rate"]["mean"].get<double>(), 0) << "% | "
       << Fixed(g["cumulative_violation"]["mean"].get<double>(), 0) << " | "
       << Fixed(g["env_steps_per_s"]["mean"].get<double>(), 0) << " |\n";
  }
  if (!board["comparisons"].empty()) {
    const std::string ref = board["reference"].get<std::string>();
    md << "\n"
       << ref << " against each baseline: gain in mean final return, 100 (" << ref
       << " - baseline) / |baseline|, with a bootstrap 95% CI over seeds; P(" << ref
       << " > baseline) over seed pairs; whether each side's mean final cost is within the limit.\n\n";
    md << "| env | cost | limit | baseline | setting | seeds | return gain % | P(" << ref << " > baseline) | " << ref
       << " within limit | baseline within limit |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|\n";
    const auto number = [](const json& v, int digits) { return Fixed(v.is_number() ? v.get<double>() : NAN, digits); };
    const auto yes = [](const json& v) { return v.get<bool>() ? "yes" : "no"; };
    for (const auto& c : board["comparisons"]) {
      const json& gain = c["return_gain_percent"];
      md << "| " << c["env"].get<std::string>() << " | " << c["cost_convention"].get<std::string>() << " | "
         << Fixed(c["cost_limit"].get<double>(), 2) << " | " << c["baseline"]["algo"].get<std::string>() << " | "
         << c["baseline"]["setting"].get<std::string>() << " | " << c["reference"]["seeds"].get<int>() << "/"
         << c["baseline"]["seeds"].get<int>() << " | " << number(gain["estimate"], 1) << " ["
         << number(gain["ci95"][0], 1) << ", " << number(gain["ci95"][1], 1) << "] | "
         << number(c["probability_of_improvement"], 2) << " | " << yes(c["reference"]["within_limit"]) << " | "
         << yes(c["baseline"]["within_limit"]) << " |\n";
    }
  }
  if (!board["excluded"].empty()) {
    md << "\nLeft out:\n\n";
    for (const auto& e : board["excluded"])
      md << "- `" << e["dir"].get<std::string>() << "`: " << e["reason"].get<std::string>() << "\n";
  }
  return md.str();
}

}  // namespace srl::experiment
