#include "eval_command.h"

#include <cstdio>
#include <vector>

#include "framework/core/statistics.h"
#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/evaluation.h"
#include "framework/host/plain_name.h"
#include "framework/host/policy_export.h"
#include "framework/host/run_directory.h"
#include "framework/host/trained_run.h"

#include "srl_commit.h"

namespace srl::app {
namespace {

using host::Error;
using nlohmann::ordered_json;

constexpr int kResamples = 10000;

struct Figures {
  double mean, std;
  std::array<double, 2> interval;
};

Figures Summarize(const std::vector<double>& x) {
  return {Mean(x), StdDev(x, 1), BootstrapMeanInterval(x, kResamples, 0.95, /*seed=*/0)};
}

ordered_json FiguresJson(const Figures& f) {
  return {{"mean", f.mean}, {"std", f.std}, {"ci95", {f.interval[0], f.interval[1]}}};
}

// Each metric's episode sums, summarized, by metric name.
std::vector<std::pair<std::string, Figures>> MetricSums(const std::vector<std::string>& names,
                                                        const std::vector<host::EvalEpisode>& episodes) {
  std::vector<std::pair<std::string, Figures>> sums;
  for (size_t m = 0; m < names.size(); ++m) {
    std::vector<double> x;
    for (const host::EvalEpisode& e : episodes) x.push_back(e.metric_sums[m]);
    sums.emplace_back(names[m], Summarize(x));
  }
  return sums;
}

void PrintTable(const EvalRequest& r, const host::TrainedRun& run, const std::vector<host::EvalEpisode>& episodes,
                const std::vector<std::pair<std::string, Figures>>& rows,
                const std::vector<std::pair<std::string, Figures>>& metric_sums, double limit) {
  std::printf("eval of %s (%s, iteration %lld), mode %s, %zu episodes\n", r.run.c_str(), run.checkpoint_label.c_str(),
              static_cast<long long>(run.trainer->iteration()), r.mode.c_str(), episodes.size());
  std::printf("  %-12s %12s %10s   %s\n", "", "mean", "std", "95% interval of the mean");
  for (const auto& [label, f] : rows) {
    std::printf("  %-12s %12.3f %10.3f   [%.3f, %.3f]\n", label.c_str(), f.mean, f.std, f.interval[0], f.interval[1]);
  }
  if (!metric_sums.empty()) std::printf("  per episode, the sum of each metric of the environment:\n");
  for (const auto& [name, f] : metric_sums) {
    std::printf("  %-12s %12.3f %10.3f   [%.3f, %.3f]\n", name.c_str(), f.mean, f.std, f.interval[0], f.interval[1]);
  }
  int64_t terminated = 0;
  for (const host::EvalEpisode& e : episodes) terminated += e.terminated ? 1 : 0;
  std::printf("  cost limit %.3f: the mean cost is %s\n", limit, rows[1].second.mean <= limit ? "within" : "above");
  std::printf("  episode ends: %lld terminated, %lld at the time limit\n", static_cast<long long>(terminated),
              static_cast<long long>(episodes.size()) - static_cast<long long>(terminated));
}

}  // namespace

int RunEval(const EvalRequest& r, const host::PluginRegistry& registry) {
  if (r.mode != "mean" && r.mode != "sample") throw Error("--mode '" + r.mode + "' is neither mean nor sample");
  if (r.episodes < 1) throw Error("--episodes must be at least 1");
  // a file of RUN/eval/, never a path that could reach the run's own files
  if (!r.name.empty() && !host::IsPlainName(r.name)) {
    throw Error("--name '" + r.name + "' " + host::kPlainNameRule);
  }
  host::TrainedRun run = host::OpenTrainedRun(registry, r.run, r.checkpoint);
  const host::HostConfig& config = run.setup.config;
  const nlohmann::json env_config = host::EnvConfigWith(run, r.env_overrides);
  host::EnvInstance env(run.setup.env, env_config);
  const uint64_t seed = r.seed.value_or(config.seed);

  // the episodes, by the exported policy (mean) or as training samples its actions
  const exported::Policy exported =
      host::ExportPolicy(run.trainer->policy(), run.trainer->normalizer(), config, run.trainer->spec());
  Policy<host::NetScalar> policy = run.trainer->policy();
  Rng action_rng = Rng::Stream(seed, "evaluation_actions");
  const host::Actor actor = r.mode == "mean" ? host::MeanActor(exported)
                                             : host::SampleActor(policy, run.trainer->normalizer(), config, action_rng);
  const std::vector<uint64_t> seeds = host::EpisodeSeeds(seed, "evaluation", 0, r.episodes);
  const std::vector<host::EvalEpisode> episodes = host::RunEpisodes(env, actor, seeds, config.cost_gamma);

  const std::vector<std::string> metric_names = env.metric_names();
  std::vector<double> rets, costs, cost_sums, lengths;
  ordered_json list = ordered_json::array();
  for (const host::EvalEpisode& e : episodes) {
    rets.push_back(e.ret), costs.push_back(e.cost_return), cost_sums.push_back(e.cost_sum);
    lengths.push_back(static_cast<double>(e.length));
    ordered_json sums = ordered_json::object();
    for (size_t m = 0; m < metric_names.size(); ++m) sums[metric_names[m]] = e.metric_sums[m];
    list.push_back({{"seed", e.seed},
                    {"return", e.ret},
                    {"cost_return", e.cost_return},
                    {"cost_sum", e.cost_sum},
                    {"length", e.length},
                    {"end", e.terminated ? "terminated" : "time_limit"},
                    {"metric_sums", sums}});
  }
  const std::vector<std::pair<std::string, Figures>> metric_sums = MetricSums(metric_names, episodes);
  const std::vector<std::pair<std::string, Figures>> rows = {{"return", Summarize(rets)},
                                                             {"cost (J_C)", Summarize(costs)},
                                                             {"cost sum", Summarize(cost_sums)},
                                                             {"length", Summarize(lengths)}};
  ordered_json doc;
  doc["format"] = "safe-rl-bench eval 1";
  doc["command"] = r.command_line;
  doc["host_commit"] = SRL_HOST_COMMIT;
  doc["run"] = {{"algo", run.recorded.algo.name},
                {"env", run.recorded.env.name},
                {"seed", config.seed},
                {"host_commit", run.recorded.host_commit}};
  doc["checkpoint"] = {{"name", run.checkpoint_label}, {"iteration", run.trainer->iteration()}};
  doc["mode"] = r.mode;
  doc["seed"] = seed;
  doc["env_config"] = env_config;
  doc["env_overrides"] = r.env_overrides;
  doc["cost_limit"] = config.cost_limit;
  doc["cost_gamma"] = config.cost_gamma;
  doc["return"] = FiguresJson(rows[0].second);
  doc["cost_return"] = FiguresJson(rows[1].second);
  doc["cost_sum"] = FiguresJson(rows[2].second);
  doc["length"] = FiguresJson(rows[3].second);
  doc["within_limit"] = rows[1].second.mean <= config.cost_limit;
  doc["metric_sums"] = ordered_json::object();
  for (const auto& [name, f] : metric_sums) doc["metric_sums"][name] = FiguresJson(f);
  doc["bootstrap"] = {{"resamples", kResamples}, {"level", 0.95}, {"seed", 0}};
  doc["episodes"] = list;

  const std::filesystem::path dir = run.paths.eval_dir();
  const std::filesystem::path file = dir / ((r.name.empty() ? run.checkpoint_label + "-" + r.mode : r.name) + ".json");
  host::CreateFolder(dir, "eval folder");
  host::WriteFileAtomically(file, doc.dump(2) + "\n");
  PrintTable(r, run, episodes, rows, metric_sums, config.cost_limit);
  std::printf("wrote %s\n", file.string().c_str());
  return 0;
}

}  // namespace srl::app
