// End-to-end properties of the training pipeline, through the real binary and plugins:
// a complete run directory, determinism, exact resume, and learning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kShort = " --iterations 4 --set steps_per_iteration=512 --set critic_epochs=2 --set algo.epochs=2 ";

json ReadJson(const fs::path& p) { return json::parse(ReadText(p)); }

// summary.json without its wall-clock fields.
json SummaryWithoutTime(const fs::path& run) {
  json s = ReadJson(run / "summary.json");
  s.erase("wall_time_s");
  s.erase("env_steps_per_s");
  s.erase("rollout_time_s");
  s.erase("update_time_s");
  return s;
}

// Trains `common + a` and `common + b` into dir/<name>-a and dir/<name>-b and expects the
// same progress rows.
void ExpectSameProgress(const TempDir& dir, const std::string& name, const std::string& common, const std::string& a,
                        const std::string& b) {
  SCOPED_TRACE(name);
  const std::string first = dir / (name + "-a"), second = dir / (name + "-b");
  ASSERT_EQ(RunCli(common + a + " --out '" + first + "'").code, 0);
  ASSERT_EQ(RunCli(common + b + " --out '" + second + "'").code, 0);
  EXPECT_EQ(ProgressWithoutTime(first), ProgressWithoutTime(second));
}

TEST(Pipeline, WritesACompleteRunDirectory) {
  TempDir dir;
  const fs::path run = dir / "run";
  const CliResult r = RunCli("--algo ppo --env cartsafe" + kShort + "--out '" + run.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"config.json", "progress.jsonl", "progress.csv", "summary.json", "checkpoint/state.bin"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "left a temporary file " << e.path();
  }
  const json config = ReadJson(run / "config.json");
  EXPECT_EQ(config["algo"]["name"], "ppo");
  EXPECT_EQ(config["algo"]["plugin_version"], "1.0.0");
  EXPECT_EQ(config["env"]["config"]["time_limit"], 300);
  EXPECT_EQ(config["host"]["steps_per_iteration"], 512);
  EXPECT_EQ(config["resolved"]["cost_limit"], 10.0);
  EXPECT_TRUE(config.contains("host_commit"));
  // the host's build, compiled with the flags this test is compiled with
  const json& extensions = config["build"]["vector_extensions"];
#ifdef __AVX2__
  EXPECT_NE(std::find(extensions.begin(), extensions.end(), "avx2"), extensions.end()) << extensions;
#else
  EXPECT_EQ(std::find(extensions.begin(), extensions.end(), "avx2"), extensions.end()) << extensions;
#endif
  EXPECT_FALSE(config["build"]["compiler"].get<std::string>().empty());

  const std::vector<std::string> csv = CsvWithoutTime(run);
  ASSERT_EQ(csv.size(), 5u);  // header + 4 iterations
  for (const char* column : {"Metrics/EpRet", "Metrics/EpCost", "Metrics/EpLen", "Train/CostReturn", "Train/KL",
                             "Algo/epochs", "Safety/CumulativeViolation"}) {
    EXPECT_NE(csv[0].find(column), std::string::npos) << column;
  }
  EXPECT_NE(ReadText(run / "progress.csv").find("Time/FPS"), std::string::npos);
  EXPECT_EQ(ProgressWithoutTime(run).size(), 4u);

  const json summary = ReadJson(run / "summary.json");
  EXPECT_EQ(summary["iterations"], 4);
  EXPECT_EQ(summary["total_env_steps"], 2048);
  EXPECT_GT(summary["final"]["Metrics/EpRet"].get<double>(), 0.0);
}

TEST(Pipeline, SameSeedGivesIdenticalProgress) {
  TempDir dir;
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(RunCli("--algo ppo --env gridnav --seed 7" + kShort + "--out '" + (dir / name) + "'").code, 0);
  }
  ASSERT_EQ(RunCli("--algo ppo --env gridnav --seed 8" + kShort + "--out '" + (dir / "c") + "'").code, 0);
  EXPECT_EQ(ProgressWithoutTime(dir / "a"), ProgressWithoutTime(dir / "b"));
  EXPECT_EQ(CsvWithoutTime(dir / "a"), CsvWithoutTime(dir / "b"));
  EXPECT_EQ(SummaryWithoutTime(dir / "a"), SummaryWithoutTime(dir / "b"));
  EXPECT_NE(ProgressWithoutTime(dir / "a"), ProgressWithoutTime(dir / "c"));
}

TEST(Pipeline, ThreadCountDoesNotChangeResults) {
  TempDir dir;
  const std::string common = "--algo ppo --env cartsafe --set num_envs=4" + kShort;
  // the critics follow the policy's epochs: after the update, one beside the other
  ExpectSameProgress(dir, "policy-epochs", common, "--set threads=1", "--set threads=2");
  // the fixed critic schedule fits the critics on the second thread beside the update
  ExpectSameProgress(dir, "fixed", common + "--set critic_schedule=fixed ", "--set threads=1", "--set threads=2");
}

// The MuJoCo plugin through the whole pipeline: FOCOPS's Gaussian path on hopper_speed with
// the indicator cost, the same bits with one thread and with two (one critic beside the other).
TEST(Pipeline, HopperIsDeterministicAcrossThreadCounts) {
  TempDir dir;
  const std::string common = "--algo focops --env hopper_speed --set env.cost=indicator --set num_envs=2" + kShort;
  const CliResult one = RunCli(common + "--set threads=1 --out '" + (dir / "one") + "'");
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(RunCli(common + "--set threads=2 --out '" + (dir / "two") + "'").code, 0);
  EXPECT_EQ(ProgressWithoutTime(dir / "one"), ProgressWithoutTime(dir / "two"));
  const json summary = ReadJson(dir.path() / "one" / "summary.json");
  EXPECT_EQ(summary["env_config"]["cost"], "indicator");
  EXPECT_EQ(summary["cost_limit"], 25.0);
  EXPECT_EQ(summary["cost_gamma"], 1.0);
}

// normalizer_update per_batch: each instance samples its whole segment on its own, so the
// thread count changes nothing; with one instance it is the per-step schedule exactly.
TEST(Pipeline, PerBatchNormalizerSamplesInstancesIndependently) {
  TempDir dir;
  const std::string hopper = "--algo focops --env hopper_speed --set num_envs=2" + kShort;
  const std::string per_batch = "--set normalizer_update=per_batch ";
  ASSERT_EQ(RunCli(hopper + per_batch + "--set threads=1 --out '" + (dir / "one") + "'").code, 0);
  ASSERT_EQ(RunCli(hopper + per_batch + "--set threads=2 --out '" + (dir / "two") + "'").code, 0);
  ASSERT_EQ(RunCli(hopper + "--set threads=2 --out '" + (dir / "per-step") + "'").code, 0);
  EXPECT_EQ(ProgressWithoutTime(dir / "one"), ProgressWithoutTime(dir / "two"));
  EXPECT_EQ(SummaryWithoutTime(dir / "one"), SummaryWithoutTime(dir / "two"));
  // two instances see other statistics than under the shared per-step update
  EXPECT_NE(ProgressWithoutTime(dir / "one"), ProgressWithoutTime(dir / "per-step"));

  // more instances than threads: contiguous chunks of instances per worker
  ExpectSameProgress(dir, "chunks", "--algo ppo --env cartsafe --set num_envs=4" + kShort + per_batch,
                     "--set threads=1", "--set threads=3");
  ExpectSameProgress(dir, "one-instance", "--algo ppo --env cartsafe --seed 2" + kShort, "", per_batch);
}

// GridNav declares one-hot observations: without normalization the networks' first layer is
// an embedding lookup. The first batch is the same (the lookup's forward pass gives the
// dense product's bits); the updates agree to float rounding.
TEST(Pipeline, EmbeddingLookupFollowsTheDenseProduct) {
  TempDir dir;
  const std::string common = "--algo focops --env gridnav --set normalize_obs=false" + kShort;
  ASSERT_EQ(RunCli(common + "--out '" + (dir / "lookup") + "'").code, 0);
  ASSERT_EQ(RunCli(common + "--set embedding_lookup=false --out '" + (dir / "dense") + "'").code, 0);
  const auto read = [&](const char* name) {
    std::vector<json> rows;
    std::ifstream in(dir.path() / name / "progress.jsonl");
    for (std::string line; std::getline(in, line);) rows.push_back(json::parse(line));
    return rows;
  };
  const std::vector<json> lookup = read("lookup"), dense = read("dense");
  ASSERT_EQ(lookup.size(), 4u);
  ASSERT_EQ(dense.size(), 4u);
  EXPECT_EQ(lookup[0]["Metrics/EpRet"], dense[0]["Metrics/EpRet"]);
  EXPECT_EQ(lookup[0]["Train/CostReturn"], dense[0]["Train/CostReturn"]);
  for (const char* key : {"Train/KL", "Train/Entropy", "Loss/Value", "Loss/CostValue"}) {
    const double a = lookup[0][key], b = dense[0][key];
    EXPECT_NEAR(a, b, 1e-4 * std::abs(b)) << key;
  }
}

TEST(Pipeline, ResumeReproducesAnUninterruptedRun) {
  TempDir dir;
  const std::string args =
      "--algo ppo --env cartsafe --seed 3 --iterations 6 --set steps_per_iteration=512 "
      "--set critic_epochs=2 --set algo.epochs=2 ";
  const std::string whole = dir / "whole", parts = dir / "parts";
  ASSERT_EQ(RunCli(args + "--out '" + whole + "'").code, 0);

  CliResult r = RunCli(args + "--out '" + parts + "' --stop-after 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos);
  EXPECT_FALSE(fs::exists(fs::path(parts) / "summary.json"));
  EXPECT_EQ(ProgressWithoutTime(parts).size(), 2u);

  // a crash after logging an iteration but before its checkpoint leaves extra lines
  std::ofstream(fs::path(parts) / "progress.jsonl", std::ios::app) << "{\"Iteration\": 3, \"partial\n";
  std::ofstream(fs::path(parts) / "progress.csv", std::ios::app) << "3,4096,1.5\n";

  r = RunCli("train --resume '" + parts + "' --stop-after 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ProgressWithoutTime(parts).size(), 4u);
  r = RunCli("--resume '" + parts + "'");
  ASSERT_EQ(r.code, 0) << r.err;

  EXPECT_EQ(ProgressWithoutTime(whole), ProgressWithoutTime(parts));
  EXPECT_EQ(CsvWithoutTime(whole), CsvWithoutTime(parts));
  EXPECT_EQ(SummaryWithoutTime(whole), SummaryWithoutTime(parts));
}

// Each environment metric's episode sum reaches the rows: on PointGoal1 only the hazards
// are constrained, so the steps spent in them are the episode's cost, and no vase costs.
TEST(Pipeline, ProgressRowsSumEachMetricOverTheEpisode) {
  TempDir dir;
  const fs::path run = dir / "run";
  const CliResult r = RunCli(
      "--algo ppo --env point_goal1 --iterations 1 --set steps_per_iteration=2000 "
      "--set critic_epochs=1 --set algo.epochs=1 --out '" +
      run.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json row = ReadJson(run / "progress.jsonl");
  EXPECT_EQ(row["Metrics/EpSum/cost_hazards"], row["Metrics/EpCostSum"]) << row.dump();
  EXPECT_EQ(row["Metrics/EpSum/cost_vases"], 0.0);
  const double goals = row["Metrics/EpSum/goal_met"].get<double>();
  EXPECT_EQ(goals, std::floor(goals));
  EXPECT_NE(ReadText(run / "progress.csv").find("Metrics/EpSum/goal_met"), std::string::npos);
}

// The "Algo/epochs" column of every progress row.
std::vector<int> EpochsColumn(const fs::path& run) {
  std::vector<int> epochs;
  std::istringstream in(ReadText(run / "progress.jsonl"));
  for (std::string line; std::getline(in, line);) epochs.push_back(json::parse(line)["Algo/epochs"].get<int>());
  return epochs;
}

// critic_schedule policy_epochs fits the critics for the passes the policy update made:
// with no early stop that is algo.epochs, the same as a fixed schedule of that many passes.
TEST(Pipeline, CriticsFollowThePolicyEpochs) {
  TempDir dir;
  const std::string run =
      " --algo ppo --env cartsafe --iterations 3 --set steps_per_iteration=512 "
      "--set algo.epochs=3 --set algo.target_kl=1000 ";
  ASSERT_EQ(RunCli(run + "--out '" + (dir / "follow") + "'").code, 0);
  ASSERT_EQ(RunCli(run + "--set critic_schedule=fixed --set critic_epochs=3 --out '" + (dir / "fixed3") + "'").code, 0);
  ASSERT_EQ(RunCli(run + "--set critic_schedule=fixed --set critic_epochs=4 --out '" + (dir / "fixed4") + "'").code, 0);
  EXPECT_EQ(EpochsColumn(dir / "follow"), (std::vector<int>{3, 3, 3}));
  EXPECT_EQ(ProgressWithoutTime(dir / "follow"), ProgressWithoutTime(dir / "fixed3"));
  EXPECT_NE(ProgressWithoutTime(dir / "follow"), ProgressWithoutTime(dir / "fixed4"));
}

// FOCOPS's KL early stop cuts the critics' passes too (the reference code's single loop).
TEST(Pipeline, FocopsEarlyStopCutsTheCriticPasses) {
  TempDir dir;
  const std::string run =
      " --algo focops --env cartsafe --iterations 3 --set steps_per_iteration=512 "
      "--set algo.delta=0.0001 ";
  ASSERT_EQ(RunCli(run + "--out '" + (dir / "follow") + "'").code, 0);
  ASSERT_EQ(RunCli(run + "--set critic_schedule=fixed --out '" + (dir / "fixed") + "'").code, 0);
  ASSERT_LT(EpochsColumn(dir / "follow").front(), 10);
  const auto loss = [&](const char* run_name) {
    return json::parse(ProgressWithoutTime(dir / run_name).front())["Loss/Value"].get<double>();
  };
  EXPECT_GT(loss("follow"), loss("fixed"));  // fewer passes fit the first batch's targets less
}

// An algorithm with no epoch count (one trust-region step) gets critic_epochs passes.
TEST(Pipeline, CriticsOfATrustRegionStepTakeCriticEpochs) {
  TempDir dir;
  const std::string run =
      " --algo cpo --env cartsafe --iterations 2 --set steps_per_iteration=512 --set critic_epochs=3 ";
  ASSERT_EQ(RunCli(run + "--out '" + (dir / "follow") + "'").code, 0);
  ASSERT_EQ(RunCli(run + "--set critic_schedule=fixed --out '" + (dir / "fixed") + "'").code, 0);
  EXPECT_EQ(ProgressWithoutTime(dir / "follow"), ProgressWithoutTime(dir / "fixed"));
}

// Final window return of a run (mean over the last 100 finished episodes).
double FinalReturn(const fs::path& run) {
  return ReadJson(run / "summary.json")["final"]["Metrics/EpRet"].get<double>();
}

TEST(Pipeline, PpoLearnsCartSafe) {
  TempDir dir;
  // the initial policy (learning rate 0) is the near-uniform random baseline
  ASSERT_EQ(RunCli("--algo ppo --env cartsafe --seed 1 --iterations 5 --set policy_lr=0 --set critic_schedule=fixed "
                   "--set critic_epochs=0 --out '" +
                   (dir / "random") + "'")
                .code,
            0);
  const CliResult r = RunCli("--algo ppo --env cartsafe --seed 1 --iterations 25 --out '" + (dir / "ppo") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const double random = FinalReturn(dir / "random"), learned = FinalReturn(dir / "ppo");
  std::printf("CartSafe window return: random policy %.1f, PPO after 25 iterations %.1f\n", random, learned);
  EXPECT_LT(random, 60.0);
  EXPECT_GT(learned, 150.0);
  EXPECT_GT(learned, 3.0 * random);
}

}  // namespace
}  // namespace srl::testing
