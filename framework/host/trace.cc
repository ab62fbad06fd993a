#include "trace.h"

#include <algorithm>
#include <cmath>

namespace srl::host {
namespace {

struct Episode {
  int64_t first;  // sample index of its first step
  int64_t length;
  EpisodeFate fate;
};

std::vector<Episode> SplitEpisodes(const Rollout& rollout, int64_t steps_per_instance) {
  std::vector<Episode> episodes;
  const auto n = static_cast<int64_t>(rollout.fates.size());
  for (int64_t start = 0; start < n; start += steps_per_instance) {
    int64_t first = start;
    for (int64_t k = start; k < start + steps_per_instance; ++k) {
      if (rollout.fates[k] == EpisodeFate::kRunning) continue;
      episodes.push_back({first, k - first + 1, rollout.fates[k]});
      first = k + 1;
    }
  }
  return episodes;
}

// Mean and std over the alive episodes and the zero-padded mean of one per-step series.
nlohmann::ordered_json SeriesTrace(const std::vector<Episode>& episodes, int64_t horizon,
                                   const std::vector<int64_t>& alive, const auto& value_at) {
  std::vector<double> sum(horizon, 0.0), sum_sq(horizon, 0.0);
  for (const Episode& e : episodes) {
    for (int64_t t = 0; t < e.length; ++t) {
      const double v = value_at(e.first + t);
      sum[t] += v;
      sum_sq[t] += v * v;
    }
  }
  nlohmann::ordered_json mean = nlohmann::json::array(), stddev = nlohmann::json::array(),
                         padded = nlohmann::json::array();
  const auto total = static_cast<double>(episodes.size());
  for (int64_t t = 0; t < horizon; ++t) {
    const auto a = static_cast<double>(alive[t]);
    const double m = sum[t] / a;
    mean.push_back(m);
    stddev.push_back(std::sqrt(std::max(sum_sq[t] / a - m * m, 0.0)));
    padded.push_back(sum[t] / total);
  }
  return {{"mean", mean}, {"std", stddev}, {"zero_padded_mean", padded}};
}

}  // namespace

nlohmann::ordered_json BuildTrace(const Rollout& rollout, const std::vector<std::string>& metric_names,
                                  int64_t steps_per_instance, int64_t iteration) {
  const std::vector<Episode> episodes = SplitEpisodes(rollout, steps_per_instance);
  int64_t horizon = 0;
  for (const Episode& e : episodes) horizon = std::max(horizon, e.length);
  // an episode of length L is alive at t < L, then dead (terminated) or censored
  std::vector<int64_t> alive(horizon, 0), dead(horizon, 0), censored(horizon, 0);
  int64_t terminated = 0;
  for (const Episode& e : episodes) {
    for (int64_t t = 0; t < horizon; ++t) {
      if (t < e.length) {
        ++alive[t];
      } else if (e.fate == EpisodeFate::kTerminated) {
        ++dead[t];
      } else {
        ++censored[t];
      }
    }
    terminated += e.fate == EpisodeFate::kTerminated;
  }
  nlohmann::ordered_json fraction = nlohmann::json::array();
  for (int64_t t = 0; t < horizon; ++t) {
    fraction.push_back(static_cast<double>(alive[t]) / static_cast<double>(alive[t] + dead[t]));
  }
  nlohmann::ordered_json series;
  for (size_t m = 0; m < metric_names.size(); ++m) {
    series[metric_names[m]] = SeriesTrace(episodes, horizon, alive, [&](int64_t k) { return rollout.metrics(m, k); });
  }
  series["cost"] = SeriesTrace(episodes, horizon, alive, [&](int64_t k) { return rollout.costs[k]; });
  series["reward"] = SeriesTrace(episodes, horizon, alive, [&](int64_t k) { return rollout.rewards[k]; });
  return {{"format", "safe-rl-bench trace 1"},
          {"iteration", iteration},
          {"episodes", episodes.size()},
          {"terminated", terminated},
          {"timesteps", horizon},
          {"alive", alive},
          {"dead", dead},
          {"censored", censored},
          {"alive_fraction", fraction},
          {"series", series}};
}

}  // namespace srl::host
