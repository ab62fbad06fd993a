// Per-timestep traces: the survival masking of BuildTrace on a hand-made batch, and
// --trace-iterations end to end on CartSafe.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "framework/host/trace.h"

namespace srl::host {
namespace {

using nlohmann::json;

// Two instances of 4 steps each (sample k = instance * 4 + t). Instance 0: an episode of 2
// steps that terminates, then one of 2 cut by the batch's end. Instance 1: an episode of 3
// steps cut by the time limit, then a 1-step episode that terminates.
Rollout HandMadeBatch() {
  Rollout r;
  r.fates = {EpisodeFate::kRunning, EpisodeFate::kTerminated, EpisodeFate::kRunning,   EpisodeFate::kBatchEnd,
             EpisodeFate::kRunning, EpisodeFate::kRunning,    EpisodeFate::kTimeLimit, EpisodeFate::kTerminated};
  r.metrics.resize(1, 8);
  r.metrics << 1, 2, 3, 5, 10, 20, 30, 7;  // "speed"
  r.costs = {0, 1, 0, 0, 1, 1, 1, 0};
  r.rewards = {1, 1, 1, 1, 1, 1, 1, 1};
  return r;
}

TEST(Trace, MasksEachTimestepByTheEpisodesStillAlive) {
  const json t = BuildTrace(HandMadeBatch(), {"speed"}, 4, 7);
  EXPECT_EQ(t["format"], "safe-rl-bench trace 1");
  EXPECT_EQ(t["iteration"], 7);
  EXPECT_EQ(t["episodes"], 4);
  EXPECT_EQ(t["terminated"], 2);
  EXPECT_EQ(t["timesteps"], 3);
  // lengths 2 (terminated), 2 (batch end), 3 (time limit), 1 (terminated)
  EXPECT_EQ(t["alive"], json({4, 3, 1}));
  EXPECT_EQ(t["dead"], json({0, 1, 2}));
  EXPECT_EQ(t["censored"], json({0, 0, 1}));
  EXPECT_EQ(t["alive_fraction"], json({1.0, 0.75, 1.0 / 3.0}));
  const json& speed = t["series"]["speed"];
  // t = 0: episodes start at samples 0, 2, 4, 7; t = 1: 1, 3, 5; t = 2: 6
  EXPECT_DOUBLE_EQ(speed["mean"][0].get<double>(), (1 + 3 + 10 + 7) / 4.0);
  EXPECT_DOUBLE_EQ(speed["mean"][1].get<double>(), (2 + 5 + 20) / 3.0);
  EXPECT_DOUBLE_EQ(speed["mean"][2].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(speed["std"][2].get<double>(), 0.0);
  const double m1 = (2 + 5 + 20) / 3.0;
  EXPECT_NEAR(speed["std"][1].get<double>(),
              std::sqrt(((2 - m1) * (2 - m1) + (5 - m1) * (5 - m1) + (20 - m1) * (20 - m1)) / 3.0), 1e-12);
  // the review's way: every episode counted, ended ones as zeros
  EXPECT_DOUBLE_EQ(speed["zero_padded_mean"][1].get<double>(), (2 + 5 + 20) / 4.0);
  EXPECT_DOUBLE_EQ(speed["zero_padded_mean"][2].get<double>(), 30.0 / 4.0);
  EXPECT_DOUBLE_EQ(t["series"]["cost"]["mean"][1].get<double>(), (1 + 0 + 1) / 3.0);
  EXPECT_DOUBLE_EQ(t["series"]["reward"]["mean"][2].get<double>(), 1.0);
}

TEST(TraceCli, WritesTheChosenIterationsOnly) {
  testing::TempDir dir;
  const testing::CliResult r = testing::RunCli(
      "--algo ppo --env cartsafe --iterations 3 --set steps_per_iteration=700 --set critic_epochs=1 "
      "--set algo.epochs=1 --trace-iterations 1,3 --out " +
      dir / "run");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::filesystem::path traces = dir.path() / "run" / "traces";
  EXPECT_TRUE(std::filesystem::exists(traces / "iteration-0001.json"));
  EXPECT_FALSE(std::filesystem::exists(traces / "iteration-0002.json"));
  const json t = json::parse(testing::ReadText(traces / "iteration-0003.json"));
  EXPECT_EQ(t["iteration"], 3);
  EXPECT_TRUE(t["series"].contains("x_position"));  // CartSafe's metrics
  // 700 steps, 300-step episodes: at least two end, the last is cut by the batch
  EXPECT_GE(t["episodes"].get<int>(), 3);
  EXPECT_EQ(t["alive"][0], t["episodes"]);
}

TEST(TraceCli, RefusesAnIterationBeyondTheRun) {
  testing::TempDir dir;
  const testing::CliResult r =
      testing::RunCli("--algo ppo --env cartsafe --iterations 3 --trace-iterations 5 --out " + dir / "run");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("trace_iterations has 5, beyond the run's 3 iterations"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run"));
}

}  // namespace
}  // namespace srl::host
