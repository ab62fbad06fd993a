// IPO's penalty coefficient (Liu, Ding and Liu, AAAI 2020) as OmniSafe computes it: the log
// barrier kappa log(d - J_C) has the gradient -kappa / (d - J_C) in J_C, so the cost
// surrogate is weighed by p = kappa / (d - J_C + 1e-8); outside the feasible set (p < 0),
// and where p would exceed it, p = p_max.
#ifndef SRL_PLUGINS_PENALTY_IPO_PENALTY_H_
#define SRL_PLUGINS_PENALTY_IPO_PENALTY_H_

namespace srl::penalty {

inline double IpoPenalty(double cost_return, double limit, double kappa, double p_max) {
  const double p = kappa / (limit - cost_return + 1e-8);
  return p < 0 || p > p_max ? p_max : p;
}

}  // namespace srl::penalty

#endif  // SRL_PLUGINS_PENALTY_IPO_PENALTY_H_
