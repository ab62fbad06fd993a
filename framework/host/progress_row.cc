#include "progress_row.h"

#include <algorithm>
#include <string>
#include <vector>

#include "framework/core/statistics.h"

namespace srl::host {
namespace {

nlohmann::json MeanOrNull(const std::vector<double>& x) {
  return x.empty() ? nlohmann::json(nullptr) : nlohmann::json(Mean(x));
}

// Window statistics of one episode field: mean, std, min, max (null when empty).
void AddWindow(nlohmann::ordered_json& row, const std::string& name, const std::vector<double>& x) {
  if (x.empty()) {
    for (const char* suffix : {"", "Std", "Min", "Max"}) row[name + suffix] = nullptr;
    return;
  }
  row[name] = Mean(x);
  row[name + "Std"] = StdDev(x, 0);
  row[name + "Min"] = *std::min_element(x.begin(), x.end());
  row[name + "Max"] = *std::max_element(x.begin(), x.end());
}

// The Eval/* columns: the evaluation's means, null on an iteration without one.
void AddEvaluation(nlohmann::ordered_json& row, const std::vector<EvalEpisode>& episodes, double seconds) {
  std::vector<double> rets, costs, cost_sums, lens;
  for (const EvalEpisode& e : episodes) {
    rets.push_back(e.ret), costs.push_back(e.cost_return), cost_sums.push_back(e.cost_sum);
    lens.push_back(static_cast<double>(e.length));
  }
  row["Eval/EpRet"] = MeanOrNull(rets);
  row["Eval/EpRetStd"] = rets.empty() ? nlohmann::json(nullptr) : nlohmann::json(StdDev(rets, 0));
  row["Eval/EpCost"] = MeanOrNull(costs);
  row["Eval/EpCostSum"] = MeanOrNull(cost_sums);
  row["Eval/EpLen"] = MeanOrNull(lens);
  row["Eval/Episodes"] = static_cast<int64_t>(episodes.size());
  row["Time/Eval"] = seconds;
}

}  // namespace

nlohmann::ordered_json ProgressRow(const RunCounters& counters, const IterationFigures& f) {
  std::vector<double> rets, costs, cost_sums, lens;
  for (const EpisodeRecord& e : counters.window) {
    rets.push_back(e.ret), costs.push_back(e.cost_return), cost_sums.push_back(e.cost_sum);
    lens.push_back(static_cast<double>(e.length));
  }
  nlohmann::ordered_json row;
  row["Iteration"] = counters.iteration;
  row["TotalEnvSteps"] = counters.total_steps;
  AddWindow(row, "Metrics/EpRet", rets);
  AddWindow(row, "Metrics/EpCost", costs);
  AddWindow(row, "Metrics/EpCostSum", cost_sums);
  row["Metrics/EpLen"] = MeanOrNull(lens);
  row["Metrics/EpisodesEnded"] = f.episodes_ended;
  for (size_t m = 0; m < f.metric_names.size(); ++m) {
    std::vector<double> sums;
    for (const EpisodeRecord& e : counters.window) sums.push_back(e.metric_sums[m]);
    row["Metrics/EpSum/" + f.metric_names[m]] = MeanOrNull(sums);
  }
  row["Train/CostReturn"] = f.cost_return;
  row["Train/CostLimit"] = f.cost_limit;
  row["Train/KL"] = f.kl;
  row["Train/Entropy"] = f.entropy;
  row["Train/PolicyStd"] = f.policy_std;
  row["Train/LR"] = f.lr;
  row["Loss/Value"] = f.critic_losses.value;
  row["Loss/CostValue"] = f.critic_losses.cost_value;
  for (const auto& [key, value] : f.algo_stats.items()) row["Algo/" + key] = value;
  row["Safety/CumulativeViolation"] = counters.cumulative_violation;
  row["Safety/ViolationRate"] = counters.ViolationRate();
  row["Safety/CumulativeCost"] = counters.cumulative_cost;
  row["Safety/CostRate"] = counters.CostRate();
  row["Time/Rollout"] = f.rollout_s;
  row["Time/Update"] = f.update_s;
  row["Time/Total"] = f.total_s;
  const double steps = static_cast<double>(f.steps);
  row["Time/FPS"] = steps / std::max(f.rollout_s + f.update_s, 1e-9);
  row["Time/RolloutFPS"] = steps / std::max(f.rollout_s, 1e-9);
  if (f.eval_columns) AddEvaluation(row, f.eval, f.eval_s);
  return row;
}

}  // namespace srl::host
