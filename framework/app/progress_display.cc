#include "progress_display.h"

#include <cmath>
#include <string>

#include "standard_output.h"

namespace srl::app {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", s);
  }
  return buf;
}

void ProgressDisplay::Show(const host::IterationReport& r) {
  const std::string eta = FormatDuration(r.eta_seconds);
  if (!terminal_) {
    std::fprintf(out_, "iteration=%lld/%lld steps=%lld return=%.4g cost=%.4g limit=%.4g steps_per_s=%.0f eta=%s\n",
                 static_cast<long long>(r.iteration), static_cast<long long>(r.iterations),
                 static_cast<long long>(r.total_steps), r.ep_ret, r.ep_cost, r.cost_limit, r.steps_per_second,
                 eta.c_str());
    FlushOutput(out_);
    return;
  }
  if (!header_shown_) {
    std::fprintf(out_, "%11s %10s %10s %18s %9s %8s\n", "iteration", "steps", "return", "cost (limit)", "steps/s",
                 "eta");
    header_shown_ = true;
  }
  // cost in red while above the limit
  const bool over = r.ep_cost > r.cost_limit;
  char cost[64];
  std::snprintf(cost, sizeof(cost), "%8.3g (%6.3g)", r.ep_cost, r.cost_limit);
  std::fprintf(out_, "%5lld/%-5lld %10lld %10.4g %s%18s%s %9.0f %8s\n", static_cast<long long>(r.iteration),
               static_cast<long long>(r.iterations), static_cast<long long>(r.total_steps), r.ep_ret,
               over ? "\033[31m" : "", cost, over ? "\033[0m" : "", r.steps_per_second, eta.c_str());
  FlushOutput(out_);
}

}  // namespace srl::app
