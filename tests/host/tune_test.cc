// `safe-rl-bench tune`: the spec's parsing and refusals, the point layout, and a small COBYLA
// search end to end on CartSafe (batches longer than its 300-step episodes, so every run has
// finished episodes to score) whose evaluations are ordinary runs replayed from disk when the
// search is run again.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "framework/experiment/tune_spec.h"
#include "framework/host/error.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Spec(const json& patch = json::object()) {
  json spec = {{"format", "safe-rl-bench tune 1"},
               {"out", "tune"},
               {"algo", "focops"},
               {"env", "cartsafe"},
               {"seeds", {0, 1}},
               {"set", {{"iterations", 2}, {"steps_per_iteration", 640}, {"critic_epochs", 1}, {"algo.epochs", 1}}},
               {"parameters",
                {{"algo.lambda", {{"min", 0.5}, {"max", 3.0}, {"init", 1.5}}},
                 {"algo.nu_max", {{"min", 0.5}, {"max", 10.0}, {"init", 2.0}}}}},
               {"max_evaluations", 3}};
  spec.merge_patch(patch);
  return spec;
}

std::string RefusalOf(const json& patch) {
  try {
    experiment::ParseTuneSpec(Spec(patch), "/base");
  } catch (const host::Error& e) {
    return e.what();
  }
  return "";
}

TEST(TuneSpec, ParsesParametersInKeyOrderAndResolvesOut) {
  const experiment::TuneSpec t = experiment::ParseTuneSpec(Spec(), "/base");
  EXPECT_EQ(t.out, fs::path("/base/tune"));
  ASSERT_EQ(t.parameters.size(), 2u);
  EXPECT_EQ(t.parameters[0].key, "algo.lambda");
  EXPECT_EQ(t.parameters[1].key, "algo.nu_max");
  EXPECT_EQ(t.parameters[1].max, 10.0);
  EXPECT_EQ(t.method, "cobyla");
  EXPECT_EQ(t.max_evaluations, 3);
}

TEST(TuneSpec, RefusesBadSpecsNamingTheProblem) {
  EXPECT_NE(RefusalOf({{"format", "safe-rl-bench tune 0"}}).find("format"), std::string::npos);
  EXPECT_NE(RefusalOf({{"budget", 3}}).find("unknown key \"budget\""), std::string::npos);
  EXPECT_NE(RefusalOf({{"algo", nullptr}}).find("\"algo\""), std::string::npos);
  EXPECT_NE(RefusalOf({{"out", ""}}).find("needs a non-empty string \"out\""), std::string::npos);
  EXPECT_NE(RefusalOf({{"seeds", json::array()}}).find("seeds"), std::string::npos);
  EXPECT_NE(RefusalOf({{"seeds", {-1}}}).find("seed -1"), std::string::npos);
  EXPECT_NE(RefusalOf({{"parameters", "algo.lambda"}}).find("parameters"), std::string::npos);
  EXPECT_NE(RefusalOf({{"parameters", {{"algo.lambda", {{"min", 3.0}, {"max", 1.0}}}}}}).find("algo.lambda"),
            std::string::npos);
  EXPECT_NE(RefusalOf({{"parameters", {{"algo.lambda", {{"init", 9.0}}}}}}).find("init within"), std::string::npos);
  EXPECT_NE(RefusalOf({{"set", {{"algo.lambda", 2.0}}}}).find("also fixed"), std::string::npos);
  EXPECT_NE(RefusalOf({{"set", {{"seed", 2}}}}).find("\"seed\""), std::string::npos);
  EXPECT_NE(RefusalOf({{"method", "nelder-mead"}}).find("method"), std::string::npos);
  // of another type than a string: refused with the message, not a JSON library exception
  EXPECT_NE(RefusalOf({{"format", {{"a", 1}}}}).find("\"format\" must be"), std::string::npos);
  EXPECT_NE(RefusalOf({{"method", {{"name", "cobyla"}}}}).find("\"method\" must be"), std::string::npos);
  EXPECT_NE(RefusalOf({{"method", "bobyqa"}, {"parameters", {{"algo.nu_max", nullptr}}}}).find("at least 2"),
            std::string::npos);
  EXPECT_NE(RefusalOf({{"max_evaluations", 0}}).find("max_evaluations"), std::string::npos);
  // not narrowed to an int: 2^32 + 1 was read as 1 evaluation
  EXPECT_NE(RefusalOf({{"max_evaluations", 4294967297ull}}).find("from 1 to 100000"), std::string::npos);
  EXPECT_NE(RefusalOf({{"seeds", {3, 3}}}).find("seed 3 is listed twice"), std::string::npos);
  EXPECT_EQ(experiment::ParseTuneSpec(Spec({{"seeds", {18446744073709551615ull}}}), "/base").seeds,
            (std::vector<uint64_t>{18446744073709551615ull}));
  // a span no 6-digit search can cover (COBYLA spun on [1, 1e200])
  EXPECT_NE(RefusalOf({{"parameters", {{"algo.lambda", {{"min", 1.0}, {"max", 1e200}, {"init", 1.5}}}}}})
                .find("tune bounds must lie within +-1e9"),
            std::string::npos);
  EXPECT_NE(RefusalOf({{"parameters", {{"algo.lambda", {{"min", 1.0}, {"max", 1.0000001}, {"init", 1.0}}}}}})
                .find("equal at 6 significant digits"),
            std::string::npos);
  EXPECT_NE(RefusalOf({{"max_seconds", 0}}).find("\"max_seconds\" must be positive"), std::string::npos);
  EXPECT_NE(RefusalOf({{"parameters", {{"algo.lambda", {{"step", 0.1}}}}}}).find("unknown key \"step\""),
            std::string::npos);
  EXPECT_NE(RefusalOf({{"parameters", {{"seed", {{"min", 0}, {"max", 9}, {"init", 1}}}}}}).find("are not searched"),
            std::string::npos);
  EXPECT_NE(RefusalOf({{"method", "bobyqa"}, {"penalty", -1}}).find("\"penalty\" must not be negative"),
            std::string::npos);
}

TEST(TuneSpec, PointsAreRoundedToSixDigitsAndLaidOutPerSeed) {
  EXPECT_EQ(experiment::RoundForTuning(1.23456789), 1.23457);
  EXPECT_EQ(experiment::RoundForTuning(2.0), 2.0);
  const experiment::TuneSpec t = experiment::ParseTuneSpec(Spec(), "/base");
  const auto runs = experiment::TunePointRuns(t, {1.25, 4.0});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].dir, fs::path("/base/tune/algo.lambda=1.25_algo.nu_max=4/seed-1"));
  EXPECT_EQ(runs[1].seed, 1u);
  // the fixed overrides, then the point
  ASSERT_GE(runs[0].sets.size(), 2u);
  EXPECT_EQ(runs[0].sets[runs[0].sets.size() - 2], (std::pair<std::string, json>{"algo.lambda", 1.25}));
  EXPECT_EQ(runs[0].sets.back(), (std::pair<std::string, json>{"algo.nu_max", 4.0}));
}

TEST(TuneCli, SearchesWithOrdinaryRunsAndReplaysThemWhenRunAgain) {
  TempDir dir;
  json spec = Spec();
  spec["out"] = dir / "tune";
  const std::string path = dir / "spec.json";
  std::ofstream(path) << spec.dump();

  const CliResult first = RunCli("tune '" + path + "' --jobs 2");
  ASSERT_EQ(first.code, 0) << first.err;
  const json result = json::parse(ReadText(dir / "tune/tune.json"));
  EXPECT_EQ(result["format"], "safe-rl-bench tune result 2");
  const json& evals = result["evaluations"];
  ASSERT_EQ(evals.size(), 3u);  // max_evaluations, all distinct points
  EXPECT_EQ(evals[0]["point"], (json{{"algo.lambda", 1.5}, {"algo.nu_max", 2.0}}));  // starts at init
  for (const json& e : evals) {
    EXPECT_EQ(e["feasible"].get<bool>(), e["final_cost"].get<double>() <= e["cost_limit"].get<double>());
    ASSERT_EQ(e["runs"].size(), 2u);
    for (const json& run : e["runs"]) {
      EXPECT_TRUE(fs::path(run.get<std::string>()).is_relative()) << run;  // to the tune folder
      EXPECT_TRUE(fs::exists(fs::path(dir / "tune") / run.get<std::string>() / "summary.json")) << run;
      const json config = json::parse(ReadText(fs::path(dir / "tune") / run.get<std::string>() / "config.json"));
      EXPECT_EQ(config["algo"]["config"]["lambda"], e["point"]["algo.lambda"]);
    }
  }
  const fs::path first_run = fs::path(dir / "tune") / evals[0]["runs"][0].get<std::string>();
  const auto mtime = fs::last_write_time(first_run / "summary.json");

  // the same search again: the same points and figures, from the runs on disk
  const CliResult second = RunCli("tune '" + path + "'");
  ASSERT_EQ(second.code, 0) << second.err;
  const json again = json::parse(ReadText(dir / "tune/tune.json"));
  ASSERT_EQ(again["evaluations"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again["evaluations"][i]["point"], evals[i]["point"]);
    EXPECT_EQ(again["evaluations"][i]["final_return"], evals[i]["final_return"]);
  }
  EXPECT_EQ(fs::last_write_time(first_run / "summary.json"), mtime);
  EXPECT_NE(second.out.find("0 to run or resume, 2 finished"), std::string::npos) << second.out;
}

// A long search (tiny runs, many evaluations) for the stop tests, written to <dir>/spec.json.
std::string LongSearch(const TempDir& dir, const json& patch) {
  json spec = Spec({{"seeds", {0}}, {"max_evaluations", 500}});
  spec.merge_patch(patch);
  spec["out"] = dir / "tune";
  const std::string path = dir / "spec.json";
  std::ofstream(path) << spec.dump();
  return path;
}

// SIGTERM or SIGHUP stops the search wherever it is (in NLopt, between runs or in a run) and
// leaves tune.json consistent, marked interrupted.
TEST(TuneCli, ASignalStopsTheSearchAndLeavesTuneJsonConsistent) {
  for (const std::string signal : {"TERM", "HUP"}) {
    TempDir dir;
    const std::string path = LongSearch(dir, json::object());
    const std::string tune_json = dir / "tune/tune.json";
    const std::string script = "'" + std::string(SRL_CLI_PATH) + "' tune '" + path +
                               "' </dev/null >/dev/null 2>&1 & pid=$!; "
                               "i=0; while [ $i -lt 600 ] && ! grep -q '\"evaluation\": 2' '" +
                               tune_json + "' 2>/dev/null; do sleep 0.05; i=$((i+1)); done; kill -s " + signal +
                               " $pid; wait $pid; exit $?";
    const int status = std::system(script.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << signal;
    EXPECT_EQ(WEXITSTATUS(status), 130) << signal;
    const json result = json::parse(ReadText(tune_json));
    EXPECT_EQ(result["state"], "interrupted") << signal;
    EXPECT_GE(result["evaluations"].size(), 2u) << signal;
    EXPECT_LT(result["evaluations"].size(), 500u) << signal;
  }
}

// max_seconds bounds the search's wall time: with evaluations longer than the budget, the
// search stops after the first ones instead of converging.
TEST(TuneCli, MaxSecondsEndsTheSearch) {
  TempDir dir;
  const std::string path = LongSearch(dir, {{"max_seconds", 0.2}, {"set", {{"iterations", 10}}}});
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = RunCli("tune '" + path + "'");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.code, 0) << r.err;
  const json result = json::parse(ReadText(dir / "tune/tune.json"));
  EXPECT_EQ(result["state"], "stopped at max_seconds");
  EXPECT_LT(result["evaluations"].size(), 10u);  // not the 500 it was allowed
  EXPECT_LT(seconds, 60.0);
}

TEST(TuneCli, RefusesAnUnknownAlgorithmOrAnIntegerKeyBeforeTraining) {
  TempDir dir;
  const auto refused = [&](const json& spec_patch, const std::string& part) {
    json spec = Spec(spec_patch);
    spec["out"] = dir / "tune";
    const std::string path = dir / "spec.json";
    std::ofstream(path) << spec.dump();
    const CliResult r = RunCli("tune '" + path + "'");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "tune")) << "a run was started";
  };
  refused({{"algo", "focopz"}}, "focopz");
  // integers at the start and at both corners, so only a point inside shows it
  refused({{"parameters", {{"env.time_limit", {{"min", 10}, {"max", 300}, {"init", 100}}}}}},
          "'time_limit' must be an integer");
}

}  // namespace
}  // namespace srl::testing
