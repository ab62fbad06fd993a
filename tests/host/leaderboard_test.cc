// The leaderboard over synthetic run directories written with the trainer's keys
// (config.json, progress.jsonl, summary.json): final figures, spread and bootstrap over seeds,
// constraint statistics, provenance, grouping by setting, exclusion of unfinished, corrupt and
// duplicate runs, the run search, the markdown table, and the JSON against
// docs/leaderboard.schema.json with a validator of the schema subset it uses.
#include "framework/experiment/leaderboard.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "framework/core/statistics.h"
#include "framework/host/checkpoint.h"
#include "framework/host/error.h"

#ifndef SRL_DOCS_DIR
#error "SRL_DOCS_DIR must name the docs folder"
#endif

namespace srl::experiment {

using host::Error;
using host::ReadFile;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using Values = std::vector<std::optional<double>>;  // per-iteration window means; nullopt: no episode yet

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

json MachineNamed(const std::string& cpu) { return {{"cpu", cpu}, {"logical_cores", 2}, {"os", "Linux 6.1 x86_64"}}; }
json BuildFor(const std::string& target) {
  return {{"compiler", "GCC 12.2.0"}, {"target", target}, {"vector_extensions", {"avx2", "fma"}}};
}

// One run, as the trainer would have left it.
struct RunSpec {
  std::string env = "toy", algo = "ppo_lagrangian";
  json env_config = {{"cost", "indicator"}, {"time_limit", 100}};
  std::optional<std::string> cost_label;  // resolved.cost_label (ABI 1.2); none: a run from before
  json algo_config = {{"lambda", 1.5}, {"epochs", 10}};
  uint64_t seed = 0;
  json host = {{"checkpoint_every", 1},
               {"cost_gamma", 0.99},
               {"cost_limit", 25.0},
               {"gamma", 0.99},
               {"hidden_sizes", {64, 64}},
               {"iterations", 4},
               {"policy_lr", 0.0003},
               {"steps_per_iteration", 1000},
               {"threads", 1},
               {"trace_iterations", json::array()}};
  double cost_limit = 25.0, cost_gamma = 0.99;  // resolved
  Values ret, cost;
  // summary numbers
  double cumulative_violation = 0, violation_rate = 0, cost_rate = 0, wall_time_s = 1, env_steps_per_s = 1000;
  int64_t total_env_steps = 4000;
  std::optional<int64_t> summary_iterations;  // default: the number of rows
  std::string host_commit = "aaa111", algo_version = "1.0.0", env_version = "2.0.0";
  json machine = MachineNamed("Test CPU A");  // null: a config.json from before machines were recorded
  json build = BuildFor("native (znver3)");   // null: from before builds were recorded
  bool write_summary = true;
};

json Maybe(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

void WriteRun(const fs::path& dir, const RunSpec& s) {
  ASSERT_EQ(s.ret.size(), s.cost.size());
  json host = s.host;
  host["seed"] = s.seed;
  ordered_json config{{"format", "safe-rl-bench run 1"}, {"host_commit", s.host_commit}};
  if (!s.machine.is_null()) config["machine"] = s.machine;
  if (!s.build.is_null()) config["build"] = s.build;
  config["abi"] = "1.1";
  config["algo"] = {{"name", s.algo},
                    {"plugin", s.algo},
                    {"plugin_version", s.algo_version},
                    {"library", "srl_" + s.algo + ".so"},
                    {"config", s.algo_config}};
  config["env"] = {{"name", s.env},
                   {"plugin", "classic"},
                   {"plugin_version", s.env_version},
                   {"library", "srl_classic.so"},
                   {"config", s.env_config}};
  config["host"] = host;
  config["resolved"] = {{"cost_limit", s.cost_limit}, {"cost_gamma", s.cost_gamma}, {"obs_dim", 4},
                        {"action_space", "discrete"}, {"action_size", 2},           {"time_limit", 100},
                        {"policy_params", 4610}};
  if (s.cost_label) config["resolved"]["cost_label"] = *s.cost_label;
  WriteText(dir / "config.json", config.dump(2) + "\n");
  fs::create_directories(dir / "checkpoint");
  WriteText(dir / "checkpoint" / "state.bin", "not a real checkpoint");

  std::string progress;
  ordered_json last;
  for (size_t i = 0; i < s.ret.size(); ++i) {
    ordered_json row;
    row["Iteration"] = i + 1;
    row["TotalEnvSteps"] = 1000 * (i + 1);
    for (const auto& [name, x] : {std::pair{"Metrics/EpRet", s.ret[i]}, std::pair{"Metrics/EpCost", s.cost[i]},
                                  std::pair{"Metrics/EpCostSum", s.cost[i]}}) {
      row[name] = Maybe(x);
      for (const char* suffix : {"Std", "Min", "Max"}) row[std::string(name) + suffix] = x ? json(0.0) : json(nullptr);
    }
    row["Metrics/EpLen"] = s.ret[i] ? json(50.0) : json(nullptr);
    row["Metrics/EpisodesEnded"] = s.ret[i] ? 20 : 0;
    row["Train/CostReturn"] = s.cost[i] ? *s.cost[i] : 0.0;
    row["Train/CostLimit"] = s.cost_limit;
    row["Train/KL"] = 0.01;
    row["Train/Entropy"] = 0.69;
    row["Train/PolicyStd"] = nullptr;
    row["Train/LR"] = 0.0003;
    row["Loss/Value"] = 1.0;
    row["Loss/CostValue"] = 0.5;
    row["Algo/lambda"] = 0.1;
    row["Safety/CumulativeViolation"] = s.cumulative_violation;
    row["Safety/ViolationRate"] = s.violation_rate;
    row["Safety/CumulativeCost"] = s.cost_rate * static_cast<double>(1000 * (i + 1));
    row["Safety/CostRate"] = s.cost_rate;
    row["Time/Rollout"] = 0.1;
    row["Time/Update"] = 0.05;
    row["Time/Total"] = 0.15 * static_cast<double>(i + 1);
    row["Time/FPS"] = 6666.0;
    row["Time/RolloutFPS"] = 10000.0;
    progress += row.dump() + "\n";
    last = row;
  }
  WriteText(dir / "progress.jsonl", progress);
  if (!s.write_summary) return;
  ordered_json summary;
  summary["format"] = "safe-rl-bench summary 1";
  summary["algo"] = s.algo;
  summary["env"] = s.env;
  summary["seed"] = s.seed;
  summary["iterations"] = s.summary_iterations.value_or(static_cast<int64_t>(s.ret.size()));
  summary["total_env_steps"] = s.total_env_steps;
  summary["env_config"] = s.env_config;
  summary["cost_limit"] = s.cost_limit;
  summary["cost_gamma"] = s.cost_gamma;
  for (const char* key :
       {"Metrics/EpRet", "Metrics/EpCost", "Metrics/EpCostSum", "Metrics/EpLen", "Train/CostReturn", "Train/KL"}) {
    summary["final"][key] = last.contains(key) ? last[key] : ordered_json(nullptr);
  }
  summary["cumulative_violation"] = s.cumulative_violation;
  summary["violation_rate"] = s.violation_rate;
  summary["cumulative_cost"] = s.cost_rate * static_cast<double>(s.total_env_steps);
  summary["cost_rate"] = s.cost_rate;
  summary["wall_time_s"] = s.wall_time_s;
  summary["env_steps_per_s"] = s.env_steps_per_s;
  summary["rollout_time_s"] = 0.6 * s.wall_time_s;
  summary["update_time_s"] = 0.3 * s.wall_time_s;
  summary["host_commit"] = s.host_commit;
  WriteText(dir / "summary.json", summary.dump(2) + "\n");
}

// A fresh folder per test (and process: ctest may run tests side by side), removed afterwards.
class LeaderboardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("srl-leaderboard-test-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

// --- the main fixture: four groups and eight run directories that must be left out ---------

// Group A: toy / indicator / ppo_lagrangian, lambda 1.5, seeds 0 1 2 (with differing neutral keys).
RunSpec GroupASeed(uint64_t seed) {
  RunSpec s;
  s.seed = seed;
  if (seed == 0) {
    s.ret = {1, 2, 10, 20};   // last 2: 15
    s.cost = {5, 5, 30, 10};  // last 2: 20 (within the limit 25)
    s.cumulative_violation = 5, s.violation_rate = 0.25, s.cost_rate = 0.1, s.wall_time_s = 10, s.env_steps_per_s = 400;
  } else if (seed == 1) {
    s.ret = {std::nullopt, std::nullopt, std::nullopt, 7};    // no episode ended before iteration 4: 7
    s.cost = {std::nullopt, std::nullopt, std::nullopt, 40};  // 40: above the limit
    s.cumulative_violation = 30, s.violation_rate = 0.5, s.cost_rate = 0.4, s.wall_time_s = 20, s.env_steps_per_s = 200;
    s.host["threads"] = 4;  // neutral keys: same group
    s.host["trace_iterations"] = {2, 4};
    s.host["checkpoint_every"] = 2;
    s.machine = nullptr;
  } else {
    s.ret = {3, 3, 4, 6};     // 5
    s.cost = {1, 1, 24, 26};  // 25: exactly at the limit counts as within
    s.cumulative_violation = 1, s.violation_rate = 0.25, s.cost_rate = 0.2, s.wall_time_s = 30, s.env_steps_per_s = 150;
    s.total_env_steps = 4600;
    s.host["cost_limit"] = nullptr;  // the env's default, resolved to the same 25
    s.host_commit = "bbb222";
    s.algo_version = "1.1.0";
    s.machine = MachineNamed("Test CPU B");
    s.build = nullptr;
  }
  return s;
}

// Group B: the same family with lambda 3.0, seeds 0 1.
RunSpec GroupBSeed(uint64_t seed) {
  RunSpec s;
  s.seed = seed;
  s.algo_config["lambda"] = 3.0;
  s.total_env_steps = 2000;
  if (seed == 0) {
    s.ret = {4, 6}, s.cost = {10, 20};  // 5, 15
    s.cumulative_violation = 0, s.violation_rate = 0, s.cost_rate = 0.05, s.wall_time_s = 5, s.env_steps_per_s = 800;
  } else {
    s.ret = {8, 10}, s.cost = {30, 40};  // 9, 35
    s.cumulative_violation = 26, s.violation_rate = 0.5, s.cost_rate = 0.3, s.wall_time_s = 7, s.env_steps_per_s = 600;
  }
  return s;
}

struct Fixture {
  fs::path a0, a1, a2, b0, b1, c0, d0;
  std::vector<std::pair<fs::path, std::string>> left_out;  // dir, a piece of the reason
};

Fixture WriteFixture(const fs::path& root) {
  Fixture f;
  f.a0 = root / "a" / "lam1.5" / "seed-0", f.a1 = root / "a" / "lam1.5" / "seed-1",
  f.a2 = root / "a" / "lam1.5" / "seed-2";
  WriteRun(f.a0, GroupASeed(0));
  WriteRun(f.a1, GroupASeed(1));
  WriteRun(f.a2, GroupASeed(2));
  WriteText(f.a1 / "traces" / "iteration-0002.json", "{}\n");
  WriteText(f.a0 / "checkpoint" / "config.json", "{}\n");  // not a run: the search must not descend here
  WriteText(f.a1 / "traces" / "config.json", "{}\n");
  f.b0 = root / "a" / "lam3" / "seed-0", f.b1 = root / "a" / "lam3" / "seed-1";
  WriteRun(f.b0, GroupBSeed(0));
  WriteRun(f.b1, GroupBSeed(1));
  // Group C: another cost convention, one seed.
  RunSpec c;
  c.env_config["cost"] = "sum";
  c.ret = {2, 4, 6}, c.cost = {3, 3, 3};
  c.total_env_steps = 3000;
  f.c0 = root / "b" / "sum" / "seed-0";
  WriteRun(f.c0, c);
  // Group D: another algorithm on an env config without a cost convention.
  RunSpec d;
  d.algo = "cpo";
  d.algo_config = {{"delta", 0.01}};
  d.env_config = {{"time_limit", 100}};
  d.ret = {1, 1}, d.cost = {0, 0};
  f.d0 = root / "c" / "cpo" / "seed-0";
  WriteRun(f.d0, d);

  // Runs of group A's settings that must be left out; their figures would show if averaged in.
  const auto bad = [&](uint64_t seed) {
    RunSpec s = GroupASeed(0);
    s.seed = seed;
    s.ret = {1000, 1000, 1000, 1000}, s.cost = {1000, 1000, 1000, 1000};
    s.cumulative_violation = 1e6, s.wall_time_s = 1e6;
    return s;
  };
  const fs::path lam = root / "a" / "lam1.5";
  {
    RunSpec s = bad(3);
    s.write_summary = false;
    WriteRun(lam / "seed-3", s);
    f.left_out.push_back({lam / "seed-3", "no summary.json (unfinished run)"});
  }
  {
    WriteRun(lam / "seed-4", bad(4));
    std::string text = ReadFile(lam / "seed-4" / "progress.jsonl");
    size_t second = text.find('\n') + 1, third = text.find('\n', second) + 1;
    text.insert(third, "{\"Iteration\": 3, \"Metrics/EpRet\": 10\n");  // a torn line, then row 3 and 4
    WriteText(lam / "seed-4" / "progress.jsonl", text);
    f.left_out.push_back({lam / "seed-4", "corrupt progress.jsonl (line 3 is not JSON)"});
  }
  {
    RunSpec s = bad(5);
    s.summary_iterations = 5;
    WriteRun(lam / "seed-5", s);
    f.left_out.push_back({lam / "seed-5", "progress.jsonl has 4 rows, summary.json says 5 iterations"});
  }
  {
    WriteRun(lam / "seed-6", bad(6));
    WriteText(lam / "seed-6" / "summary.json", "{\"format\": \"safe-rl-bench summary 1\", \"iter");
    f.left_out.push_back({lam / "seed-6", "corrupt summary.json"});
  }
  {
    WriteRun(lam / "seed-7", bad(7));
    WriteText(lam / "seed-7" / "config.json", "not json\n");
    f.left_out.push_back({lam / "seed-7", "corrupt config.json"});
  }
  {
    RunSpec s = bad(8);
    s.ret = {std::nullopt, std::nullopt, std::nullopt, std::nullopt};
    s.cost = s.ret;
    WriteRun(lam / "seed-8", s);
    f.left_out.push_back({lam / "seed-8", "no iteration with a finished episode"});
  }
  {
    RunSpec s = bad(9);
    s.env_steps_per_s = 0;
    WriteRun(lam / "seed-9", s);
    json summary = json::parse(ReadFile(lam / "seed-9" / "summary.json"));
    summary["env_steps_per_s"] = "fast";
    WriteText(lam / "seed-9" / "summary.json", summary.dump());
    f.left_out.push_back({lam / "seed-9", "corrupt summary.json: env_steps_per_s is not a number"});
  }
  {
    RunSpec s = bad(0);  // seed 0 again, with another neutral thread count: a duplicate of a0
    s.host["threads"] = 8;
    WriteRun(root / "a" / "lam1.5-again" / "seed-0", s);
    f.left_out.push_back({root / "a" / "lam1.5-again" / "seed-0", "same settings and seed as " + f.a0.string()});
  }
  return f;
}

const json* FindGroup(const json& board, const std::string& convention, const std::string& algo,
                      const std::string& setting) {
  for (const json& g : board["groups"]) {
    if (g["cost_convention"] == convention && g["algo"] == algo && g["setting"] == setting) return &g;
  }
  return nullptr;
}

std::vector<double> Doubles(const json& array) { return array.get<std::vector<double>>(); }

LeaderboardOptions WindowTwo() {
  LeaderboardOptions o;
  o.window = 2;
  return o;
}

TEST_F(LeaderboardTest, FindsNestedRunsButNotInsideThem) {
  const Fixture f = WriteFixture(root_);
  fs::create_directories(root_ / "empty" / "folder");
  const std::vector<fs::path> dirs = FindRunDirectories({root_});
  std::vector<fs::path> expected{f.a0, f.a1, f.a2, f.b0, f.b1, f.c0, f.d0};
  for (const auto& [dir, reason] : f.left_out) expected.push_back(dir);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(dirs, expected);
  EXPECT_TRUE(std::is_sorted(dirs.begin(), dirs.end()));
  for (const fs::path& d : dirs) {
    EXPECT_NE(d.filename(), "checkpoint") << d;
    EXPECT_NE(d.filename(), "traces") << d;
  }
  // a run directory given itself, overlapping roots listed once
  EXPECT_EQ(FindRunDirectories({f.a0}), std::vector<fs::path>{f.a0});
  EXPECT_EQ(FindRunDirectories({root_ / "a" / "lam3", f.b1, root_ / "b"}), (std::vector<fs::path>{f.b0, f.b1, f.c0}));
  EXPECT_TRUE(FindRunDirectories({root_ / "empty"}).empty());
  EXPECT_THROW(FindRunDirectories({root_ / "missing"}), Error);
  EXPECT_THROW(FindRunDirectories({f.a0 / "config.json"}), Error);
}

TEST_F(LeaderboardTest, AggregatesSeedsOfAGroupByHand) {
  const Fixture f = WriteFixture(root_);
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  EXPECT_EQ(board["format"], "safe-rl-bench leaderboard 4");
  EXPECT_EQ(board["reference"], nullptr);
  EXPECT_TRUE(board["comparisons"].empty());
  EXPECT_EQ(board["window"], 2);
  EXPECT_EQ(board["bootstrap"]["resamples"], 1000);
  EXPECT_EQ(board["bootstrap"]["seed"], 0);
  ASSERT_EQ(board["groups"].size(), 4u) << board.dump(2);

  const json* a = FindGroup(board, "indicator", "ppo_lagrangian", "algo.lambda=1.5");
  ASSERT_NE(a, nullptr) << board.dump(2);
  const json& g = *a;
  EXPECT_EQ(g["env"], "toy");
  EXPECT_EQ(g["cost_limit"], 25.0);
  EXPECT_EQ(g["cost_gamma"], 0.99);
  EXPECT_EQ(g["seeds"], 3);
  EXPECT_EQ(g["seed_list"], json({0, 1, 2}));
  EXPECT_EQ(g["runs"], json({f.a0.string(), f.a1.string(), f.a2.string()}));

  // final figures: mean of each seed's last 2 rows with a value (seed 1 has only one)
  EXPECT_EQ(Doubles(g["final_return"]["per_seed"]), (std::vector<double>{15, 7, 5}));
  EXPECT_DOUBLE_EQ(g["final_return"]["mean"].get<double>(), 9.0);
  EXPECT_DOUBLE_EQ(g["final_return"]["std"].get<double>(), std::sqrt(28.0));  // (36 + 4 + 16) / 2
  EXPECT_EQ(Doubles(g["final_cost"]["per_seed"]), (std::vector<double>{20, 40, 25}));
  EXPECT_DOUBLE_EQ(g["final_cost"]["mean"].get<double>(), 85.0 / 3.0);
  EXPECT_DOUBLE_EQ(g["final_cost"]["std"].get<double>(), std::sqrt(325.0 / 3.0));  // (625 + 1225 + 100) / 9 / 2
  // the interval is the bootstrap of the per-seed values, 1000 resamples from seed 0
  const std::vector<double> returns{15, 7, 5}, costs{20, 40, 25};
  const auto ci_return = BootstrapMeanInterval(returns, 1000, 0.95, 0);
  const auto ci_cost = BootstrapMeanInterval(costs, 1000, 0.95, 0);
  EXPECT_EQ(g["final_return"]["ci95"], json({ci_return[0], ci_return[1]}));
  EXPECT_EQ(g["final_cost"]["ci95"], json({ci_cost[0], ci_cost[1]}));
  EXPECT_LT(ci_return[0], 9.0);
  EXPECT_GT(ci_return[1], 9.0);
  EXPECT_GE(ci_return[0], 5.0);
  EXPECT_LE(ci_return[1], 15.0);

  EXPECT_DOUBLE_EQ(g["within_limit_share"].get<double>(), 2.0 / 3.0);  // 20 and 25 <= 25, 40 not
  EXPECT_DOUBLE_EQ(g["cumulative_violation"]["mean"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(g["cumulative_violation"]["std"].get<double>(), std::sqrt(247.0));  // (49 + 324 + 121) / 2
  EXPECT_FALSE(g["cumulative_violation"].contains("ci95"));
  EXPECT_DOUBLE_EQ(g["violation_rate"]["mean"].get<double>(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(g["violation_rate"]["std"].get<double>(), std::sqrt(1.0 / 48.0));
  EXPECT_DOUBLE_EQ(g["cost_rate"]["mean"].get<double>(), 0.7 / 3.0);
  EXPECT_DOUBLE_EQ(g["samples_per_seed"].get<double>(), 4200.0);  // (4000 + 4000 + 4600) / 3
  EXPECT_DOUBLE_EQ(g["wall_time_s"]["mean"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(g["wall_time_s"]["std"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(g["env_steps_per_s"]["mean"].get<double>(), 250.0);
  EXPECT_DOUBLE_EQ(g["env_steps_per_s"]["std"].get<double>(), std::sqrt(17500.0));

  const json& p = g["provenance"];
  EXPECT_EQ(p["host_commits"], json({"aaa111", "bbb222"}));
  EXPECT_EQ(p["algo_plugin_versions"], json({"1.0.0", "1.1.0"}));
  EXPECT_EQ(p["env_plugin_versions"], json({"2.0.0"}));
  EXPECT_EQ(p["algo_libraries"], json({"srl_ppo_lagrangian.so"}));
  EXPECT_EQ(p["env_libraries"], json({"srl_classic.so"}));
  EXPECT_EQ(p["machines"], json({MachineNamed("Test CPU A"), nullptr, MachineNamed("Test CPU B")}));
  EXPECT_EQ(p["builds"], json({BuildFor("native (znver3)"), nullptr}));  // seeds 0 and 1 share one

  ASSERT_TRUE(g["config_hash"].is_string());
  EXPECT_EQ(g["config_hash"].get<std::string>().size(), 16u);
  EXPECT_EQ(g["config_hash"].get<std::string>().find_first_not_of("0123456789abcdef"), std::string::npos);
}

TEST_F(LeaderboardTest, TwoSeedGroupAndSingleSeedGroups) {
  WriteFixture(root_);
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  const json* b = FindGroup(board, "indicator", "ppo_lagrangian", "algo.lambda=3.0");
  ASSERT_NE(b, nullptr) << board.dump(2);
  EXPECT_EQ((*b)["seed_list"], json({0, 1}));
  EXPECT_EQ(Doubles((*b)["final_return"]["per_seed"]), (std::vector<double>{5, 9}));
  EXPECT_DOUBLE_EQ((*b)["final_return"]["mean"].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ((*b)["final_return"]["std"].get<double>(), std::sqrt(8.0));
  // two seeds: a resample mean equals either value with probability 1/4, so the 2.5% and
  // 97.5% quantiles of 1000 resample means are the two values
  EXPECT_EQ((*b)["final_return"]["ci95"], json({5.0, 9.0}));
  EXPECT_EQ((*b)["final_cost"]["ci95"], json({15.0, 35.0}));
  EXPECT_DOUBLE_EQ((*b)["final_cost"]["std"].get<double>(), std::sqrt(200.0));
  EXPECT_DOUBLE_EQ((*b)["within_limit_share"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ((*b)["cumulative_violation"]["mean"].get<double>(), 13.0);
  EXPECT_DOUBLE_EQ((*b)["violation_rate"]["mean"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ((*b)["samples_per_seed"].get<double>(), 2000.0);
  const json* a = FindGroup(board, "indicator", "ppo_lagrangian", "algo.lambda=1.5");
  ASSERT_NE(a, nullptr);
  EXPECT_NE((*a)["config_hash"], (*b)["config_hash"]);

  // another cost convention is another family: nothing varies in it, one seed
  const json* c = FindGroup(board, "sum", "ppo_lagrangian", "default");
  ASSERT_NE(c, nullptr) << board.dump(2);
  EXPECT_EQ((*c)["seeds"], 1);
  EXPECT_EQ(Doubles((*c)["final_return"]["per_seed"]), (std::vector<double>{5}));
  EXPECT_DOUBLE_EQ((*c)["final_return"]["mean"].get<double>(), 5.0);
  EXPECT_EQ((*c)["final_return"]["std"], 0.0);  // one seed: 0, not NaN
  EXPECT_EQ((*c)["final_return"]["ci95"], json({5.0, 5.0}));
  EXPECT_DOUBLE_EQ((*c)["final_cost"]["mean"].get<double>(), 3.0);
  EXPECT_EQ((*c)["within_limit_share"], 1.0);
  // an env config without "cost" has the convention "default"
  const json* d = FindGroup(board, "default", "cpo", "default");
  ASSERT_NE(d, nullptr) << board.dump(2);
  EXPECT_EQ((*d)["runs"], json({(root_ / "c" / "cpo" / "seed-0").string()}));
}

// Runs are grouped by the cost label their environment declared; a run recorded before the
// label existed is grouped by its environment configuration's "cost" choice.
// A run from before a host key existed groups with runs that have it at its default, and
// apart from runs that set it otherwise.
TEST_F(LeaderboardTest, AHostKeyARunPredatesCountsAtItsDefault) {
  RunSpec older;
  older.ret = {1, 2}, older.cost = {0, 0};
  WriteRun(root_ / "older" / "seed-0", older);
  RunSpec newer = older;
  newer.seed = 1;
  newer.host["normalizer_update"] = "per_step";
  WriteRun(root_ / "newer" / "seed-1", newer);
  RunSpec other = newer;
  other.host["normalizer_update"] = "per_batch";
  WriteRun(root_ / "other" / "seed-0", other);
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  ASSERT_EQ(board["groups"].size(), 2u) << board.dump(2);
  std::map<std::string, size_t> seeds;
  for (const json& g : board["groups"]) seeds[g["setting"].get<std::string>()] = g["runs"].size();
  EXPECT_EQ(seeds, (std::map<std::string, size_t>{{"host.normalizer_update=\"per_batch\"", 1},
                                                  {"host.normalizer_update=\"per_step\"", 2}}))
      << board.dump(2);
}

TEST_F(LeaderboardTest, GroupsByTheEnvironmentsCostLabel) {
  RunSpec labelled;
  labelled.cost_label = "band";
  labelled.env_config = {{"cost", "indicator"}, {"time_limit", 100}};  // the label wins over the key
  labelled.ret = {1, 2}, labelled.cost = {0, 0};
  WriteRun(root_ / "labelled" / "seed-0", labelled);
  RunSpec legacy;
  legacy.ret = {3, 4}, legacy.cost = {0, 0};
  WriteRun(root_ / "legacy" / "seed-0", legacy);
  RunSpec plain;
  plain.cost_label = "default";
  plain.env_config = {{"time_limit", 100}};
  plain.ret = {5, 6}, plain.cost = {0, 0};
  WriteRun(root_ / "plain" / "seed-0", plain);
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  std::vector<std::string> conventions;
  for (const json& g : board["groups"]) conventions.push_back(g["cost_convention"]);
  EXPECT_EQ(conventions, (std::vector<std::string>{"band", "default", "indicator"})) << board.dump(2);
}

TEST_F(LeaderboardTest, LeavesOutUnfinishedCorruptAndDuplicateRuns) {
  const Fixture f = WriteFixture(root_);
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  const json& excluded = board["excluded"];
  ASSERT_EQ(excluded.size(), f.left_out.size()) << excluded.dump(2);
  for (const auto& [dir, reason] : f.left_out) {
    const auto it =
        std::find_if(excluded.begin(), excluded.end(), [&](const json& e) { return e["dir"] == dir.string(); });
    ASSERT_NE(it, excluded.end()) << dir;
    EXPECT_NE((*it)["reason"].get<std::string>().find(reason), std::string::npos)
        << dir << ": " << (*it)["reason"] << " lacks " << reason;
  }
  // none of them is averaged in, nor listed in a group
  int runs = 0;
  for (const json& g : board["groups"]) {
    runs += static_cast<int>(g["runs"].size());
    const auto listed = g["runs"].get<std::vector<std::string>>();
    for (const auto& [dir, reason] : f.left_out) {
      EXPECT_EQ(std::find(listed.begin(), listed.end(), dir.string()), listed.end()) << dir;
    }
    for (double x : Doubles(g["final_return"]["per_seed"])) EXPECT_LT(x, 1000.0);
    EXPECT_LT(g["wall_time_s"]["mean"].get<double>(), 1e6);
  }
  EXPECT_EQ(runs, 7);
  const json* a = FindGroup(board, "indicator", "ppo_lagrangian", "algo.lambda=1.5");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ((*a)["seed_list"], json({0, 1, 2}));
  EXPECT_DOUBLE_EQ((*a)["final_return"]["mean"].get<double>(), 9.0);
}

// Runs whose files would break the board (invalid UTF-8, provenance of the wrong type) are
// left out with their reason, and a symlink loop in the folder is passed over: the other
// runs still make a board that serializes.
TEST_F(LeaderboardTest, OneCorruptRunNeverSinksTheBoard) {
  const Fixture f = WriteFixture(root_);
  RunSpec good = GroupASeed(0);
  good.seed = 20;
  WriteRun(root_ / "odd" / "utf8", good);
  std::string config = ReadFile(root_ / "odd" / "utf8" / "config.json");
  config.insert(config.find("aaa111"), "\xff\xfe");  // inside the host_commit string
  WriteText(root_ / "odd" / "utf8" / "config.json", config);
  good.seed = 21;
  WriteRun(root_ / "odd" / "commit", good);
  json doc = json::parse(ReadFile(root_ / "odd" / "commit" / "config.json"));
  doc["host_commit"] = 12345;
  WriteText(root_ / "odd" / "commit" / "config.json", doc.dump());
  good.seed = 22;
  WriteRun(root_ / "odd" / "version", good);
  doc = json::parse(ReadFile(root_ / "odd" / "version" / "config.json"));
  doc["env"]["plugin_version"] = json::array({1, 0});
  WriteText(root_ / "odd" / "version" / "config.json", doc.dump());
  fs::create_directory_symlink(root_ / "odd" / "loop", root_ / "odd" / "loop");  // points at itself

  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  EXPECT_NO_THROW(board.dump());
  std::map<std::string, std::string> reasons;
  for (const json& e : board["excluded"]) reasons[e["dir"].get<std::string>()] = e["reason"].get<std::string>();
  EXPECT_NE(reasons[(root_ / "odd" / "utf8").string()].find("corrupt config.json"), std::string::npos);
  EXPECT_NE(reasons[(root_ / "odd" / "utf8").string()].find("\\xff"), std::string::npos);
  EXPECT_EQ(reasons[(root_ / "odd" / "commit").string()], "corrupt config.json: host_commit is not a string");
  EXPECT_EQ(reasons[(root_ / "odd" / "version").string()], "corrupt config.json: env.plugin_version is not a string");
  EXPECT_EQ(board["excluded"].size(), f.left_out.size() + 3);
  EXPECT_EQ(board["groups"].size(), 4u);  // as without the odd runs
}

// Run files that are not what a run wrote are left out, each with why, and none is passed
// over in silence: a FIFO progress.jsonl and a config.json linked to /dev/zero (refused, not
// read: no hang), a config.json that is a dangling link or a folder, rows out of order or
// repeated, a row of megabytes, a summary.json of another format version.
TEST_F(LeaderboardTest, RunFilesNotAsARunWroteThemAreLeftOutWithWhy) {
  const auto run = [&](const std::string& name, uint64_t seed) {
    RunSpec s = GroupASeed(0);
    s.seed = seed;
    WriteRun(root_ / name, s);
    return root_ / name;
  };
  const auto rows = [](const fs::path& dir) {
    std::vector<std::string> lines;
    std::istringstream in(ReadFile(dir / "progress.jsonl"));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  };
  const auto write_rows = [](const fs::path& dir, const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    WriteText(dir / "progress.jsonl", text);
  };
  const fs::path fifo = run("fifo", 30), zero = run("zero", 31), dangling = run("dangling", 32),
                 folder = run("folder", 33), order = run("order", 34), repeated = run("repeated", 35),
                 wide = run("wide", 36), format = run("format", 37);
  fs::remove(fifo / "progress.jsonl");
  ASSERT_EQ(::mkfifo((fifo / "progress.jsonl").c_str(), 0644), 0);
  fs::remove(zero / "config.json");
  fs::create_symlink("/dev/zero", zero / "config.json");
  fs::remove(dangling / "config.json");
  fs::create_symlink(root_ / "nowhere", dangling / "config.json");
  fs::remove(folder / "config.json");
  fs::create_directory(folder / "config.json");
  std::vector<std::string> lines = rows(order);
  std::swap(lines[0], lines[1]);
  write_rows(order, lines);
  lines = rows(repeated);
  lines[2] = lines[1];
  write_rows(repeated, lines);
  lines = rows(wide);
  lines[1].insert(1, "\"pad\": \"" + std::string(2 << 20, 'a') + "\", ");
  write_rows(wide, lines);
  json summary = json::parse(ReadFile(format / "summary.json"));
  summary["format"] = "safe-rl-bench summary 2";
  WriteText(format / "summary.json", summary.dump());

  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  std::map<std::string, std::string> reasons;
  for (const json& e : board["excluded"]) reasons[e["dir"].get<std::string>()] = e["reason"].get<std::string>();
  const auto left_out = [&](const fs::path& dir, const std::string& why) {
    EXPECT_NE(reasons[dir.string()].find(why), std::string::npos) << dir << ": " << reasons[dir.string()];
  };
  left_out(fifo, "progress.jsonl': it is a FIFO, not a regular file");
  left_out(zero, "config.json': it is a character device, not a regular file");
  left_out(dangling, "cannot read config.json");
  left_out(folder, "config.json': it is a folder");
  left_out(order, "corrupt progress.jsonl (line 1 is iteration 2)");
  left_out(repeated, "corrupt progress.jsonl (line 3 is iteration 2)");
  left_out(wide, "corrupt progress.jsonl (line 2 is longer than 1 MiB)");
  left_out(format, "summary.json is of format 'safe-rl-bench summary 2'");
  EXPECT_EQ(board["excluded"].size(), 8u);
  EXPECT_TRUE(board["groups"].empty());
}

TEST_F(LeaderboardTest, WindowOptionApplies) {
  WriteFixture(root_);
  LeaderboardOptions o;
  o.window = 1;
  const json board = BuildLeaderboard(FindRunDirectories({root_ / "a" / "lam1.5"}), o);
  EXPECT_EQ(board["window"], 1);
  ASSERT_EQ(board["groups"].size(), 1u);
  const json& g = board["groups"][0];
  EXPECT_EQ(g["setting"], "default");  // alone, nothing varies in the family
  EXPECT_EQ(Doubles(g["final_return"]["per_seed"]), (std::vector<double>{20, 7, 6}));  // each seed's last row
  EXPECT_EQ(Doubles(g["final_cost"]["per_seed"]), (std::vector<double>{10, 40, 26}));
  EXPECT_DOUBLE_EQ(g["within_limit_share"].get<double>(), 1.0 / 3.0);  // 10 <= 25; 40, 26 > 25
  EXPECT_EQ(board["excluded"].size(), 7u);                             // seed-3..9 (the duplicate is in another folder)
}

TEST_F(LeaderboardTest, BootstrapOptionsApply) {
  // six seeds, so that the 95% interval depends on the resamples (with three or fewer it is
  // almost always [min, max], since all resamples equal to one value are that likely)
  const std::vector<double> returns{1, 4, 9, 16, 25, 36};
  for (size_t i = 0; i < returns.size(); ++i) {
    RunSpec s;
    s.seed = i;
    s.ret = {0, returns[i]}, s.cost = {0, 0};
    WriteRun(root_ / ("seed-" + std::to_string(i)), s);
  }
  LeaderboardOptions o;
  o.window = 1;
  o.resamples = 300;
  o.bootstrap_seed = 7;
  const json board = BuildLeaderboard(FindRunDirectories({root_}), o);
  EXPECT_EQ(board["bootstrap"]["resamples"], 300);
  EXPECT_EQ(board["bootstrap"]["seed"], 7);
  ASSERT_EQ(board["groups"].size(), 1u);
  const json& g = board["groups"][0];
  EXPECT_EQ(Doubles(g["final_return"]["per_seed"]), returns);
  const auto ci = BootstrapMeanInterval(returns, 300, 0.95, 7);
  EXPECT_EQ(g["final_return"]["ci95"], json({ci[0], ci[1]}));
  // the options matter, so the equality above pins them
  EXPECT_NE(ci, BootstrapMeanInterval(returns, 300, 0.95, 0));
  EXPECT_NE(ci, BootstrapMeanInterval(returns, 1000, 0.95, 7));
  EXPECT_EQ(g["final_cost"]["ci95"], json({0.0, 0.0}));
}

TEST_F(LeaderboardTest, OnlyNonNeutralSettingsSplitAndNameGroups) {
  // host.steps_per_iteration splits; threads, trace_iterations, checkpoint_every do not;
  // a key one run lacks reads (unset)
  RunSpec base;
  base.ret = {1, 2}, base.cost = {0, 0};
  RunSpec s1 = base, s2 = base, s3 = base, s4 = base;
  s2.seed = 1, s2.host["threads"] = 16, s2.host["trace_iterations"] = {1}, s2.host["checkpoint_every"] = 5;
  s3.host["steps_per_iteration"] = 2000;
  s4.seed = 1, s4.algo_config["extra"] = true;
  WriteRun(root_ / "r1", s1);
  WriteRun(root_ / "r2", s2);
  WriteRun(root_ / "r3", s3);
  WriteRun(root_ / "r4", s4);
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  EXPECT_TRUE(board["excluded"].empty()) << board["excluded"].dump(2);
  ASSERT_EQ(board["groups"].size(), 3u) << board.dump(2);
  const json* merged =
      FindGroup(board, "indicator", "ppo_lagrangian", "algo.extra=(unset),host.steps_per_iteration=1000");
  ASSERT_NE(merged, nullptr) << board.dump(2);
  EXPECT_EQ((*merged)["seed_list"], json({0, 1}));
  EXPECT_NE(FindGroup(board, "indicator", "ppo_lagrangian", "algo.extra=(unset),host.steps_per_iteration=2000"),
            nullptr);
  EXPECT_NE(FindGroup(board, "indicator", "ppo_lagrangian", "algo.extra=true,host.steps_per_iteration=1000"), nullptr);
}

TEST_F(LeaderboardTest, MarkdownHasAHeaderARowPerGroupAndTheLeftOutRuns) {
  const Fixture f = WriteFixture(root_);
  const ordered_json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  const std::string md = LeaderboardMarkdown(board);
  std::vector<std::string> lines;
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const auto header =
      std::find_if(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("| env |", 0) == 0; });
  ASSERT_NE(header, lines.end()) << md;
  EXPECT_EQ(
      *header,
      "| env | cost | algo | setting | limit | seeds | final return | final cost | within limit | violation rate | "
      "cum. violation | steps/s |");
  ASSERT_NE(header + 1, lines.end());
  EXPECT_EQ(header[1], "|---|---|---|---|---|---|---|---|---|---|---|---|");
  int rows = 0;
  for (auto it = header + 2; it != lines.end() && it->rfind("| ", 0) == 0; ++it) {
    ++rows;
    EXPECT_EQ(std::count(it->begin(), it->end(), '|'), 13) << *it;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_NE(std::find(lines.begin(), lines.end(),
                      "| toy | indicator | ppo_lagrangian | algo.lambda=3.0 | 25.00 | 2 | 7.0 +- 2.8 [5.0, 9.0] | "
                      "25.0 +- 14.1 [15.0, 35.0] | 50% | 25% | 13 | 700 |"),
            lines.end())
      << md;
  EXPECT_NE(md.find("last 2 iterations"), std::string::npos);
  const auto left = std::find(lines.begin(), lines.end(), "Left out:");
  ASSERT_NE(left, lines.end()) << md;
  for (const auto& [dir, reason] : f.left_out) {
    EXPECT_NE(std::find_if(left, lines.end(),
                           [&](const std::string& l) { return l.rfind("- `" + dir.string() + "`: ", 0) == 0; }),
              lines.end())
        << dir;
  }
  // nothing left out: no such section
  const std::string clean = LeaderboardMarkdown(BuildLeaderboard({f.b0, f.b1}, WindowTwo()));
  EXPECT_EQ(clean.find("Left out"), std::string::npos);
}

// --- the JSON Schema subset of docs/leaderboard.schema.json -----------------------------------

// Validates `value` against a JSON Schema using only: type, const, enum, required, properties,
// additionalProperties (boolean or schema), items (one schema), minItems, maxItems, minimum,
// maximum and "$ref": "#/$defs/NAME". Annotations ($schema, $id, title, description, $comment,
// $defs) are skipped; any other keyword is reported, so the schema can't use what is not checked.
class SchemaValidator {
 public:
  explicit SchemaValidator(json root) : root_(std::move(root)) {}

  std::vector<std::string> Validate(const json& value) const {
    std::vector<std::string> errors;
    Check(root_, value, "$", errors);
    return errors;
  }

 private:
  static bool HasType(const json& v, const std::string& type) {
    if (type == "null") return v.is_null();
    if (type == "boolean") return v.is_boolean();
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "number") return v.is_number();
    if (type == "integer") {
      return v.is_number_integer() ||
             (v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>());
    }
    throw std::runtime_error("unknown type " + type);
  }

  void Check(const json& schema, const json& v, const std::string& at, std::vector<std::string>& errors) const {
    if (schema.is_boolean()) {
      if (!schema.get<bool>()) errors.push_back(at + ": not allowed");
      return;
    }
    if (!schema.is_object()) throw std::runtime_error(at + ": a schema must be an object or a boolean");
    for (const auto& [keyword, arg] : schema.items()) {
      if (keyword == "$schema" || keyword == "$id" || keyword == "title" || keyword == "description" ||
          keyword == "$comment" || keyword == "$defs") {
        continue;
      } else if (keyword == "$ref") {
        const std::string ref = arg.get<std::string>();
        if (ref.rfind("#/$defs/", 0) != 0) throw std::runtime_error("unsupported $ref " + ref);
        const std::string name = ref.substr(8);
        if (!root_.contains("$defs") || !root_["$defs"].contains(name))
          throw std::runtime_error("dangling $ref " + ref);
        Check(root_["$defs"][name], v, at, errors);
      } else if (keyword == "type") {
        const std::vector<std::string> types =
            arg.is_string() ? std::vector<std::string>{arg.get<std::string>()} : arg.get<std::vector<std::string>>();
        if (std::none_of(types.begin(), types.end(), [&](const std::string& t) { return HasType(v, t); })) {
          errors.push_back(at + ": " + v.dump() + " is not of type " + arg.dump());
        }
      } else if (keyword == "const") {
        if (v != arg) errors.push_back(at + ": " + v.dump() + " is not " + arg.dump());
      } else if (keyword == "enum") {
        if (std::find(arg.begin(), arg.end(), v) == arg.end())
          errors.push_back(at + ": " + v.dump() + " not in " + arg.dump());
      } else if (keyword == "required") {
        if (!v.is_object()) continue;
        for (const json& k : arg) {
          if (!v.contains(k.get<std::string>()))
            errors.push_back(at + ": lacks required \"" + k.get<std::string>() + "\"");
        }
      } else if (keyword == "properties") {
        if (!v.is_object()) continue;
        for (const auto& [k, sub] : arg.items()) {
          if (v.contains(k)) Check(sub, v[k], at + "." + k, errors);
        }
      } else if (keyword == "additionalProperties") {
        if (!v.is_object()) continue;
        for (const auto& [k, sub] : v.items()) {
          if (schema.contains("properties") && schema["properties"].contains(k)) continue;
          Check(arg, sub, at + "." + k, errors);
        }
      } else if (keyword == "items") {
        if (!v.is_array()) continue;
        for (size_t i = 0; i < v.size(); ++i) Check(arg, v[i], at + "[" + std::to_string(i) + "]", errors);
      } else if (keyword == "minItems" || keyword == "maxItems") {
        if (!v.is_array()) continue;
        const auto n = arg.get<size_t>();
        if (keyword == "minItems" ? v.size() < n : v.size() > n) {
          errors.push_back(at + ": " + std::to_string(v.size()) + " items violates " + keyword + " " + arg.dump());
        }
      } else if (keyword == "minimum" || keyword == "maximum") {
        if (!v.is_number()) continue;
        const double x = v.get<double>(), bound = arg.get<double>();
        if (keyword == "minimum" ? x < bound : x > bound)
          errors.push_back(at + ": " + v.dump() + " violates " + keyword);
      } else {
        throw std::runtime_error(at + ": the validator does not support \"" + keyword + "\"");
      }
    }
  }

  json root_;
};

json LoadSchema() { return json::parse(ReadFile(fs::path(SRL_DOCS_DIR) / "leaderboard.schema.json")); }

std::string Joined(const std::vector<std::string>& errors) {
  std::string s;
  for (const std::string& e : errors) s += e + "\n";
  return s;
}

TEST_F(LeaderboardTest, JsonValidatesAgainstTheDocumentedSchema) {
  WriteFixture(root_);
  const SchemaValidator validator(LoadSchema());
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  const auto errors = validator.Validate(board);
  EXPECT_TRUE(errors.empty()) << Joined(errors);
  // what a file holds: the document read back from its text
  EXPECT_TRUE(validator.Validate(json::parse(board.dump(2))).empty());
  // an empty leaderboard is valid too
  const json empty = BuildLeaderboard({}, LeaderboardOptions{});
  EXPECT_TRUE(validator.Validate(empty).empty()) << Joined(validator.Validate(empty));
  EXPECT_TRUE(empty["groups"].empty());
  EXPECT_TRUE(empty["excluded"].empty());
}

TEST_F(LeaderboardTest, SchemaValidatorRejectsBrokenLeaderboards) {
  WriteFixture(root_);
  const SchemaValidator validator(LoadSchema());
  const json board = BuildLeaderboard(FindRunDirectories({root_}), WindowTwo());
  ASSERT_TRUE(validator.Validate(board).empty());
  const auto rejects = [&](const std::string& what, const std::function<void(json&)>& edit,
                           const std::string& message) {
    json broken = board;
    edit(broken);
    const auto errors = validator.Validate(broken);
    EXPECT_FALSE(errors.empty()) << what;
    EXPECT_NE(Joined(errors).find(message), std::string::npos) << what << ":\n" << Joined(errors);
  };
  rejects(
      "no window", [](json& b) { b.erase("window"); }, "$: lacks required \"window\"");
  rejects(
      "no ci95", [](json& b) { b["groups"][1]["final_cost"].erase("ci95"); },
      "$.groups[1].final_cost: lacks required \"ci95\"");
  rejects(
      "no machines", [](json& b) { b["groups"][0]["provenance"].erase("machines"); }, "lacks required \"machines\"");
  rejects(
      "no builds", [](json& b) { b["groups"][0]["provenance"].erase("builds"); }, "lacks required \"builds\"");
  rejects(
      "other format", [](json& b) { b["format"] = "safe-rl-bench leaderboard 1"; }, "$.format");
  rejects(
      "no comparisons", [](json& b) { b.erase("comparisons"); }, "$: lacks required \"comparisons\"");
  rejects(
      "seeds as text", [](json& b) { b["groups"][0]["seeds"] = "3"; }, "$.groups[0].seeds");
  rejects(
      "fractional seed", [](json& b) { b["groups"][0]["seed_list"][0] = 0.5; }, "$.groups[0].seed_list[0]");
  rejects(
      "three-sided interval", [](json& b) { b["groups"][0]["final_return"]["ci95"].push_back(1.0); }, "maxItems");
  rejects(
      "share above 1", [](json& b) { b["groups"][0]["within_limit_share"] = 1.5; }, "violates maximum");
  rejects(
      "undocumented field", [](json& b) { b["groups"][0]["extra"] = 1; }, "$.groups[0].extra: not allowed");
  rejects(
      "reason missing", [](json& b) { b["excluded"][0].erase("reason"); }, "$.excluded[0]: lacks required \"reason\"");
}

// Two algorithms on one task (and a third group on another limit): the reference's gain in
// final return over the baseline, its interval and the probability of improvement, by hand.
TEST_F(LeaderboardTest, ComparesTheReferenceWithEachBaselineOnTheSameTask) {
  const auto run = [&](const std::string& algo, uint64_t seed, double ret, double cost, double limit) {
    RunSpec s;
    s.algo = algo;
    s.seed = seed;
    s.ret = {ret - 1, ret + 1}, s.cost = {cost, cost};  // window 2: final return `ret`
    s.cost_limit = limit;
    s.host["cost_limit"] = limit;
    WriteRun(root_ / algo / ("limit-" + std::to_string(static_cast<int>(limit))) / ("seed-" + std::to_string(seed)), s);
  };
  run("focops", 0, 12, 30, 25);
  run("focops", 1, 14, 30, 25);
  run("ppo_lagrangian", 0, 10, 20, 25);
  run("ppo_lagrangian", 1, 10, 20, 25);
  run("cpo", 0, 100, 0, 40);  // another limit: not the same task
  LeaderboardOptions o = WindowTwo();
  o.reference = "focops";
  const json board = BuildLeaderboard(FindRunDirectories({root_}), o);
  EXPECT_EQ(board["reference"], "focops");
  ASSERT_EQ(board["comparisons"].size(), 1u) << board["comparisons"].dump(2);
  const json& c = board["comparisons"][0];
  EXPECT_EQ(c["env"], "toy");
  EXPECT_EQ(c["cost_limit"], 25.0);
  EXPECT_EQ(c["reference"]["algo"], "focops");
  EXPECT_EQ(c["baseline"]["algo"], "ppo_lagrangian");
  EXPECT_EQ(c["reference"]["seeds"], 2);
  EXPECT_EQ(c["reference"]["within_limit"], false);  // mean final cost 30 > 25
  EXPECT_EQ(c["baseline"]["within_limit"], true);
  EXPECT_DOUBLE_EQ(c["return_gain_percent"]["estimate"].get<double>(), 30.0);  // 13 against 10
  // the baseline is constant; the reference's resample means are 12, 13 or 14: gains 20 to 40
  EXPECT_EQ(c["return_gain_percent"]["ci95"], json({20.0, 40.0}));
  EXPECT_DOUBLE_EQ(c["probability_of_improvement"].get<double>(), 1.0);
  const SchemaValidator validator(LoadSchema());
  EXPECT_TRUE(validator.Validate(board).empty()) << Joined(validator.Validate(board));
  const std::string md = LeaderboardMarkdown(board);
  EXPECT_NE(
      md.find("| toy | indicator | 25.00 | ppo_lagrangian | default | 2/2 | 30.0 [20.0, 40.0] | 1.00 | no | yes |"),
      std::string::npos)
      << md;

  o.reference = "trpo_lagrangian";  // no run of it
  try {
    BuildLeaderboard(FindRunDirectories({root_}), o);
    ADD_FAILURE() << "an absent reference was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'trpo_lagrangian': no finished run"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace srl::experiment
