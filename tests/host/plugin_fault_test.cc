// A plugin's faults stay visible and contained: a crash in a plugin call ends `train` with
// the plugin, the call and the signal on standard error and in error.json (the run stays
// resumable), a write of the wrong size is refused by name, `check` reports a crash by
// check and runs the rest, a library that aborts while loading is left out by name, and a
// library named like another is refused rather than silently chosen.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;

const std::string kFaulty = std::string(" --plugin-dir '") + SRL_TEST_FAULTY_PLUGIN_DIR + "'";
// two iterations of 256 steps: a fault after 300 steps strikes in the second, after the
// first checkpoint
const std::string kTrain =
    "train --algo ppo --env faulty_env --iterations 3 --set steps_per_iteration=256 --set critic_epochs=1 "
    "--set algo.epochs=1 --set env.after=300" +
    kFaulty;

std::string ErrorJson(const fs::path& run) {
  return nlohmann::json::parse(ReadText(run / "error.json")).at("error").get<std::string>();
}

TEST(PluginFault, ACrashInAnEnvironmentStepIsReportedByPluginCallAndSignal) {
  TempDir tmp;
  const CliResult r = RunCli(kTrain + " --set env.fault=null_step --out '" + tmp / "run" + "'");
  EXPECT_EQ(r.code, 128 + 11) << r.err;  // the process still ends by the signal
  const std::string report = "environment 'faulty_env' step() crashed with SIGSEGV (segmentation fault)";
  EXPECT_NE(r.err.find("error: " + report), std::string::npos) << r.err;
  const std::string recorded = ErrorJson(tmp.path() / "run");
  EXPECT_EQ(recorded.rfind(report, 0), 0u) << recorded;
  EXPECT_NE(recorded.find("resumable from its last checkpoint: safe-rl-bench train --resume"), std::string::npos);
  EXPECT_EQ(ProgressWithoutTime(tmp.path() / "run").size(), 1u);

  // resumable: a second session goes on from iteration 2 (this environment counts its steps
  // per process, so the fault strikes again only in iteration 3)
  const CliResult resumed = RunCli("train --resume '" + tmp / "run" + "'" + kFaulty);
  EXPECT_EQ(resumed.code, 128 + 11) << resumed.err;
  EXPECT_EQ(ProgressWithoutTime(tmp.path() / "run").size(), 2u);
}

TEST(PluginFault, ACrashOnASamplingWorkerThreadAndAStackOverflowAreReportedToo) {
  TempDir tmp;
  const CliResult r =
      RunCli(kTrain + " --set env.fault=stack_overflow --set num_envs=2 --set threads=2 --out '" + tmp / "run" + "'");
  EXPECT_EQ(r.code, 128 + 11) << r.err;
  EXPECT_NE(r.err.find("error: environment 'faulty_env' step() crashed with SIGSEGV"), std::string::npos) << r.err;
  EXPECT_NE(ErrorJson(tmp.path() / "run").find("step() crashed with SIGSEGV"), std::string::npos);
}

TEST(PluginFault, AnAbortInAnEnvironmentAndACrashInAnAlgorithmUpdateAreNamed) {
  TempDir tmp;
  const CliResult abort = RunCli(kTrain + " --set env.fault=abort_step --out '" + tmp / "abort" + "'");
  EXPECT_EQ(abort.code, 128 + 6) << abort.err;
  EXPECT_NE(abort.err.find("environment 'faulty_env' step() crashed with SIGABRT (aborted)"), std::string::npos)
      << abort.err;
  const CliResult update =
      RunCli("train --algo faulty_algo --env cartsafe --iterations 2 --set steps_per_iteration=256" + kFaulty +
             " --out '" + tmp / "update" + "'");
  EXPECT_EQ(update.code, 128 + 11) << update.err;
  EXPECT_NE(update.err.find("algorithm 'faulty_algo' update() crashed with SIGSEGV"), std::string::npos) << update.err;
  EXPECT_NE(ErrorJson(tmp.path() / "update").find("update() crashed"), std::string::npos);
}

TEST(PluginFault, AWriteOfTheWrongSizeIsRefusedByPluginAndBuffer) {
  TempDir tmp;
  const struct {
    const char* fault;
    const char* message;
  } cases[] = {
      {"long_obs", "environment 'faulty_env' step() wrote outside its observation buffer of 6 values (at element 6)"},
      {"short_obs", "environment 'faulty_env' step() wrote only 4 of the 6 values of its observation"},
      {"long_metrics", "environment 'faulty_env' step() wrote outside its metrics buffer of 2 values (at element 2)"},
      {"far_obs", "environment 'faulty_env' step() crashed with SIGSEGV"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.fault);
    const fs::path run = tmp.path() / c.fault;
    const CliResult r = RunCli(kTrain + " --set env.fault=" + c.fault + " --out '" + run.string() + "'");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(ErrorJson(run).find(c.message), std::string::npos);
    EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;  // nothing was corrupted on the way
  }
}

TEST(PluginFault, CheckReportsACrashByCheckAndRunsTheRest) {
  const std::string library = std::string(SRL_TEST_FAULTY_PLUGIN_DIR) + "/test_faulty_env.so";
  const CliResult clean = RunCli("check '" + library + "'");
  EXPECT_EQ(clean.code, 0) << clean.out << clean.err;
  const CliResult r = RunCli("check '" + library + "' --set fault=null_step --set after=100");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL  environment 'faulty_env': 600 random steps give finite outputs: environment "
                       "'faulty_env' step() crashed with SIGSEGV (segmentation fault)"),
            std::string::npos)
      << r.out;
  // every check printed its line, the later ones included
  auto lines = [](const std::string& text, const std::string& prefix) {
    size_t n = 0;
    for (size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(lines(r.out, "PASS  ") + lines(r.out, "FAIL  "), lines(clean.out, "PASS  ")) << r.out;
  EXPECT_NE(r.out.find("non-finite and out-of-range actions are refused"), std::string::npos) << r.out;
}

TEST(PluginFault, ALibraryThatAbortsWhileLoadingIsLeftOutByName) {
  const CliResult list = RunCli("list" + kFaulty);
  EXPECT_EQ(list.code, 0) << list.err;
  EXPECT_NE(list.err.find("aborting_load.so' crashed with SIGABRT (aborted) while loading"), std::string::npos)
      << list.err;
  EXPECT_NE(list.out.find("faulty_env"), std::string::npos) << list.out;
  TempDir tmp;
  const CliResult train = RunCli(kTrain + " --out '" + tmp / "run" + "'");
  EXPECT_EQ(train.code, 0) << train.err;
  EXPECT_NE(train.err.find("warning: plugin '"), std::string::npos) << train.err;
  EXPECT_NE(train.err.find("aborting_load.so' crashed with SIGABRT"), std::string::npos) << train.err;
}

TEST(PluginFault, ALibraryNamedLikeABundledPluginIsRefusedNotChosen) {
  const std::string impostor = std::string(" --plugin-dir '") + SRL_TEST_IMPOSTOR_PLUGIN_DIR + "'";
  TempDir tmp;
  for (const std::string& env : {"cartsafe", "faulty_env"}) {
    SCOPED_TRACE(env);
    const CliResult r =
        RunCli("train --algo ppo --env " + env + " --iterations 1" + impostor + " --out '" + tmp / env + "'");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("comes from plugin 'classic', a name that"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("test_classic_impostor.so"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp.path() / env));
  }
  // the algorithms, of another plugin, are still found
  EXPECT_EQ(RunCli("describe ppo" + impostor).code, 0);
}

}  // namespace
}  // namespace srl::testing
