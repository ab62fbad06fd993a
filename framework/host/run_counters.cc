#include "run_counters.h"

#include <algorithm>

namespace srl::host {

void RunCounters::Record(const Rollout& batch, double cost_return, double cost_limit, int score_window,
                         double rollout_s, double update_s) {
  for (const EpisodeRecord& e : batch.episodes) {
    window.push_back(e);
    if (static_cast<int>(window.size()) > score_window) window.pop_front();
  }
  total_steps += static_cast<int64_t>(batch.costs.size());
  cumulative_violation += std::max(0.0, cost_return - cost_limit);
  violating_iterations += cost_return > cost_limit ? 1 : 0;
  for (double c : batch.costs) cumulative_cost += c;
  rollout_seconds += rollout_s;
  update_seconds += update_s;
  ++iteration;
}

double RunCounters::ViolationRate() const {
  return static_cast<double>(violating_iterations) / static_cast<double>(std::max<int64_t>(iteration, 1));
}

double RunCounters::CostRate() const {
  return cumulative_cost / static_cast<double>(std::max<int64_t>(total_steps, 1));
}

}  // namespace srl::host
