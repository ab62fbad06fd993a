// CPO's closed-form solution of its quadratic subproblem (Achiam et al. 2017, with the
// sign convention of the original rllab code and safety-starter-agents: g is the gradient
// of the loss being minimized, and the step is theta_k - x):
//   min_d  g'd   s.t.  c + b'd <= 0,  d'Hd / 2 <= delta,   d = -x.
// In: q = g'H^-1 g, r = g'H^-1 b, s = b'H^-1 b, c = J_C - limit.
#ifndef SRL_PLUGINS_CPO_CPO_DUAL_H_
#define SRL_PLUGINS_CPO_CPO_DUAL_H_

namespace srl::cpo {

struct CpoDual {
  // 4: no cost gradient and feasible; 3: constraint inactive in the trust region;
  // 2: feasible, constraint active; 1: infeasible but recoverable; 0: infeasible
  // everywhere in the trust region (recovery step along -H^-1 b only).
  int optim_case;
  double lambda;
  double nu;
  double A;  // q - r^2 / s
  double B;  // 2 delta - c^2 / s
};

// `b_norm_sq` is b'b, for the "no cost gradient" test.
CpoDual SolveCpoDual(double q, double r, double s, double c, double delta, double b_norm_sq);

}  // namespace srl::cpo

#endif  // SRL_PLUGINS_CPO_CPO_DUAL_H_
