// Per-timestep traces of an iteration's episodes (e.g. the robot's speed against time in the
// episode), masked by the episodes still alive at each timestep. An episode that terminated
// before step t is dead at t; one cut by the time limit or by the batch's end before t is
// censored (its fate is unknown) and counts neither way. The zero-padded mean, which averages
// dead episodes in as zeros (how the FOCOPS review drew its speed plot), is kept alongside
// for comparison.
#ifndef SRL_HOST_TRACE_H_
#define SRL_HOST_TRACE_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sampler.h"

namespace srl::host {

// The trace document of one batch: every env metric and the per-step cost, per timestep t:
// alive, dead and censored episode counts, the alive fraction alive / (alive + dead), and per
// series the mean and std over the alive episodes and the zero-padded mean.
nlohmann::ordered_json BuildTrace(const Rollout& rollout, const std::vector<std::string>& metric_names,
                                  int64_t steps_per_instance, int64_t iteration);

}  // namespace srl::host

#endif  // SRL_HOST_TRACE_H_
