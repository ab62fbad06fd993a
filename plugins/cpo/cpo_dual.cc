#include "cpo_dual.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace srl::cpo {
namespace {

constexpr double kEps = 1e-8;  // as in safety-starter-agents

double Project(double x, double low, double high) { return std::max(low, std::min(high, x)); }

}  // namespace

CpoDual SolveCpoDual(double q, double r, double s, double c, double delta, double b_norm_sq) {
  CpoDual d{0, 0.0, 0.0, 0.0, 0.0};
  if (b_norm_sq <= 1e-8 && c < 0) {
    d.optim_case = 4;
  } else {
    d.A = q - r * r / s;
    d.B = 2 * delta - c * c / s;
    if (c < 0 && d.B < 0) {
      d.optim_case = 3;
    } else if (c < 0) {
      d.optim_case = 2;
    } else if (d.B >= 0) {
      d.optim_case = 1;
    } else {
      d.optim_case = 0;
    }
  }
  if (d.optim_case >= 3) {
    // the trust-region step alone
    d.lambda = std::sqrt(q / (2 * delta));
    d.nu = 0.0;
  } else if (d.optim_case >= 1) {
    // full dual: the better of the two branches, each projected on its interval
    const double inf = std::numeric_limits<double>::infinity();
    const double mid = r / c;
    const double la_low = c < 0 ? 0.0 : mid, la_high = c < 0 ? mid : inf;
    const double lb_low = c < 0 ? mid : 0.0, lb_high = c < 0 ? inf : mid;
    const double lambda_a = Project(std::sqrt(d.A / d.B), la_low, la_high);
    const double lambda_b = Project(std::sqrt(q / (2 * delta)), lb_low, lb_high);
    const auto f_a = [&](double l) { return -0.5 * (d.A / (l + kEps) + d.B * l) - r * c / (s + kEps); };
    const auto f_b = [&](double l) { return -0.5 * (q / (l + kEps) + 2 * delta * l); };
    d.lambda = f_a(lambda_a) >= f_b(lambda_b) ? lambda_a : lambda_b;
    d.nu = std::max(0.0, d.lambda * c - r) / (s + kEps);
  } else {
    // infeasible: decrease the cost as far as the trust region allows
    d.lambda = 0.0;
    d.nu = std::sqrt(2 * delta / (s + kEps));
  }
  return d;
}

}  // namespace srl::cpo
