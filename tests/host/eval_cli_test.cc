// Using a trained policy: evaluation during training leaves the training bit-identical,
// `eval` runs full episodes reproducibly from the latest or a kept checkpoint, bad requests
// are refused by name, an exported policy run by examples/run_policy (srl/policy.h and the
// compiler alone) computes the host's actions bit for bit, and `render` writes an MP4 that
// ffprobe reads with one frame per state, beside its per-step figures.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.h"
#include "framework/host/evaluation.h"
#include "framework/host/plugin_registry.h"
#include "framework/host/policy_export.h"
#include "framework/host/trained_run.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kCartsafe = "train --algo ppo --env cartsafe --iterations 12 --set steps_per_iteration=512 ";

std::vector<json> Rows(const fs::path& run) {
  std::vector<json> rows;
  std::ifstream in(run / "progress.jsonl");
  for (std::string line; std::getline(in, line);) rows.push_back(json::parse(line));
  return rows;
}

json ReadJson(const fs::path& path) { return json::parse(ReadText(path)); }

// The row without the columns that evaluating may add or change (Eval/*, Time/*).
json TrainingColumns(json row) {
  for (auto it = row.begin(); it != row.end();) {
    it = it.key().rfind("Eval/", 0) == 0 || it.key().rfind("Time/", 0) == 0 ? row.erase(it) : std::next(it);
  }
  return row;
}

TEST(Evaluation, DuringTrainingLeavesTheTrainingBitIdentical) {
  TempDir dir;
  ASSERT_EQ(RunCli(kCartsafe + "--out " + dir / "plain").code, 0);
  const CliResult r = RunCli(kCartsafe + "--set eval_every=5 --set eval_episodes=3 --out " + dir / "evaluated");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<json> plain = Rows(dir / "plain"), evaluated = Rows(dir / "evaluated");
  ASSERT_EQ(plain.size(), 12u);
  ASSERT_EQ(evaluated.size(), 12u);
  for (size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(TrainingColumns(plain[i]), TrainingColumns(evaluated[i])) << "iteration " << i + 1;
    EXPECT_FALSE(plain[i].contains("Eval/EpRet"));
    const bool due = (i + 1) % 5 == 0 || i + 1 == 12;
    EXPECT_EQ(evaluated[i]["Eval/Episodes"], due ? 3 : 0) << i + 1;
    EXPECT_EQ(evaluated[i]["Eval/EpRet"].is_number(), due) << i + 1;
  }
  // the finished checkpoints hold the same training state too: both resume alike
  EXPECT_EQ(ReadJson(dir / "plain/summary.json")["final"], ReadJson(dir / "evaluated/summary.json")["final"]);
}

TEST(Evaluation, EvalRunsFullEpisodesReproducibly) {
  TempDir dir;
  const std::string run = dir / "run";
  ASSERT_EQ(RunCli(kCartsafe + "--set keep_checkpoints=[5] --out " + run).code, 0);
  ASSERT_TRUE(fs::exists(run + "/checkpoint/iteration-0005.bin"));

  const CliResult first = RunCli("eval " + run + " --episodes 7");
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("7 episodes"), std::string::npos) << first.out;
  const std::string text = ReadText(run + "/eval/latest-mean.json");
  const json e = json::parse(text);
  EXPECT_EQ(e["format"], "safe-rl-bench eval 1");
  EXPECT_EQ(e["checkpoint"]["iteration"], 12);
  ASSERT_EQ(e["episodes"].size(), 7u);
  double sum = 0.0;
  for (const json& ep : e["episodes"]) {
    sum += ep["return"].get<double>();
    // full episodes: each ends by termination or at the time limit, never by a batch
    EXPECT_TRUE(ep["end"] == "terminated" || ep["length"] == e["env_config"]["time_limit"]) << ep;
  }
  EXPECT_DOUBLE_EQ(e["return"]["mean"].get<double>(), sum / 7);
  EXPECT_LE(e["return"]["ci95"][0].get<double>(), e["return"]["mean"].get<double>());
  EXPECT_EQ(e["within_limit"], e["cost_return"]["mean"].get<double>() <= e["cost_limit"].get<double>());
  EXPECT_NE(e["command"].get<std::string>().find("eval " + run + " --episodes 7"), std::string::npos);

  ASSERT_EQ(RunCli("eval " + run + " --episodes 7").code, 0);
  EXPECT_EQ(ReadText(run + "/eval/latest-mean.json"), text) << "the same evaluation gave another file";

  ASSERT_EQ(RunCli("eval " + run + " --episodes 7 --seed 9 --name other").code, 0);
  EXPECT_NE(ReadJson(run + "/eval/other.json")["episodes"][0]["seed"], e["episodes"][0]["seed"]);

  const CliResult kept = RunCli("eval " + run + " --checkpoint 5 --mode sample --episodes 3");
  ASSERT_EQ(kept.code, 0) << kept.err;
  const json k = ReadJson(run + "/eval/iteration-5-sample.json");
  EXPECT_EQ(k["checkpoint"]["iteration"], 5);
  EXPECT_EQ(k["mode"], "sample");

  const CliResult shorter = RunCli("eval " + run + " --episodes 2 --set env.time_limit=20 --name short");
  ASSERT_EQ(shorter.code, 0) << shorter.err;
  const json s = ReadJson(run + "/eval/short.json");
  EXPECT_EQ(s["env_overrides"], json({{"time_limit", 20}}));
  for (const json& ep : s["episodes"]) EXPECT_LE(ep["length"].get<int>(), 20);
}

// faulty_env (without a fault) reports the metrics 0 and 0.25 on every step
TEST(Evaluation, ReportsEachMetricSummedOverTheEpisode) {
  TempDir dir;
  const std::string faulty = std::string(" --plugin-dir '") + SRL_TEST_FAULTY_PLUGIN_DIR + "'";
  const std::string run = dir / "run";
  ASSERT_EQ(RunCli("train --algo ppo --env faulty_env --iterations 1 --set steps_per_iteration=256" + faulty +
                   " --out " + run)
                .code,
            0);
  const CliResult r = RunCli("eval " + run + " --episodes 3" + faulty);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("the sum of each metric"), std::string::npos) << r.out;
  const json e = ReadJson(run + "/eval/latest-mean.json");
  for (const json& ep : e["episodes"]) {
    EXPECT_EQ(ep["metric_sums"]["first"].get<double>(), 0.0) << ep;
    EXPECT_DOUBLE_EQ(ep["metric_sums"]["second"].get<double>(), 0.25 * ep["length"].get<double>()) << ep;
  }
  EXPECT_DOUBLE_EQ(e["metric_sums"]["second"]["mean"].get<double>(), 0.25 * e["length"]["mean"].get<double>());
}

TEST(Evaluation, BadRequestsAreRefusedByName) {
  TempDir dir;
  const std::string run = dir / "run";
  ASSERT_EQ(RunCli(kCartsafe + "--set keep_checkpoints=[5,10] --out " + run).code, 0);
  const auto refused = [](const std::string& args, const std::string& part) {
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << "\n" << r.err;
  };
  refused("eval " + run + " --checkpoint 7", "kept no checkpoint of iteration 7 (kept: 5, 10)");
  refused("eval " + run + " --checkpoint last", "neither 'latest' nor a positive iteration");
  refused("eval " + run + " --set gamma=0.5", "eval --set takes env.KEY settings only ('gamma' is not one)");
  refused("eval " + run + " --set env.bogus=1", "no configuration key 'bogus'");
  refused("eval " + run + " --seed -3", "must not be negative");
  refused("eval " + run + " --name ../config", "--name '../config' is not a plain name");
  refused("eval " + run + " --name /tmp/elsewhere", "is not a plain name");
  refused("eval " + dir / "nothing", "is not a run directory (it has no config.json)");
  refused("export " + run + " --out /nonexistent/folder/policy.json", "cannot write '/nonexistent/folder/policy.json'");
  fs::remove(run + "/checkpoint/state.bin");
  refused("eval " + run, "has no checkpoint");
  std::ofstream(run + "/checkpoint/state.bin") << "SRLCKPT2 an older build's checkpoint";
  refused("eval " + run, "has format SRLCKPT2");
  EXPECT_FALSE(fs::exists(run + "/eval")) << "a refused evaluation left files";
}

// export, render and leaderboard never write over the run they read: an output that is one of
// its files or in one of its folders, directly, through ".." or through a symbolic link, is
// refused naming the run file; a file of another name beside them is written.
TEST(Evaluation, OutputsNeverOverwriteTheRunTheyRead) {
  TempDir dir;
  const std::string run = dir / "run";
  ASSERT_EQ(RunCli(kCartsafe + "--out " + run).code, 0);
  const std::map<std::string, std::string> before = Snapshot(run);
  fs::create_symlink(run + "/checkpoint/state.bin", dir / "link");
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"export " + run + " --out " + run + "/checkpoint/state.bin", "'" + run + "/checkpoint/state.bin', a file of"},
      {"export " + run + " --out " + run + "/checkpoint/../summary.json", "'" + run + "/summary.json', a file of"},
      {"export " + run + " --out " + dir / "link", "'" + run + "/checkpoint/state.bin', a file of the run it reads"},
      {"export " + run + " --out " + run, "is the run directory '" + run + "' itself"},
      {"render " + run + " --out " + run + "/progress.csv", "'" + run + "/progress.csv', a file of the run it reads"},
      {"leaderboard " + dir.path().string() + " -o " + run + "/config.json", "/config.json', a file of the run"}};
  for (const auto& [args, part] : refused) {
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_EQ(Snapshot(run), before);
  const CliResult beside = RunCli("export " + run + " --out " + run + "/policy.json");
  EXPECT_EQ(beside.code, 0) << beside.err;
}

// Runs examples/run_policy on `policy` with `observations` (hexadecimal floats) as input.
std::string RunPolicyExample(const std::string& policy, const std::string& observations, const TempDir& dir) {
  std::ofstream(dir / "obs.txt") << observations;
  const std::string command = std::string(SRL_RUN_POLICY_PATH) + " " + policy + " < " + dir / "obs.txt";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  EXPECT_EQ(::pclose(pipe), 0) << command;
  return out;
}

std::string HexLine(const std::vector<double>& values) {
  std::string line;
  char number[64];
  for (size_t i = 0; i < values.size(); ++i) {
    std::snprintf(number, sizeof number, i ? " %a" : "%a", values[i]);
    line += number;
  }
  return line + "\n";
}

TEST(Evaluation, AnExportedPolicyActsOutsideTheFrameworkBitForBit) {
  host::PluginRegistry registry;
  registry.LoadDirectories({SRL_TEST_PLUGIN_DIR});
  for (const std::string env : {"hopper_speed", "cartsafe"}) {
    TempDir dir;
    const std::string run = dir / "run";
    ASSERT_EQ(
        RunCli("train --algo ppo --env " + env + " --iterations 3 --set steps_per_iteration=1024 --out " + run).code,
        0);
    const CliResult exported = RunCli("export " + run + " --out " + dir / "policy.json");
    ASSERT_EQ(exported.code, 0) << exported.err;

    // the host's deterministic evaluation, recording what it saw and did
    const host::TrainedRun trained = host::OpenTrainedRun(registry, run, "latest");
    const exported::Policy policy = host::ExportPolicy(trained.trainer->policy(), trained.trainer->normalizer(),
                                                       trained.setup.config, trained.trainer->spec());
    const host::Actor mean = host::MeanActor(policy);
    std::string observations, actions;
    const host::Actor recording = [&](std::span<const double> obs, std::span<double> action) {
      mean(obs, action);
      observations += HexLine({obs.begin(), obs.end()});
      actions += HexLine({action.begin(), action.end()});
    };
    host::EnvInstance instance(trained.setup.env, trained.setup.env_config);
    const std::vector<uint64_t> seeds = host::EpisodeSeeds(1, "test", 0, 2);
    host::RunEpisodes(instance, recording, seeds, 0.99);
    ASSERT_GT(observations.size(), 1000u);

    EXPECT_EQ(RunPolicyExample(dir / "policy.json", observations, dir), actions) << env;
  }
}

bool OnPath(const std::string& tool) { return std::system(("command -v " + tool + " > /dev/null").c_str()) == 0; }

TEST(OutsideTools, SpinningUpReadsProgressTxtAndEvalTableReadsTheRuns) {
  if (!OnPath("python3")) GTEST_SKIP() << "no python3";
  TempDir dir;
  const std::string run = dir / "runs/cartsafe/ppo/seed-0";
  ASSERT_EQ(RunCli(kCartsafe + "--set eval_every=4 --set eval_episodes=2 --out " + run).code, 0);
  const std::string scripts = std::string(SRL_SOURCE_DIR) + "/benchmarks/";
  ASSERT_EQ(std::system(("python3 " + scripts + "spinup_progress.py " + run + " 2> /dev/null").c_str()), 0);
  std::ifstream txt(run + "/progress.txt");
  std::string header, line;
  std::getline(txt, header);
  EXPECT_EQ(header.rfind("Epoch\tTotalEnvInteracts\tAverageEpRet\tStdEpRet", 0), 0u) << header;
  EXPECT_NE(header.find("\tAverageTestEpRet\t"), std::string::npos) << header;
  const std::vector<json> rows = Rows(run);
  for (const json& row : rows) {
    ASSERT_TRUE(std::getline(txt, line));
    std::istringstream fields(line);
    double epoch, steps, ret;
    fields >> epoch >> steps >> ret;
    EXPECT_EQ(epoch, row["Iteration"].get<double>());
    EXPECT_EQ(steps, row["TotalEnvSteps"].get<double>());
    EXPECT_EQ(ret, row["Metrics/EpRet"].get<double>());
  }
  EXPECT_FALSE(std::getline(txt, line));

  const std::string table = dir / "table.md";
  ASSERT_EQ(std::system(("cd " + dir.path().string() + " && python3 " + scripts +
                         "eval_table.py runs --episodes 3 --bin " + SRL_CLI_PATH + " --out " + table + " > /dev/null")
                            .c_str()),
            0);
  const std::string text = ReadText(table);
  EXPECT_NE(text.find("### cartsafe, limit"), std::string::npos) << text;
  EXPECT_NE(text.find("| ppo | 1 |"), std::string::npos) << text;
  EXPECT_EQ(ReadJson(run + "/eval/latest-mean.json")["episodes"].size(), 3u);
}

TEST(Render, WritesAVideoWithAFramePerStateAndItsFigures) {
  if (!OnPath("ffmpeg") || !OnPath("ffprobe")) GTEST_SKIP() << "ffmpeg or ffprobe is not on PATH (scripts/setup.sh)";
  TempDir dir;
  const std::string run = dir / "run";
  ASSERT_EQ(
      RunCli("train --algo ppo --env hopper_speed --iterations 2 --set steps_per_iteration=512 --out " + run).code, 0);
  const std::string video = dir / "hop.mp4";
  const CliResult r =
      RunCli("render " + run + " --out " + video + " --episodes 2 --width 64 --height 48 --set env.time_limit=15");
  if (r.err.find("rendering: ") != std::string::npos) GTEST_SKIP() << "cannot render here: " << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  // one row per step; one frame per state: each episode's first, then one per step
  std::ifstream csv(dir / "hop.steps.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("episode,step,reward,cost,cost_return,cost_limit,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  ASSERT_GT(rows, 2);
  EXPECT_LE(rows, 30);
  FILE* probe = ::popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                         "stream=nb_read_frames,width,height,codec_name -of csv=p=0 " +
                         video)
                            .c_str(),
                        "r");
  char buffer[256] = {0};
  const size_t n = std::fread(buffer, 1, sizeof buffer - 1, probe);
  ASSERT_EQ(::pclose(probe), 0);
  EXPECT_EQ(std::string(buffer, n), "h264,64,48," + std::to_string(rows + 2) + "\n");
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().rfind(".hop.mp4", 0), std::string::npos) << "a partial video was left";
  }
}

TEST(Render, BadRequestsAreRefusedByName) {
  TempDir dir;
  const std::string cartsafe = dir / "cartsafe", hopper = dir / "hopper";
  ASSERT_EQ(
      RunCli("train --algo ppo --env cartsafe --iterations 1 --set steps_per_iteration=512 --out " + cartsafe).code, 0);
  ASSERT_EQ(
      RunCli("train --algo ppo --env hopper_speed --iterations 1 --set steps_per_iteration=512 --out " + hopper).code,
      0);
  const auto refused = [&](const std::string& args, const std::string& part, const std::string& env = "") {
    const CliResult r = RunCli(args, env);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << "\n" << r.err;
  };
  const std::string out = " --out " + dir / "v.mp4";
  if (OnPath("ffmpeg")) refused("render " + cartsafe + out, "environment 'cartsafe' render() failed");
  refused("render " + hopper + out + " --width 65", "an H.264 video needs an even width and height");
  refused("render " + hopper + " --out /nonexistent/v.mp4", "'/nonexistent' is not a writable folder");
  refused("render " + hopper + out, "ffmpeg is not on PATH", "PATH=/nonexistent");
  refused("render " + hopper + out + " --set algo.clip=0.1", "render --set takes env.KEY settings only");
  fs::create_directory(dir / "folder.mp4");
  refused("render " + hopper + " --out " + dir / "folder.mp4", "folder.mp4': it exists and is not a regular file",
          "PATH=/nonexistent");  // refused before ffmpeg is looked for
  fs::create_directory(dir / "w.steps.csv");
  refused("render " + hopper + " --out " + dir / "w.mp4", "w.steps.csv': it exists and is not a regular file");
  EXPECT_FALSE(fs::exists(dir / "v.mp4"));
  EXPECT_FALSE(fs::exists(dir / "v.steps.csv"));
}

}  // namespace
}  // namespace srl::testing
