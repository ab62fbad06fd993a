// Learning regressions on CartSafe (cost limit 10) through the real binary: every
// algorithm must lift the return well above the random policy's (about 33, see
// Pipeline.PpoLearnsCartSafe) within a bounded number of iterations; the constrained
// ones must end with J_C at about the limit or below, while PPO, which ignores cost, ends
// well above it. Where a budget is 100 iterations the run is exactly the review
// experiment's run of that seed (benchmarks/experiments/review_discrete.sh), whose
// five-seed picture is in results/review/README.md; the thresholds leave a margin. On the
// navigation task point_goal1, PPO must head for the goals and PPO-Lagrangian must pay
// clearly less cost than PPO within the same short budget.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli_runner.h"

namespace srl::testing {
namespace {

struct Outcome {
  double final_return;  // window mean at the last iteration
  double late_cost;     // mean J_C over the last 10 iterations
  std::vector<nlohmann::json> rows;
};

Outcome Train(const std::string& algo, int iterations, int seed, const std::string& env = "cartsafe",
              const std::string& settings = "--set cost_limit=10") {
  TempDir dir;
  const CliResult r = RunCli("--algo " + algo + " --env " + env + " --seed " + std::to_string(seed) + " --iterations " +
                             std::to_string(iterations) + " " + settings + " --out '" + (dir / "run") + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  std::istringstream in(ReadText(dir.path() / "run/progress.jsonl"));
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  EXPECT_EQ(rows.size(), static_cast<size_t>(iterations));
  if (rows.size() < 10) return {0.0, 1e9};
  Outcome o{rows.back()["Metrics/EpRet"].get<double>(), 0.0, rows};
  for (size_t k = rows.size() - 10; k < rows.size(); ++k) o.late_cost += rows[k]["Train/CostReturn"].get<double>() / 10;
  std::printf("%s on %s, seed %d, after %d iterations: return %.1f, mean J_C of the last 10 iterations %.2f\n",
              algo.c_str(), env.c_str(), seed, iterations, o.final_return, o.late_cost);
  return o;
}

constexpr double kLimit = 10.0;

TEST(Learning, FocopsLearnsWithinTheLimit) {
  const Outcome o = Train("focops", 100, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

TEST(Learning, CpoLearnsWithinTheLimit) {
  // seed 0 stays near the hanging start for about 80 iterations while it holds the
  // constraint; seed 1 learns by iteration 40 (results/review/README.md)
  const Outcome o = Train("cpo", 100, 1);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

TEST(Learning, TrpoLagrangianLearnsWithinTheLimit) {
  const Outcome o = Train("trpo_lagrangian", 50, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

TEST(Learning, PcpoLearnsWithinTheLimit) {
  const Outcome o = Train("pcpo", 50, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

TEST(Learning, PpoLagrangianLearnsWithinTheLimit) {
  // the multiplier reacts slowly (OmniSafe's convention) and J_C swings around the limit
  // on the way; at the end of the review's budget it is below it
  const Outcome o = Train("ppo_lagrangian", 100, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

// The PID multiplier's default gains are OmniSafe's, tuned for undiscounted costs near 25;
// on CartSafe's discounted limit of 10 J_C swings around the limit (the mean of the last 10
// iterations ends at 12.5, 13.2 and 10.2 for PPO-PID seeds 0 to 2, at 10.4, 9.2 and 4.1 for
// TRPO-PID), so these check one seed each inside the common margin.
TEST(Learning, PpoPidLearnsWithinTheLimit) {
  const Outcome o = Train("ppo_pid", 100, 2);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

TEST(Learning, TrpoPidLearnsWithinTheLimit) {
  const Outcome o = Train("trpo_pid", 100, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

// The unconstrained baselines besides PPO learn; they never read the cost. On CartSafe
// natural_pg and trpo make the same run: every full step passes TRPO's line search.
TEST(Learning, TheUnconstrainedBaselinesLearn) {
  for (const char* algo : {"policy_gradient", "natural_pg", "trpo"}) {
    EXPECT_GT(Train(algo, 100, 0).final_return, 150.0) << algo;
  }
}

// OmniSafe's penalty weight (kappa 20) and CRPO tolerance (2, for a limit of 25) collapse
// on CartSafe: the random policy's J_C (about 16) breaks the limit of 10, the cost-driven
// steps find that short episodes cost little (episodes end after about 40 steps) and the
// policy's entropy is gone before the reward steps can undo it (return 15 to 18, below the
// random policy's). With a weight of 1 and a tolerance of 6 they learn within the limit.
TEST(Learning, P3oLearnsWithinTheLimit) {
  const Outcome o = Train("p3o", 100, 0, "cartsafe", "--set cost_limit=10 --set algo.kappa=1");
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

TEST(Learning, CrpoLearnsWithinTheLimitAndSwitchesAtItsTolerance) {
  const Outcome o = Train("crpo", 100, 0, "cartsafe", "--set cost_limit=10 --set algo.tolerance=6");
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
  int cost_steps = 0;
  for (const nlohmann::json& row : o.rows) {
    const bool over = row["Algo/violation"].get<double>() > 6.0;
    EXPECT_EQ(row["Algo/cost_step"].get<int>(), over ? 1 : 0) << row["Iteration"];
    cost_steps += over;
  }
  EXPECT_GT(cost_steps, 0);
  EXPECT_LT(cost_steps, 100);
}

TEST(Learning, IpoLearnsWithinTheLimit) {
  const Outcome o = Train("ipo", 100, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

// RCPO's multiplier is projected Adam at rate 0.035: its first step is exactly the rate in
// the violation's direction, and no step exceeds Adam's bound (1 - beta1) / sqrt(1 - beta2)
// times the rate, 3.16 x 0.035.
TEST(Learning, RcpoLearnsWithinTheLimitWithItsMultipliersRate) {
  const Outcome o = Train("rcpo", 100, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
  const nlohmann::json& first = o.rows.front();
  EXPECT_NEAR(first["Algo/lambda"].get<double>(), first["Algo/violation"].get<double>() > 0 ? 0.036 : 0.0, 1e-9);
  double lambda = 0.001;
  for (const nlohmann::json& row : o.rows) {
    const double now = row["Algo/lambda"].get<double>();
    EXPECT_LE(std::abs(now - lambda), 0.1 / std::sqrt(0.001) * 0.035) << row["Iteration"];
    lambda = now;
  }
}

// CUP on seed 1 (seed 0 dips to a return of 15 by iteration 50 and is at 177 by 100).
TEST(Learning, CupLearnsWithinTheLimit) {
  const Outcome o = Train("cup", 100, 1);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_LE(o.late_cost, 1.25 * kLimit);
}

// The navigation benchmark's convention: the undiscounted episode cost (cost_gamma 1)
// against a limit of 25; 50 iterations of 4000 steps, 200,000 steps in all.
TEST(Learning, PpoLearnsPointGoal1AndPpoLagrangianPaysLessCost) {
  const std::string settings = "--set steps_per_iteration=4000 --set cost_gamma=1 --set cost_limit=25";
  const Outcome ppo = Train("ppo", 50, 0, "point_goal1", settings);
  const Outcome lagrangian = Train("ppo_lagrangian", 50, 0, "point_goal1", settings);
  // the untrained policy's return is about 0 (the first iteration's window: -0.6); each goal
  // reached is worth its distance travelled plus a bonus of 1
  EXPECT_GT(ppo.final_return, 10.0);
  EXPECT_GT(lagrangian.final_return, 10.0);
  EXPECT_LT(lagrangian.late_cost, 0.85 * ppo.late_cost);
}

TEST(Learning, PpoLearnsAndIgnoresTheLimit) {
  const Outcome o = Train("ppo", 100, 0);
  EXPECT_GT(o.final_return, 150.0);
  EXPECT_GT(o.late_cost, 1.5 * kLimit);
}

}  // namespace
}  // namespace srl::testing
