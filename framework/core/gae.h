// Generalized advantage estimation over one contiguous segment of steps, with episode
// ends distinguished as termination (no bootstrap) or truncation (bootstrap).
#ifndef SRL_CORE_GAE_H_
#define SRL_CORE_GAE_H_

#include <cstdint>
#include <span>

namespace srl {

// How a step ended its episode, if it did.
enum class StepEnd : uint8_t {
  kNone = 0,        // the episode goes on at the next step of the segment
  kTerminated = 1,  // the MDP ended: the value after it is 0
  kTruncated = 2,   // cut by a time limit or by the segment's end: bootstrap
};

// For each step t: delta_t = r_t + gamma * V_next_t - V_t, with V_next_t = values[t + 1]
// (kNone), 0 (kTerminated) or bootstrap[t] (kTruncated; bootstrap is read only there);
// A_t = delta_t + gamma * lambda * A_{t+1} within an episode. The last step of the
// segment must not be kNone. Writes advantages and targets (V_t + A_t).
void ComputeGae(std::span<const double> rewards, std::span<const double> values, std::span<const double> bootstrap,
                std::span<const StepEnd> ends, double gamma, double lambda, std::span<double> advantages,
                std::span<double> targets);

}  // namespace srl

#endif  // SRL_CORE_GAE_H_
