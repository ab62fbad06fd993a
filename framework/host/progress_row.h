// The progress row of one iteration (progress.jsonl / progress.csv): the episode window's
// figures (each environment metric's episode sum among them), the batch's training figures,
// the algorithm's statistics, the safety counters and the timings, under the documented
// column names.
#ifndef SRL_HOST_PROGRESS_ROW_H_
#define SRL_HOST_PROGRESS_ROW_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "critics.h"
#include "evaluation.h"
#include "run_counters.h"

namespace srl::host {

// What one iteration measured besides the run's counters.
struct IterationFigures {
  int64_t episodes_ended = 0;             // in this batch
  int64_t steps = 0;                      // of this batch
  std::vector<std::string> metric_names;  // the environment's, for the Metrics/EpSum/* columns
  double cost_return = 0.0;               // J_C the update was given
  double cost_limit = 0.0;
  double kl = 0.0, entropy = 0.0;  // batch means after the update
  nlohmann::json policy_std;       // mean std of a Gaussian policy; null for a categorical one
  double lr = 0.0;                 // the policy's learning rate this iteration
  Critics::Losses critic_losses;
  nlohmann::json algo_stats;  // the plugin's statistics, logged as Algo/<key>
  double rollout_s = 0.0, update_s = 0.0, total_s = 0.0;
  bool eval_columns = false;      // the run evaluates (eval_every): the row has Eval/* columns
  std::vector<EvalEpisode> eval;  // this iteration's evaluation; empty when it had none
  double eval_s = 0.0;
};

// The row after `counters` recorded the iteration `figures` describes.
nlohmann::ordered_json ProgressRow(const RunCounters& counters, const IterationFigures& figures);

}  // namespace srl::host

#endif  // SRL_HOST_PROGRESS_ROW_H_
