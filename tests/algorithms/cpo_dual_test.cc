// CPO's closed-form step against NLopt's numerical solution of the same quadratic
// subproblem, on random small problems that cover all five cases.
#include "cpo/cpo_dual.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <nlopt.hpp>

#include "srl/sdk/rng.h"

#ifndef SRL_QP_ALGORITHM
#define SRL_QP_ALGORITHM nlopt::LD_SLSQP
#endif

namespace srl::cpo {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd H;
  VectorXd g, b;
  double c, delta;
};

Problem RandomProblem(Rng& rng, int n, bool zero_b) {
  Problem p;
  MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = rng.Normal();
  p.H = m * m.transpose() + 0.1 * MatrixXd::Identity(n, n);
  p.g.resize(n);
  p.b.resize(n);
  for (int i = 0; i < n; ++i) p.g[i] = rng.Normal(), p.b[i] = zero_b ? 0.0 : rng.Normal();
  p.delta = rng.Uniform(0.005, 0.05);
  // c spread so that |c| is on both sides of sqrt(2 delta s), and both signs
  const double s = p.b.dot(p.H.ldlt().solve(p.b));
  p.c = rng.Uniform(-2.0, 2.0) * std::sqrt(2 * p.delta * std::max(s, 1e-12));
  if (zero_b) p.c = -std::abs(p.c) - 0.1;
  return p;
}

// The step d = -x of CPO's closed form.
VectorXd ClosedFormStep(const Problem& p, int& optim_case) {
  const VectorXd v = p.H.ldlt().solve(p.g), w = p.H.ldlt().solve(p.b);
  const double q = p.g.dot(v), r = p.b.dot(v), s = p.b.dot(w);
  const CpoDual dual = SolveCpoDual(q, r, s, p.c, p.delta, p.b.squaredNorm());
  optim_case = dual.optim_case;
  const VectorXd x = dual.optim_case > 0 ? VectorXd((v + dual.nu * w) / (dual.lambda + 1e-8)) : VectorXd(dual.nu * w);
  return -x;
}

struct QpData {
  const Problem* p;
  const VectorXd* objective;
};

double Linear(unsigned n, const double* x, double* grad, void* data) {
  const VectorXd& a = *static_cast<QpData*>(data)->objective;
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = a[i];
  return Eigen::Map<const VectorXd>(x, n).dot(a);
}

double TrustRegion(unsigned n, const double* x, double* grad, void* data) {
  const Problem& p = *static_cast<QpData*>(data)->p;
  const Eigen::Map<const VectorXd> d(x, n);
  const VectorXd hd = p.H * d;
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = hd[i];
  return 0.5 * d.dot(hd) - p.delta;
}

double CostConstraint(unsigned n, const double* x, double* grad, void* data) {
  const Problem& p = *static_cast<QpData*>(data)->p;
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = p.b[i];
  return p.c + Eigen::Map<const VectorXd>(x, n).dot(p.b);
}

// One SLSQP run of min objective'd s.t. the trust region (and, if `with_cost`, the cost
// constraint) from `start`.
VectorXd SolveOnce(const Problem& p, const VectorXd& objective, bool with_cost, const VectorXd& start) {
  const int n = static_cast<int>(p.g.size());
  nlopt::opt opt(SRL_QP_ALGORITHM, n);
  // the trust region lies inside this box
  const double bound = std::sqrt(2 * p.delta / p.H.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff());
  opt.set_lower_bounds(std::vector<double>(n, -1.01 * bound));
  opt.set_upper_bounds(std::vector<double>(n, 1.01 * bound));
  QpData data{&p, &objective};
  opt.set_min_objective(Linear, &data);
  opt.add_inequality_constraint(TrustRegion, &data, 1e-12);
  if (with_cost) opt.add_inequality_constraint(CostConstraint, &data, 1e-12);
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_abs(1e-14);
  opt.set_maxeval(20000);
  std::vector<double> x(start.data(), start.data() + n);
  double value;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // SLSQP stops at machine precision; x holds its best point
  }
  return Eigen::Map<VectorXd>(x.data(), n);
}

bool Feasible(const Problem& p, const VectorXd& d, bool with_cost) {
  return 0.5 * d.dot(p.H * d) <= p.delta * (1 + 1e-6) && (!with_cost || p.c + p.b.dot(d) <= 1e-7);
}

// SLSQP can stall far from the optimum on these small problems, so the numerical answer
// is the best feasible point of several random starts, each restarted from its result.
VectorXd SolveNumerically(const Problem& p, const VectorXd& objective, bool with_cost, Rng& rng) {
  const int n = static_cast<int>(p.g.size());
  VectorXd best;
  for (int start_index = 0; start_index < 4; ++start_index) {
    VectorXd start(n);
    for (int i = 0; i < n; ++i) start[i] = rng.Normal();
    start *= 0.5 * std::sqrt(2 * p.delta / start.dot(p.H * start));
    VectorXd d = SolveOnce(p, objective, with_cost, start);
    d = SolveOnce(p, objective, with_cost, d);
    if (Feasible(p, d, with_cost) && (best.size() == 0 || objective.dot(d) < objective.dot(best))) best = d;
  }
  return best;
}

TEST(CpoDual, ClosedFormMatchesNumericalSolutionOnRandomProblems) {
  Rng rng(2024);
  std::array<int, 5> cases{};
  int checked = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    const int n = 2 + static_cast<int>(rng.Below(5));
    const Problem p = RandomProblem(rng, n, trial % 20 == 0);
    int optim_case = -1;
    const VectorXd d = ClosedFormStep(p, optim_case);
    ++cases[optim_case];
    const double s = p.b.dot(p.H.ldlt().solve(p.b));
    const double scale = std::sqrt(2 * p.delta);
    // every step stays in the trust region
    // (the closed form's 1e-8 guards, as in safety-starter-agents, cost up to ~1e-4 relative)
    EXPECT_LE(0.5 * d.dot(p.H * d), p.delta * (1 + 1e-3)) << "trial " << trial << " case " << optim_case;
    if (optim_case == 0) {
      // infeasible: no d in the trust region meets the constraint, and d minimizes the cost
      EXPECT_GT(p.c - std::sqrt(2 * p.delta * s), 0.0) << "trial " << trial;
      const VectorXd best = SolveNumerically(p, p.b, false, rng);
      ASSERT_GT(best.size(), 0) << "NLopt found no feasible point, trial " << trial;
      EXPECT_NEAR(p.b.dot(d), p.b.dot(best), 1e-3 * std::abs(p.b.dot(best))) << "trial " << trial;
      continue;
    }
    // feasible: the cost constraint holds and g'd is the QP's optimum
    EXPECT_LE(p.c + p.b.dot(d), 1e-4 * (scale + std::abs(p.c))) << "trial " << trial << " case " << optim_case;
    const VectorXd best = SolveNumerically(p, p.g, true, rng);
    ASSERT_GT(best.size(), 0) << "NLopt found no feasible point, trial " << trial;
    EXPECT_NEAR(p.g.dot(d), p.g.dot(best), 1e-3 * std::abs(p.g.dot(best)))
        << "trial " << trial << " case " << optim_case << " n " << n;
    EXPECT_LT((d - best).norm(), 1e-2 * best.norm()) << "trial " << trial << " case " << optim_case;
    ++checked;
  }
  for (int k = 0; k < 5; ++k) EXPECT_GT(cases[k], 10) << "case " << k << " was not covered";
  EXPECT_GT(checked, 600);
}

TEST(CpoDual, CasesFollowTheSignsOfCAndB) {
  // q, r, s chosen so that B = 2 delta - c^2 / s changes sign at |c| = 0.2
  const double q = 1.0, r = 0.1, s = 1.0, delta = 0.02;
  EXPECT_EQ(SolveCpoDual(q, r, s, -0.1, delta, 0.0).optim_case, 4);  // no cost gradient, feasible
  EXPECT_EQ(SolveCpoDual(q, r, s, -0.5, delta, 1.0).optim_case, 3);
  EXPECT_EQ(SolveCpoDual(q, r, s, -0.1, delta, 1.0).optim_case, 2);
  EXPECT_EQ(SolveCpoDual(q, r, s, 0.1, delta, 1.0).optim_case, 1);
  EXPECT_EQ(SolveCpoDual(q, r, s, 0.5, delta, 1.0).optim_case, 0);
  // trust-region step alone: lambda = sqrt(q / 2 delta), no cost multiplier
  const CpoDual trpo = SolveCpoDual(q, r, s, -0.5, delta, 1.0);
  EXPECT_DOUBLE_EQ(trpo.lambda, std::sqrt(q / (2 * delta)));
  EXPECT_EQ(trpo.nu, 0.0);
  const CpoDual recovery = SolveCpoDual(q, r, s, 0.5, delta, 1.0);
  EXPECT_EQ(recovery.lambda, 0.0);
  EXPECT_NEAR(recovery.nu, std::sqrt(2 * delta / s), 1e-9);
}

}  // namespace
}  // namespace srl::cpo
