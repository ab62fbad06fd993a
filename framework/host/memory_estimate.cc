#include "memory_estimate.h"

#include <algorithm>
#include <cstdio>

#include "error.h"

namespace srl::host {
namespace {

// The memory a run may plan for; the machines this is run on have a few tens of GiB.
constexpr double kMaxRunBytes = 16.0 * (1 << 30);

}  // namespace

void CheckMemoryNeeds(const HostConfig& c, const srl_env_spec& spec) {
  const double out = spec.action_kind == SRL_SPACE_BOX ? spec.action_dim : spec.num_actions;
  const auto parameters = [&](double outputs) {
    double p = 0.0, in = spec.obs_dim;
    for (int h : c.hidden_sizes) p += (in + 1) * h, in = h;
    return p + (in + 1) * outputs;
  };
  const double network_bytes = (parameters(out) + 2 * parameters(1)) * 4 * 8;
  double widest = std::max<double>(spec.obs_dim, out);
  for (int h : c.hidden_sizes) widest = std::max<double>(widest, h);
  const double steps = static_cast<double>(c.steps_per_iteration);
  const double batch_bytes = steps * (spec.obs_dim * 12.0 + out * 24.0 + 200.0 + widest * 8.0 * c.hidden_sizes.size());
  const double total = network_bytes + batch_bytes;
  if (total > kMaxRunBytes) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "these settings would need about %.1f GiB of memory (a batch of %lld steps of %d observations, "
                  "networks of %.0f parameters); the limit is %.0f GiB",
                  total / (1 << 30), static_cast<long long>(c.steps_per_iteration), spec.obs_dim,
                  parameters(out) + 2 * parameters(1), kMaxRunBytes / (1 << 30));
    throw Error(text);
  }
}

}  // namespace srl::host
