// The running totals of one run: iterations and steps done, the safety counters, the
// time spent, and the window of the last episodes the logged means are taken over.
#ifndef SRL_HOST_RUN_COUNTERS_H_
#define SRL_HOST_RUN_COUNTERS_H_

#include <cstdint>
#include <deque>
#include <vector>

#include "sampler.h"

namespace srl::host {

struct RunCounters {
  int64_t iteration = 0;  // completed iterations
  int64_t total_steps = 0;
  double cumulative_violation = 0.0;  // sum over iterations of max(0, J_C - b)
  int64_t violating_iterations = 0;   // iterations with J_C > b
  double cumulative_cost = 0.0;       // undiscounted cost of every step so far
  double elapsed_before = 0.0;        // wall seconds of the run before this session
  double rollout_seconds = 0.0;       // sampling time of all iterations so far
  double update_seconds = 0.0;        // advantage, critic and policy-update time so far
  std::deque<EpisodeRecord> window;   // the last score_window finished episodes

  // Counts one finished iteration: its batch, its cost return J_C against limit b, and
  // its sampling and update seconds.
  void Record(const Rollout& batch, double cost_return, double cost_limit, int score_window, double rollout_s,
              double update_s);

  // Fraction of iterations with J_C > b, and cost per step (0 before the first).
  double ViolationRate() const;
  double CostRate() const;
};

}  // namespace srl::host

#endif  // SRL_HOST_RUN_COUNTERS_H_
