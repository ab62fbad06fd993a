// The run files' records: every field of config.json and summary.json survives a write and
// a read, runs recorded before a field existed read with its documented default, and a file
// of another format, with a missing or mistyped field, or that is not JSON is refused with a
// message naming the file and the field.
#include "framework/host/run_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace srl::host {
namespace {

using nlohmann::json;

RunConfigFile SampleConfig() {
  RunConfigFile c;
  c.host_commit = "0123456789ab";
  c.machine = {{"cpu", "Test CPU"}, {"logical_cores", 2}};
  c.build = {{"compiler", "GCC 12.2.0"}, {"target", "native (znver4)"}, {"vector_extensions", {"avx2", "fma"}}};
  c.abi = "1.2";
  c.algo = {"focops", "focops", "1.0.0", "srl_focops.so", {{"lam", 1.5}}};
  c.env = {"hopper_speed", "mujoco", "1.2.0", "srl_mujoco.so", {{"cost", "focops"}}};
  c.host = {{"seed", 9223372036854775807ull}, {"gamma", 0.99}};
  c.cost_limit = 82.748;
  c.cost_gamma = 0.99;
  c.cost_label = "focops";
  c.obs_dim = 11;
  c.action_space = "box";
  c.action_size = 3;
  c.time_limit = 1000;
  c.policy_params = 5190;
  return c;
}

// The message of the RunFileError that `parse` throws; "" when it throws none.
template <typename Parse>
std::string ErrorOf(Parse parse) {
  try {
    parse();
  } catch (const RunFileError& e) {
    return e.what();
  }
  return "";
}

TEST(RunFiles, ConfigRoundTripsEveryField) {
  const RunConfigFile c = SampleConfig();
  const RunConfigFile back = ParseRunConfig(json::parse(RunConfigDocument(c).dump()));
  EXPECT_EQ(back.host_commit, c.host_commit);
  EXPECT_EQ(back.machine, c.machine);
  EXPECT_EQ(back.build, c.build);
  EXPECT_EQ(back.abi, c.abi);
  for (const auto& [was, is] : {std::pair{&c.algo, &back.algo}, std::pair{&c.env, &back.env}}) {
    EXPECT_EQ(is->name, was->name);
    EXPECT_EQ(is->plugin, was->plugin);
    EXPECT_EQ(is->plugin_version, was->plugin_version);
    EXPECT_EQ(is->library, was->library);
    EXPECT_EQ(is->config, was->config);
  }
  EXPECT_EQ(back.host, c.host);
  EXPECT_EQ(back.cost_limit, c.cost_limit);
  EXPECT_EQ(back.cost_gamma, c.cost_gamma);
  EXPECT_EQ(back.cost_label, c.cost_label);
  EXPECT_EQ(back.obs_dim, c.obs_dim);
  EXPECT_EQ(back.action_space, c.action_space);
  EXPECT_EQ(back.action_size, c.action_size);
  EXPECT_EQ(back.time_limit, c.time_limit);
  EXPECT_EQ(back.policy_params, c.policy_params);
  // written again, the document is the same text
  EXPECT_EQ(RunConfigDocument(back).dump(2), RunConfigDocument(c).dump(2));
}

TEST(RunFiles, ConfigKeepsTheDocumentedKeyOrder) {
  const std::string text = RunConfigDocument(SampleConfig()).dump();
  size_t at = 0;
  for (const char* key :
       {"\"format\"", "\"host_commit\"", "\"machine\"", "\"build\"", "\"abi\"", "\"algo\"", "\"env\"", "\"host\"",
        "\"resolved\"", "\"cost_limit\"", "\"cost_gamma\"", "\"cost_label\"", "\"obs_dim\"", "\"action_space\"",
        "\"action_size\"", "\"time_limit\"", "\"policy_params\""}) {
    const size_t found = text.find(key, at);
    ASSERT_NE(found, std::string::npos) << key << " after offset " << at << " in " << text;
    at = found;
  }
}

TEST(RunFiles, ConfigOfAnOlderRunReadsWithTheDocumentedDefaults) {
  json doc = json::parse(RunConfigDocument(SampleConfig()).dump());
  doc.erase("machine");
  doc.erase("build");
  doc.erase("host_commit");
  doc["resolved"].erase("cost_label");
  doc["resolved"].erase("policy_params");
  doc["algo"].erase("plugin_version");
  const RunConfigFile c = ParseRunConfig(doc);
  EXPECT_TRUE(c.machine.is_null());
  EXPECT_TRUE(c.build.is_null());
  EXPECT_EQ(c.host_commit, "unknown");
  EXPECT_EQ(c.cost_label, "focops");  // the MuJoCo plugin's "cost" choice, recorded before the label
  EXPECT_EQ(c.policy_params, 0);
  EXPECT_EQ(c.algo.plugin_version, "unknown");
  doc["env"]["config"].erase("cost");
  EXPECT_EQ(ParseRunConfig(doc).cost_label, "default");
  doc["env"]["config"]["cost"] = 3;  // not a convention's name
  EXPECT_EQ(ParseRunConfig(doc).cost_label, "default");
}

TEST(RunFiles, ConfigWithAMissingOrMistypedFieldIsRefusedNamingIt) {
  const json good = json::parse(RunConfigDocument(SampleConfig()).dump());
  const auto refusal = [&](const std::function<void(json&)>& edit) {
    json doc = good;
    edit(doc);
    return ErrorOf([&] { ParseRunConfig(doc); });
  };
  EXPECT_EQ(refusal([](json& d) { d["format"] = "safe-rl-bench run 2"; }),
            "config.json is of format 'safe-rl-bench run 2'; this build reads 'safe-rl-bench run 1'");
  EXPECT_EQ(refusal([](json& d) { d.erase("format"); }), "corrupt config.json: format is missing");
  EXPECT_EQ(refusal([](json& d) { d["host_commit"] = 7; }), "corrupt config.json: host_commit is not a string");
  EXPECT_EQ(refusal([](json& d) { d["env"]["plugin_version"] = nullptr; }),
            "corrupt config.json: env.plugin_version is not a string");
  EXPECT_EQ(refusal([](json& d) { d["algo"].erase("name"); }), "corrupt config.json: algo.name is missing");
  EXPECT_EQ(refusal([](json& d) { d["algo"]["config"] = json::array(); }),
            "corrupt config.json: algo.config is not an object");
  EXPECT_EQ(refusal([](json& d) { d["host"]["seed"] = -1; }),
            "corrupt config.json: host.seed is not a seed (an integer from 0 to 2^63 - 1)");
  EXPECT_EQ(refusal([](json& d) { d["host"]["seed"] = uint64_t{1} << 63; }),  // above the host key's maximum
            "corrupt config.json: host.seed is not a seed (an integer from 0 to 2^63 - 1)");
  EXPECT_EQ(refusal([](json& d) { d["host"]["seed"] = (uint64_t{1} << 63) - 1; }), "");
  EXPECT_EQ(refusal([](json& d) { d["resolved"]["cost_limit"] = "25"; }),
            "corrupt config.json: resolved.cost_limit is not a number");
  EXPECT_EQ(refusal([](json& d) { d["resolved"]["obs_dim"] = 1.5; }),
            "corrupt config.json: resolved.obs_dim is not an integer");
  EXPECT_EQ(refusal([](json& d) { d = json::array(); }), "corrupt config.json: it is not a JSON object");
}

class RunFilesOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("srl-run-files-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  std::filesystem::path dir_;
};

TEST_F(RunFilesOnDisk, UnreadableFilesAreRefusedWithPrintableMessages) {
  const std::string missing = ErrorOf([&] { ReadRunConfig(dir_ / "config.json"); });
  EXPECT_EQ(missing, "no config.json");
  try {
    ReadRunSummary(dir_ / "summary.json");
    ADD_FAILURE() << "a missing summary.json was read";
  } catch (const RunFileError& e) {
    EXPECT_TRUE(e.missing());
  }
  const std::string garbage = ErrorOf([&] { ReadRunConfig(Write("config.json", "{\"format\": \"\xff")); });
  EXPECT_EQ(garbage.rfind("corrupt config.json: ", 0), 0u) << garbage;
  EXPECT_NE(garbage.find("\\xff"), std::string::npos) << garbage;
  EXPECT_EQ(garbage.find('\xff'), std::string::npos) << garbage;
  const std::string twice =
      ErrorOf([&] { ReadRunConfig(Write("config.json", "{\"format\": \"safe-rl-bench run 1\", \"format\": 1}")); });
  EXPECT_EQ(twice, "corrupt config.json: the key \"format\" appears twice in one object");
}

TEST_F(RunFilesOnDisk, SummaryRoundTripsAndItsNumbersAreChecked) {
  RunSummaryFile s;
  s.algo = "cpo";
  s.env = "cartsafe";
  s.seed = 4;
  s.iterations = 500;
  s.total_env_steps = 1024000;
  s.env_config = {{"time_limit", 200}};
  s.cost_limit = 10;
  s.cost_gamma = 0.99;
  s.final = {{"Metrics/EpRet", 150.5}, {"Train/KL", 0.01}};
  s.cumulative_violation = 12.5;
  s.violation_rate = 0.25;
  s.cumulative_cost = 300;
  s.cost_rate = 0.001;
  s.wall_time_s = 60.5;
  s.env_steps_per_s = 16925.6;
  s.rollout_time_s = 40;
  s.update_time_s = 20;
  s.host_commit = "abc";
  const json doc = json::parse(RunSummaryDocument(s).dump());
  EXPECT_TRUE(doc["final"]["Metrics/EpCost"].is_null());  // every final column is written
  const RunSummaryFile back = ReadRunSummary(Write("summary.json", doc.dump()));
  EXPECT_EQ(RunSummaryDocument(back).dump(), RunSummaryDocument(s).dump());
  json bad = doc;
  bad["env_steps_per_s"] = "fast";
  EXPECT_EQ(ErrorOf([&] { ParseRunSummary(bad); }), "corrupt summary.json: env_steps_per_s is not a number");
  bad = doc;
  bad.erase("iterations");
  EXPECT_EQ(ErrorOf([&] { ParseRunSummary(bad); }), "corrupt summary.json: iterations is missing");
}

TEST_F(RunFilesOnDisk, ProgressRowsAndErrorFile) {
  EXPECT_EQ(ReadProgressRows(Write("progress.jsonl", "{\"Iteration\": 1}\n{\"Iteration\": 2}\n")).size(), 2u);
  EXPECT_EQ(ErrorOf([&] { ReadProgressRows(Write("progress.jsonl", "{\"Iteration\": 1}\n{\"Itera\n")); }),
            "corrupt progress.jsonl (line 2 is not JSON)");
  EXPECT_EQ(ErrorOf([&] { ReadProgressRows(Write("progress.jsonl", "{\"Iteration\": 1}\n[1]\n")); }),
            "corrupt progress.jsonl (line 2 is not a JSON object)");
  EXPECT_EQ(ErrorOf([&] { ReadProgressRows(dir_ / "none.jsonl"); }), "no progress.jsonl");

  EXPECT_FALSE(ReadRunError(dir_ / "error.json"));
  WriteRunError(dir_ / "error.json", "the environment returned NaN");
  EXPECT_EQ(ReadRunError(dir_ / "error.json").value_or(""), "the environment returned NaN");
  Write("error.json", "{\"error\": 3}");
  EXPECT_FALSE(ReadRunError(dir_ / "error.json"));
}

TEST(RunFiles, GridStatusListsEachRunWithTheFieldsThatApply) {
  RunStatus running{"cartsafe/ppo/seed-0", "/g/cartsafe/ppo/seed-0", RunState::kRunning, 123, {}, {}, ""};
  RunStatus failed{"cartsafe/ppo/seed-1", "/g/cartsafe/ppo/seed-1", RunState::kFailed, {}, {}, 1, "NaN"};
  RunStatus done{"cartsafe/ppo/seed-2", "/g/cartsafe/ppo/seed-2", RunState::kFinished, {}, 12.5, {}, ""};
  const json doc = json::parse(GridStatusDocument("grid.json", {running, failed, done}).dump());
  EXPECT_EQ(doc["format"], kGridStatusFormat);
  EXPECT_EQ(doc["spec"], "grid.json");
  ASSERT_EQ(doc["runs"].size(), 3u);
  EXPECT_EQ(doc["runs"][0],
            json({{"run", running.run}, {"dir", "/g/cartsafe/ppo/seed-0"}, {"state", "running"}, {"pid", 123}}));
  EXPECT_EQ(doc["runs"][1], json({{"run", failed.run},
                                  {"dir", "/g/cartsafe/ppo/seed-1"},
                                  {"state", "failed"},
                                  {"exit_code", 1},
                                  {"message", "NaN"}}));
  EXPECT_EQ(doc["runs"][2]["seconds"], 12.5);
  EXPECT_EQ(RunStateName(RunState::kRunningElsewhere), std::string("running elsewhere"));
}

}  // namespace
}  // namespace srl::host
