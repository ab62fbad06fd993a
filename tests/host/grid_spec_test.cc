// Grid specs: expansion into runs (order, directory layout, overrides), refusal of bad
// specs with a message naming the problem, and the on-disk state of a run.
#include "framework/experiment/grid_spec.h"
#include "framework/experiment/tune_spec.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "framework/host/error.h"

namespace srl::experiment {

using host::Error;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Sets = std::vector<std::pair<std::string, json>>;

const fs::path kBase = "/base/dir";

// A valid one-run spec, changed by an RFC 7386 merge patch (null removes a key).
json Spec(const json& patch = json::object()) {
  json spec = {
      {"format", "safe-rl-bench grid 1"}, {"out", "/grid"}, {"seeds", {0}}, {"envs", {"cartsafe"}}, {"algos", {"ppo"}}};
  spec.merge_patch(patch);
  return spec;
}

std::vector<std::string> Names(const std::vector<GridRun>& runs) {
  std::vector<std::string> names;
  for (const GridRun& r : runs) names.push_back(r.name);
  return names;
}

// The message ExpandGrid refuses `spec` with, or "" when it accepts it.
std::string ErrorOf(const json& spec) {
  try {
    ExpandGrid(spec, kBase);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void ExpectRefused(const json& spec, const std::vector<std::string>& message_parts) {
  const std::string message = ErrorOf(spec);
  EXPECT_FALSE(message.empty()) << "accepted " << spec.dump();
  for (const std::string& part : message_parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "'" << message << "' lacks '" << part << "' for " << spec.dump();
  }
}

TEST(GridSpec, ExpandsEnvsThenSettingsThenAlgosThenSeeds) {
  const std::vector<GridRun> runs = ExpandGrid(Spec({{"seeds", {3, 1}},
                                                     {"envs", {"e1", "e2"}},
                                                     {"settings", {{{"label", "s1"}}, {{"label", "s2"}}}},
                                                     {"algos", {"a1", "a2"}}}),
                                               kBase);
  EXPECT_EQ(Names(runs),
            (std::vector<std::string>{"e1/s1/a1/seed-3", "e1/s1/a1/seed-1", "e1/s1/a2/seed-3", "e1/s1/a2/seed-1",
                                      "e1/s2/a1/seed-3", "e1/s2/a1/seed-1", "e1/s2/a2/seed-3", "e1/s2/a2/seed-1",
                                      "e2/s1/a1/seed-3", "e2/s1/a1/seed-1", "e2/s1/a2/seed-3", "e2/s1/a2/seed-1",
                                      "e2/s2/a1/seed-3", "e2/s2/a1/seed-1", "e2/s2/a2/seed-3", "e2/s2/a2/seed-1"}));
  const GridRun& r = runs[13];  // e2/s2/a1/seed-1
  EXPECT_EQ(r.env, "e2");
  EXPECT_EQ(r.algo, "a1");
  EXPECT_EQ(r.seed, 1u);
}

TEST(GridSpec, LayoutWithoutSettings) {
  const std::vector<GridRun> runs = ExpandGrid(Spec({{"seeds", {7}}, {"algos", {"ppo", "focops"}}}), kBase);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].dir, fs::path("/grid/cartsafe/ppo/seed-7"));
  EXPECT_EQ(runs[1].dir, fs::path("/grid/cartsafe/focops/seed-7"));
  EXPECT_EQ(runs[1].name, "cartsafe/focops/seed-7");
  EXPECT_TRUE(runs[0].sets.empty());
}

TEST(GridSpec, EntrySeedsReplaceTheSpecSeeds) {
  const std::vector<GridRun> runs = ExpandGrid(Spec({{"seeds", {0, 1, 2}},
                                                     {"envs", {{{"name", "cartsafe"}, {"seeds", {5}}}, "gridnav"}},
                                                     {"algos", {"ppo", {{"name", "focops"}, {"seeds", {8, 9}}}}}}),
                                               kBase);
  std::vector<std::string> names;
  for (const GridRun& r : runs) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"cartsafe/ppo/seed-5", "cartsafe/focops/seed-8", "cartsafe/focops/seed-9",
                                             "gridnav/ppo/seed-0", "gridnav/ppo/seed-1", "gridnav/ppo/seed-2",
                                             "gridnav/focops/seed-8", "gridnav/focops/seed-9"}));
  EXPECT_EQ(runs[2].seed, 9u);
}

TEST(GridSpec, LayoutWithSettings) {
  const std::vector<GridRun> runs =
      ExpandGrid(Spec({{"settings", {{{"label", "gamma=0.9"}, {"set", {{"gamma", 0.9}}}}}}}), kBase);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].dir, fs::path("/grid/cartsafe/gamma=0.9/ppo/seed-0"));
  EXPECT_EQ(runs[0].name, "cartsafe/gamma=0.9/ppo/seed-0");
  EXPECT_EQ(runs[0].sets, (Sets{{"gamma", 0.9}}));
}

TEST(GridSpec, LabelsDefaultToNames) {
  const std::vector<GridRun> runs =
      ExpandGrid(Spec({{"envs", {{{"name", "hopper_speed"}, {"label", "hopper-indicator"}}}},
                       {"algos", {{{"name", "ppo"}}, {{"name", "ppo"}, {"label", "ppo-b"}}, "focops"}}}),
                 kBase);
  EXPECT_EQ(Names(runs), (std::vector<std::string>{"hopper-indicator/ppo/seed-0", "hopper-indicator/ppo-b/seed-0",
                                                   "hopper-indicator/focops/seed-0"}));
  for (const GridRun& r : runs) EXPECT_EQ(r.env, "hopper_speed");  // the label names the folder only
  EXPECT_EQ(runs[1].algo, "ppo");
}

TEST(GridSpec, OverridesApplyCommonThenEnvThenSettingThenAlgo) {
  const std::vector<GridRun> runs =
      ExpandGrid(Spec({{"set", {{"gamma", 0.9}, {"iterations", 2}}},
                       {"envs", {{{"name", "cartsafe"}, {"set", {{"gamma", 0.8}, {"env.time_limit", 50}}}}}},
                       {"settings", {{{"label", "s"}, {"set", {{"gamma", 0.7}}}}}},
                       {"algos", {{{"name", "ppo"}, {"set", {{"gamma", 0.6}, {"algo.clip", 0.1}}}}, "focops"}}}),
                 kBase);
  ASSERT_EQ(runs.size(), 2u);
  // train applies --set in this order, so a later entry wins
  EXPECT_EQ(runs[0].sets, (Sets{{"gamma", 0.9},
                                {"iterations", 2},
                                {"env.time_limit", 50},
                                {"gamma", 0.8},
                                {"gamma", 0.7},
                                {"algo.clip", 0.1},
                                {"gamma", 0.6}}));
  EXPECT_EQ(runs[1].sets,
            (Sets{{"gamma", 0.9}, {"iterations", 2}, {"env.time_limit", 50}, {"gamma", 0.8}, {"gamma", 0.7}}));
}

TEST(GridSpec, RelativeOutIsTakenFromTheBase) {
  const json spec = Spec({{"out", "runs/g"}});
  EXPECT_EQ(GridOutput(spec, kBase), fs::path("/base/dir/runs/g"));
  EXPECT_EQ(ExpandGrid(spec, kBase)[0].dir, fs::path("/base/dir/runs/g/cartsafe/ppo/seed-0"));
  EXPECT_EQ(GridOutput(Spec(), kBase), fs::path("/grid"));
}

// Every spec in benchmarks/experiments: grids expand, tune specs parse.
TEST(GridSpec, AcceptsTheSpecsInTheRepository) {
  int grids = 0, tunes = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SRL_SOURCE_DIR) / "benchmarks/experiments")) {
    if (e.path().extension() != ".json") continue;
    const json spec = json::parse(testing::ReadText(e.path()));
    if (spec.value("format", "") == "safe-rl-bench tune 1") {
      ++tunes;
      EXPECT_NO_THROW(ParseTuneSpec(spec, kBase)) << e.path();
    } else {
      ++grids;
      EXPECT_NO_THROW(EXPECT_FALSE(ExpandGrid(spec, kBase).empty())) << e.path();
    }
  }
  EXPECT_GT(grids, 0);
  EXPECT_GT(tunes, 0);
}

TEST(GridSpec, RefusesAWrongOrMissingFormat) {
  ExpectRefused(json::array(), {"must be a JSON object"});
  ExpectRefused(Spec({{"format", "safe-rl-bench grid 2"}}), {"\"format\" must be \"safe-rl-bench grid 1\""});
  ExpectRefused(Spec({{"format", nullptr}}), {"\"format\" must be \"safe-rl-bench grid 1\""});
  ExpectRefused(Spec({{"format", 1}}), {"\"format\" must be \"safe-rl-bench grid 1\""});
}

TEST(GridSpec, RefusesAMissingOut) {
  ExpectRefused(Spec({{"out", nullptr}}), {"\"out\" (the output folder) is missing"});
  ExpectRefused(Spec({{"out", 5}}), {"\"out\" (the output folder) must be a non-empty string"});
  ExpectRefused(Spec({{"out", ""}}), {"\"out\" (the output folder) must be a non-empty string"});
  ExpectRefused(Spec({{"out", 3}}), {"\"out\""});
  EXPECT_THROW(GridOutput(Spec({{"out", nullptr}}), kBase), Error);
}

TEST(GridSpec, RefusesBadSeeds) {
  ExpectRefused(Spec({{"seeds", nullptr}}), {"\"seeds\" must be a non-empty array"});
  ExpectRefused(Spec({{"seeds", json::array()}}), {"\"seeds\" must be a non-empty array"});
  ExpectRefused(Spec({{"seeds", 3}}), {"\"seeds\" must be a non-empty array"});
  ExpectRefused(Spec({{"seeds", {0, -1}}}), {"seed -1 is not a non-negative integer"});
  ExpectRefused(Spec({{"seeds", {1.5}}}), {"seed 1.5 is not a non-negative integer"});
  ExpectRefused(Spec({{"seeds", {"2"}}}), {"seed \"2\" is not a non-negative integer"});
  ExpectRefused(Spec({{"seeds", {1, 2, 1}}}), {"seed 1", "twice"});  // both would share one directory
  ExpectRefused(Spec({{"algos", {{{"name", "ppo"}, {"seeds", json::array()}}}}}),
                {"algos[0]: \"seeds\" must be a non-empty"});
  ExpectRefused(Spec({{"algos", {{{"name", "ppo"}, {"seeds", {4, 4}}}}}}), {"seed 4", "twice"});
}

TEST(GridSpec, RefusesUnknownKeys) {
  ExpectRefused(Spec({{"seed", {1}}}), {"unknown key \"seed\""});
  ExpectRefused(Spec({{"algos", {{{"name", "ppo"}, {"sets", json::object()}}}}}),
                {"algos[0] has unknown key \"sets\""});
  ExpectRefused(Spec({{"settings", {{{"label", "s"}, {"name", "x"}, {"lable", "t"}}}}}),
                {"settings[0] has unknown key \"lable\""});
}

TEST(GridSpec, RefusesBadAxes) {
  ExpectRefused(Spec({{"envs", nullptr}}), {"\"envs\" is missing"});
  ExpectRefused(Spec({{"algos", nullptr}}), {"\"algos\" is missing"});
  ExpectRefused(Spec({{"algos", json::array()}}), {"\"algos\" must be a non-empty array"});
  ExpectRefused(Spec({{"settings", json::array()}}), {"\"settings\" must be a non-empty array"});
  ExpectRefused(Spec({{"envs", {3}}}), {"envs[0] must be a name or an object"});
  ExpectRefused(Spec({{"algos", {{{"label", "x"}}}}}), {"algos[0] needs a string \"name\""});
  ExpectRefused(Spec({{"algos", {{{"name", "ppo"}, {"label", 2}}}}}), {"algos[0]: \"label\" must be a string"});
}

TEST(GridSpec, RefusesDuplicateLabels) {
  ExpectRefused(Spec({{"algos", {"ppo", "focops", "ppo"}}}), {"algos[2]: label \"ppo\" is used twice"});
  ExpectRefused(Spec({{"envs", {"cartsafe", {{"name", "gridnav"}, {"label", "cartsafe"}}}}}),
                {"envs[1]: label \"cartsafe\" is used twice"});
  ExpectRefused(Spec({{"settings", {{{"label", "s"}}, {{"label", "s"}, {"set", {{"gamma", 0.5}}}}}}}),
                {"settings[1]: label \"s\" is used twice"});
}

TEST(GridSpec, RefusesUnsafeLabels) {
  for (const char* label : {"../x", "a/b", "..", ".", "", "a b", "/abs"}) {
    ExpectRefused(Spec({{"envs", {{{"name", "cartsafe"}, {"label", label}}}}}),
                  {"envs[0]: label \"" + std::string(label) + "\" must be a non-empty [A-Za-z0-9._=-] name"});
  }
  ExpectRefused(Spec({{"algos", {"../ppo"}}}), {"algos[0]: label \"../ppo\""});  // a name used as label
  // an environment's folder would share the output folder's names with the grid's own files
  for (const char* label : {"grid-status.json", "logs", "slurm", ".lock"}) {
    ExpectRefused(Spec({{"envs", {{{"name", "cartsafe"}, {"label", label}}}}}),
                  {"envs[0]: label \"" + std::string(label) + "\" is the name of one of the grid's own files"});
  }
}

TEST(GridSpec, RefusesASettingWithoutLabel) {
  ExpectRefused(Spec({{"settings", {{{"set", {{"gamma", 0.9}}}}}}}), {"settings[0]", "label"});
  ExpectRefused(Spec({{"settings", {"fast"}}}), {"settings[0] must be an object with a label"});
}

TEST(GridSpec, RefusesSeedInsideSet) {
  ExpectRefused(Spec({{"set", {{"seed", 3}}}}), {"\"seed\" comes from \"seeds\", not \"set\""});
  ExpectRefused(Spec({{"algos", {{{"name", "ppo"}, {"set", {{"seed", 3}}}}}}}),
                {"algos[0]", "\"seed\" comes from \"seeds\""});
  ExpectRefused(Spec({{"settings", {{{"label", "s"}, {"set", {{"seed", 3}}}}}}}), {"settings[0]", "\"seed\""});
}

TEST(GridSpec, RefusesASetThatIsNotAnObject) {
  ExpectRefused(Spec({{"set", {1, 2}}}), {"\"set\" must be an object of --set keys"});
  ExpectRefused(Spec({{"set", "gamma=0.9"}}), {"\"set\" must be an object of --set keys"});
  ExpectRefused(Spec({{"envs", {{{"name", "cartsafe"}, {"set", "gamma=0.9"}}}}}),
                {"envs[0]: \"set\" must be an object"});
}

TEST(GridSpec, StateFollowsTheRunDirectory) {
  const testing::TempDir dir;
  GridRun run;
  run.dir = dir.path() / "cartsafe/ppo/seed-0";
  EXPECT_EQ(StateOf(run), GridRunState::kNew);
  fs::create_directories(run.dir);
  EXPECT_EQ(StateOf(run), GridRunState::kBlocked);  // a directory that holds no run
  std::ofstream(run.dir / "config.json") << "{}";
  EXPECT_EQ(StateOf(run), GridRunState::kResume);
  std::ofstream(run.dir / "summary.json") << "{}";
  EXPECT_EQ(StateOf(run), GridRunState::kFinished);

  EXPECT_STREQ(StateName(GridRunState::kNew), "new");
  EXPECT_STREQ(StateName(GridRunState::kFinished), "finished");
  EXPECT_STREQ(StateName(GridRunState::kResume), "resume");
  EXPECT_STREQ(StateName(GridRunState::kBlocked), "blocked");
}

}  // namespace
}  // namespace srl::experiment
