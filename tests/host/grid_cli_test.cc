// `safe-rl-bench grid` end to end, through the real binary and plugins on tiny CartSafe runs:
// dry runs, parallel runs, skipping finished and resuming interrupted runs, recording
// failures, and refusing bad specs before anything starts.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Overrides that make each run take a fraction of a second.
const json kTiny = {{"iterations", 2}, {"steps_per_iteration", 64}, {"critic_epochs", 1}, {"algo.epochs", 1}};

json ReadJson(const fs::path& p) { return json::parse(ReadText(p)); }

// A run's console log: its name with '/' as '+'.
fs::path LogOf(const fs::path& out, std::string name) {
  std::replace(name.begin(), name.end(), '/', '+');
  return out / "logs" / (name + ".log");
}

// A grid over ppo and focops on cartsafe with seeds 0 and 1, writing to <dir>/grid; changed
// by an RFC 7386 merge patch.
json Spec(const TempDir& dir, const json& patch = json::object()) {
  json spec = {{"format", "safe-rl-bench grid 1"},
               {"out", dir / "grid"},
               {"seeds", {0, 1}},
               {"set", kTiny},
               {"envs", {"cartsafe"}},
               {"algos", {"ppo", "focops"}}};
  spec.merge_patch(patch);
  return spec;
}

std::string WriteSpec(const TempDir& dir, const json& spec) {
  const std::string path = dir / "spec.json";
  std::ofstream(path) << spec.dump(2);
  return path;
}

CliResult RunGrid(const std::string& spec_path, const std::string& flags = "") {
  return RunCli("grid '" + spec_path + "' " + flags);
}

// The --set arguments of `train` for a spec's "set" object.
std::string SetArgs(const json& set) {
  std::string args;
  for (const auto& [key, value] : set.items()) args += " --set " + key + "=" + value.dump();
  return args + " ";
}

// grid-status.json's entries by run name.
std::map<std::string, json> StatusByRun(const fs::path& out) {
  const json status = ReadJson(out / "grid-status.json");
  EXPECT_EQ(status["format"], "safe-rl-bench grid status 1");
  std::map<std::string, json> runs;
  for (const json& r : status["runs"]) runs[r["run"].get<std::string>()] = r;
  return runs;
}

size_t CountLines(const std::string& text, const std::string& prefix) {
  size_t n = 0;
  for (size_t at = 0; at < text.size();) {
    if (text.compare(at, prefix.size(), prefix) == 0) ++n;
    const size_t eol = text.find('\n', at);
    at = eol == std::string::npos ? text.size() : eol + 1;
  }
  return n;
}

const std::vector<std::string> kRuns = {"cartsafe/ppo/seed-0", "cartsafe/ppo/seed-1", "cartsafe/focops/seed-0",
                                        "cartsafe/focops/seed-1"};

TEST(GridCli, DryRunListsTheRunsAndWritesNothing) {
  TempDir dir;
  json spec = Spec(dir, {{"out", "grid"}});  // relative: taken from the working directory
  const CliResult r = RunCli("grid '" + WriteSpec(dir, spec) + "' --dry-run", "cd '" + dir.path().string() + "' &&");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out, "run "), 4u) << r.out;
  size_t at = 0;
  for (const std::string& name : kRuns) {  // in the grid's order
    const std::string out = "--out " + (dir / "grid/") + name;
    const size_t found = r.out.find(out, at);
    ASSERT_NE(found, std::string::npos) << out << " missing or out of order in\n" << r.out;
    at = found;
  }
  EXPECT_NE(r.out.find("train --algo focops --env cartsafe --seed 1 --set algo.epochs=1 --set critic_epochs=1 "
                       "--set iterations=2 --set steps_per_iteration=64 --out"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir / "grid"));
}

TEST(GridCli, RunsEveryCombinationThenSkipsThemWhenRunAgain) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir));
  const fs::path out = dir / "grid";
  CliResult r = RunGrid(spec, "--jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("grid: all 4 runs finished"), std::string::npos) << r.out;

  const std::map<std::string, json> status = StatusByRun(out);
  ASSERT_EQ(status.size(), 4u);
  std::map<fs::path, std::pair<std::string, fs::file_time_type>> written;
  for (const std::string& name : kRuns) {
    ASSERT_TRUE(status.count(name)) << name;
    EXPECT_EQ(status.at(name)["state"], "finished") << name;
    EXPECT_EQ(status.at(name)["dir"], (out / name).string());
    const fs::path run = out / name;
    ASSERT_TRUE(fs::exists(run / "summary.json")) << name;
    const json config = ReadJson(run / "config.json");
    EXPECT_EQ(config["algo"]["name"], name.find("focops") != std::string::npos ? "focops" : "ppo");
    EXPECT_EQ(config["host"]["seed"], name.back() - '0');
    EXPECT_EQ(config["host"]["steps_per_iteration"], 64);
    EXPECT_EQ(config["algo"]["config"]["epochs"], 1);
    EXPECT_EQ(ProgressWithoutTime(run).size(), 2u);
    EXPECT_TRUE(fs::exists(LogOf(out, name))) << name;
    for (const char* f : {"summary.json", "progress.jsonl", "checkpoint/state.bin"}) {
      written[run / f] = {ReadText(run / f), fs::last_write_time(run / f)};
    }
  }

  r = RunGrid(spec, "--jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("4 runs, 0 to run or resume, 4 finished"), std::string::npos) << r.out;
  for (const auto& [path, before] : written) {
    EXPECT_EQ(ReadText(path), before.first) << path;
    EXPECT_EQ(fs::last_write_time(path), before.second) << path << " was rewritten";
  }
  for (const auto& [name, s] : StatusByRun(out)) EXPECT_EQ(s["state"], "finished") << name;

  r = RunGrid(spec, "--dry-run");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(CountLines(r.out, "skip (finished)"), 4u) << r.out;
}

TEST(GridCli, ResumesAnInterruptedRunExactly) {
  TempDir dir;
  json set = kTiny;
  set["iterations"] = 3;
  const std::string spec = WriteSpec(dir, Spec(dir, {{"set", set}, {"seeds", {4}}, {"algos", {"ppo"}}}));
  const fs::path run = dir / "grid/cartsafe/ppo/seed-4";
  const std::string train = "train --algo ppo --env cartsafe --seed 4" + SetArgs(set);
  ASSERT_EQ(RunCli(train + "--out '" + (dir / "whole") + "'").code, 0);
  CliResult r = RunCli(train + "--out '" + run.string() + "' --stop-after 1");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(ProgressWithoutTime(run).size(), 1u);

  r = RunGrid(spec, "--dry-run");
  EXPECT_NE(r.out.find("resume "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("train --resume " + run.string()), std::string::npos) << r.out;

  r = RunGrid(spec);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 runs, 1 to run or resume, 0 finished"), std::string::npos) << r.out;
  EXPECT_EQ(StatusByRun(dir / "grid").at("cartsafe/ppo/seed-4")["state"], "finished");
  EXPECT_EQ(ProgressWithoutTime(run).size(), 3u);
  EXPECT_EQ(ProgressWithoutTime(dir / "whole"), ProgressWithoutTime(run));
}

TEST(GridCli, AFailingRunIsRecordedWhileTheOthersFinish) {
  TempDir dir;
  // bad_env turns its observation into NaN after 5 steps: that run fails while training
  const json broken = {{"name", "bad_env"}, {"label", "broken"}, {"set", {{"env.after", 5}}}};
  const std::string spec = WriteSpec(dir, Spec(dir, {{"envs", {"cartsafe", broken}}, {"algos", {"ppo"}}}));
  const fs::path out = dir / "grid";
  const CliResult r =
      RunCli("--plugin-dir '" + std::string(SRL_TEST_BAD_PLUGIN_DIR) + "' grid '" + spec + "' --jobs 2");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("2 of 4 runs did not finish"), std::string::npos) << r.err;
  const std::map<std::string, json> status = StatusByRun(out);
  for (const char* name : {"cartsafe/ppo/seed-0", "cartsafe/ppo/seed-1"}) {
    EXPECT_EQ(status.at(name)["state"], "finished") << name;
    EXPECT_TRUE(fs::exists(out / name / "summary.json")) << name;
  }
  for (const char* name : {"broken/ppo/seed-0", "broken/ppo/seed-1"}) {
    EXPECT_EQ(status.at(name)["state"], "failed") << name;
    EXPECT_EQ(status.at(name)["exit_code"], 1) << name;
    EXPECT_NE(status.at(name).value("message", "").find("returned a non-finite observation"), std::string::npos)
        << status.at(name).dump();
  }
  EXPECT_NE(ReadText(out / "logs/broken+ppo+seed-0.log").find("non-finite observation"), std::string::npos);
}

// a run whose plugin crashes the process fails with the crash named, not an exit code alone
TEST(GridCli, ARunKilledByAPluginCrashIsRecordedWithThePluginCall) {
  TempDir dir;
  const json crashing = {
      {"name", "faulty_env"}, {"label", "crashing"}, {"set", {{"env.fault", "null_step"}, {"env.after", 5}}}};
  const std::string spec = WriteSpec(dir, Spec(dir, {{"envs", {crashing}}, {"algos", {"ppo"}}}));
  const CliResult r =
      RunCli("--plugin-dir '" + std::string(SRL_TEST_FAULTY_PLUGIN_DIR) + "' grid '" + spec + "' --jobs 2");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  for (const auto& [name, status] : StatusByRun(dir / "grid")) {
    EXPECT_EQ(status["state"], "failed") << name;
    EXPECT_EQ(status["exit_code"], 128 + 11) << name;
    EXPECT_NE(status.value("message", "").find("environment 'faulty_env' step() crashed with SIGSEGV"),
              std::string::npos)
        << status.dump();
  }
}

// grid status reads a finished local grid back from its run directories: the failed runs
// with their messages; --wait reports failure when not every run finished.
TEST(GridCli, StatusReportsEveryRunWithItsState) {
  TempDir dir;
  const json broken = {{"name", "bad_env"}, {"label", "broken"}, {"set", {{"env.after", 5}}}};
  const std::string spec = WriteSpec(dir, Spec(dir, {{"envs", {"cartsafe", broken}}, {"algos", {"ppo"}}}));
  const std::string out = dir / "grid";
  RunCli("--plugin-dir '" + std::string(SRL_TEST_BAD_PLUGIN_DIR) + "' grid '" + spec + "' --jobs 2");
  const CliResult r = RunCli("grid status '" + out + "' --format json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json report = json::parse(r.out);
  EXPECT_EQ(report["backend"], "local");
  EXPECT_EQ(report["counts"], json({{"failed", 2}, {"finished", 2}}));
  for (const json& run : report["runs"]) {
    if (run["run"].get<std::string>().rfind("broken/", 0) == 0) {
      EXPECT_NE(run.value("message", "").find("non-finite observation"), std::string::npos) << run;
    }
  }
  const CliResult text = RunCli("grid status '" + out + "' --wait");
  EXPECT_EQ(text.code, 1) << "not every run finished";
  EXPECT_NE(text.out.find("4 runs: 2 failed, 2 finished"), std::string::npos) << text.out;
  const CliResult none = RunCli("grid status '" + (dir / "nothing") + "'");
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("holds no grid"), std::string::npos) << none.err;
}

TEST(GridCli, DryRunListsTheRunsAsJsonForOtherSchedulers) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir));
  const CliResult r = RunGrid(spec, "--dry-run --format json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json d = json::parse(r.out);
  EXPECT_EQ(d["format"], "safe-rl-bench grid runs 1");
  ASSERT_FALSE(d["runs"].empty());
  for (const json& run : d["runs"]) {
    EXPECT_EQ(run["state"], "new");
    EXPECT_EQ(run["command"][0], "safe-rl-bench");
    EXPECT_EQ(run["command"].back(), run["dir"]);  // ... --out DIR
  }
  EXPECT_FALSE(fs::exists(dir / "grid")) << "a dry run wrote files";
}

TEST(GridCli, SlurmWithoutSbatchIsRefused) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir));
  const CliResult r = RunCli("grid '" + spec + "' --backend slurm", "PATH=/nonexistent");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no sbatch on PATH"), std::string::npos) << r.err;
}

// A setting no schema knows is refused for the whole grid before any run starts.
TEST(GridCli, BadSettingsAreRefusedBeforeAnythingStarts) {
  TempDir dir;
  const json broken = {{"name", "focops"}, {"label", "broken"}, {"set", {{"algo.no_such_key", 1}}}};
  const std::string spec = WriteSpec(dir, Spec(dir, {{"algos", {"ppo", broken}}}));
  const CliResult r = RunGrid(spec, "--jobs 2");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("run 'cartsafe/broken/seed-0': algorithm 'focops' has no configuration key 'no_such_key'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(fs::path(dir / "grid") / "cartsafe")) << "a run started";
}

// A finished run whose recorded configuration is not the spec's (the spec was edited, or
// another run sits at its path) is reported, not counted as finished.
TEST(GridCli, RunsThatDifferFromTheSpecAreReported) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir, {{"seeds", {0}}, {"algos", {"ppo"}}}));
  ASSERT_EQ(RunGrid(spec).code, 0);
  json edited = Spec(dir, {{"seeds", {0}}, {"algos", {"ppo"}}});
  edited["set"]["gamma"] = 0.9;
  WriteSpec(dir, edited);
  const CliResult r = RunGrid(spec);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("1 run directory differs from the spec"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cartsafe/ppo/seed-0: host.gamma: recorded 0.99, now 0.9"), std::string::npos) << r.err;
  EXPECT_NE(RunGrid(spec, "--dry-run").code, 0);  // a dry run says so too
}

// Starts a grid of two long runs in a session of its own, waits until both are training,
// runs `kill_command` ($pid is the grid's) and returns the grid's exit code.
int InterruptGrid(const TempDir& dir, const std::string& kill_command) {
  json set = kTiny;
  set["iterations"] = 2000;  // tens of seconds
  set["steps_per_iteration"] = 512;
  const std::string spec = WriteSpec(dir, Spec(dir, {{"set", set}, {"algos", {"ppo"}}}));
  const std::string run0 = dir / "grid/cartsafe/ppo/seed-0/progress.jsonl",
                    run1 = dir / "grid/cartsafe/ppo/seed-1/progress.jsonl";
  const std::string script = "setsid '" + std::string(SRL_CLI_PATH) + "' grid '" + spec + "' --jobs 2 </dev/null >'" +
                             (dir / "grid.out") + "' 2>&1 & pid=$!; i=0; while [ $i -lt 400 ] && ! { [ -s '" + run0 +
                             "' ] && [ -s '" + run1 + "' ]; }; do sleep 0.05; i=$((i+1)); done; " + kill_command +
                             "; wait $pid; exit $?";
  const int status = std::system(script.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every run stopped resumably, at once: nothing finished, each log ends with the hint to resume.
void ExpectStoppedResumably(const TempDir& dir) {
  const fs::path out = dir / "grid";
  const std::string grid_out = ReadText(dir / "grid.out");
  for (const std::string name : {"cartsafe/ppo/seed-0", "cartsafe/ppo/seed-1"}) {
    EXPECT_NE(grid_out.find("stopped " + name + " (resumable)"), std::string::npos) << grid_out;
    EXPECT_EQ(StatusByRun(out).at(name)["state"], "stopped");
    EXPECT_FALSE(fs::exists(out / name / "summary.json")) << name << " ran to the end";
    EXPECT_NE(ReadText(LogOf(out, name)).find("stopped; continue with"), std::string::npos)
        << name << " was killed rather than stopped";
  }
  const CliResult r = RunGrid(dir / "spec.json", "--dry-run");
  EXPECT_EQ(CountLines(r.out, "resume "), 2u) << r.out;
}

TEST(GridCli, TermToTheGridStopsItsRunsAtOnce) {
  TempDir dir;
  EXPECT_EQ(InterruptGrid(dir, "kill -s TERM $pid"), 130);
  ExpectStoppedResumably(dir);
}

TEST(GridCli, CtrlCStopsItsRunsResumably) {
  TempDir dir;
  // a terminal's Ctrl-C goes to the whole foreground process group
  EXPECT_EQ(InterruptGrid(dir, "kill -s INT -- -$pid"), 130);
  ExpectStoppedResumably(dir);
}

// A closed terminal or ssh session (SIGHUP) stops the grid as Ctrl-C does.
TEST(GridCli, HangUpStopsItsRunsResumably) {
  TempDir dir;
  EXPECT_EQ(InterruptGrid(dir, "kill -s HUP $pid"), 130);
  ExpectStoppedResumably(dir);
}

// A grid killed outright (SIGKILL, no chance to forward anything) leaves no training
// process behind: each gets SIGTERM from the kernel and stops resumably.
TEST(GridCli, KillNineOfTheGridStopsItsRunsResumably) {
  TempDir dir;
  EXPECT_EQ(InterruptGrid(dir, "kill -s KILL $pid"), 137);
  const fs::path out = dir / "grid";
  for (const std::string name : {"cartsafe/ppo/seed-0", "cartsafe/ppo/seed-1"}) {
    bool stopped = false;
    for (int i = 0; i < 200 && !stopped; ++i) {  // up to 10 s for the current iteration
      stopped = ReadText(LogOf(out, name)).find("stopped; continue with") != std::string::npos;
      if (!stopped) std::system("sleep 0.05");
    }
    EXPECT_TRUE(stopped) << name << " outlived its grid:\n" << ReadText(LogOf(out, name));
    EXPECT_FALSE(fs::exists(out / name / "summary.json")) << name;
  }
  const CliResult r = RunGrid(dir / "spec.json", "--dry-run");
  EXPECT_EQ(CountLines(r.out, "resume "), 2u) << r.out;
}

// A started run that another process is training is reported as such and left alone.
TEST(GridCli, ARunLockedElsewhereIsNotRunNorFailed) {
  TempDir dir;
  const json spec = Spec(dir, {{"seeds", {0}}, {"algos", {"ppo"}}});
  const std::string path = WriteSpec(dir, spec);
  const fs::path run = dir / "grid/cartsafe/ppo/seed-0";
  ASSERT_EQ(RunCli("train --algo ppo --env cartsafe --seed 0" + SetArgs(kTiny) + "--stop-after 1 --out '" +
                   run.string() + "'")
                .code,
            0);
  // flock(1) holds the run's lock while the grid looks at it
  const std::string script = "flock -n '" + (run / ".lock").string() + "' '" + std::string(SRL_CLI_PATH) + "' grid '" +
                             path + "' </dev/null >'" + (dir / "grid.out") + "' 2>&1";
  const int status = std::system(script.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << status;
  const auto states = StatusByRun(dir / "grid");
  EXPECT_EQ(states.at("cartsafe/ppo/seed-0")["state"], "running elsewhere") << ReadText(dir / "grid.out");
  EXPECT_FALSE(fs::exists(run / "summary.json"));
  ASSERT_EQ(RunGrid(path).code, 0);  // once free, the grid finishes it
  EXPECT_TRUE(fs::exists(run / "summary.json"));
}

// Two grids on one output folder would overwrite each other's status: the second is refused.
TEST(GridCli, ASecondGridOnTheSameOutputIsRefused) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir, {{"seeds", {0}}, {"algos", {"ppo"}}}));
  fs::create_directories(fs::path(dir / "grid"));
  const std::string script = "flock -n '" + (dir / "grid/.lock") + "' '" + std::string(SRL_CLI_PATH) + "' grid '" +
                             spec + "' </dev/null >'" + (dir / "grid.out") + "' 2>&1";
  const int status = std::system(script.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(ReadText(dir / "grid.out").find("is in use by another safe-rl-bench process"), std::string::npos)
      << ReadText(dir / "grid.out");
  EXPECT_FALSE(fs::exists(fs::path(dir / "grid") / "cartsafe"));
}

TEST(GridCli, ADirectoryWithoutARunIsLeftAlone) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir, {{"seeds", {0}}, {"algos", {"ppo"}}}));
  const fs::path run = dir / "grid/cartsafe/ppo/seed-0";
  fs::create_directories(run);
  std::ofstream(run / "notes.txt") << "mine";
  const CliResult r = RunGrid(spec);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const json s = StatusByRun(dir / "grid").at("cartsafe/ppo/seed-0");
  EXPECT_EQ(s["state"], "failed");
  EXPECT_NE(s.value("message", "").find("exists but holds no run"), std::string::npos) << s.dump();
  EXPECT_EQ(std::distance(fs::directory_iterator(run), fs::directory_iterator()), 1);
}

// A run path where something other than a folder is (a loop of symbolic links, a link to
// nothing, a file) is reported as failed, naming it, and left as it is; the other runs go on.
TEST(GridCli, ALinkOrAFileAtARunPathIsReportedAndLeftAlone) {
  TempDir dir;
  const std::string spec = WriteSpec(dir, Spec(dir, {{"seeds", {0, 1, 2, 3}}, {"algos", {"ppo"}}}));
  const fs::path runs = dir / "grid/cartsafe/ppo";
  fs::create_directories(runs);
  fs::create_symlink("seed-0", runs / "seed-0");
  fs::create_symlink(dir / "nowhere", runs / "seed-1");
  std::ofstream(runs / "seed-2") << "mine";
  const std::map<std::string, std::string> expected = {
      {"seed-0", "it is a symbolic link that loops"},
      {"seed-1", "it is a symbolic link to '" + (dir / "nowhere") + "', which does not exist"},
      {"seed-2", "a file of that name exists"}};
  const CliResult dry = RunGrid(spec, "--dry-run");
  EXPECT_EQ(dry.code, 0) << dry.err;
  EXPECT_EQ(CountLines(dry.out, "blocked "), 3u) << dry.out;
  const CliResult r = RunGrid(spec);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const std::map<std::string, json> status = StatusByRun(dir / "grid");
  for (const auto& [seed, reason] : expected) {
    const json& s = status.at("cartsafe/ppo/" + seed);
    EXPECT_EQ(s["state"], "failed") << s.dump();
    EXPECT_NE(s.value("message", "").find("'" + (runs / seed).string() + "' is no run directory: " + reason),
              std::string::npos)
        << s.dump();
  }
  EXPECT_EQ(status.at("cartsafe/ppo/seed-3")["state"], "finished");
  EXPECT_EQ(fs::read_symlink(runs / "seed-0"), "seed-0");
  EXPECT_EQ(fs::read_symlink(runs / "seed-1"), dir / "nowhere");
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
  EXPECT_EQ(ReadText(runs / "seed-2"), "mine");
}

TEST(GridCli, UnknownNamesAreRefusedBeforeAnythingStarts) {
  TempDir dir;
  CliResult r = RunGrid(WriteSpec(dir, Spec(dir, {{"algos", {"ppo", "ppoo"}}})));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown algorithm 'ppoo'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'ppo'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "grid"));

  r = RunGrid(WriteSpec(dir, Spec(dir, {{"envs", {"cartsafe", "cartsaf"}}})));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown environment 'cartsaf'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "grid"));
}

TEST(GridCli, BadSpecsAreRefused) {
  TempDir dir;
  const std::string path = dir / "bad.json";
  std::ofstream(path) << "{\"format\": \"safe-rl-bench grid 1\",";
  CliResult r = RunGrid(path);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("malformed JSON in grid spec '" + path + "'"), std::string::npos) << r.err;

  r = RunGrid(dir / "missing.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot read grid spec '" + (dir / "missing.json") + "': No such file or directory"),
            std::string::npos)
      << r.err;

  r = RunGrid(WriteSpec(dir, Spec(dir, {{"seeds", {0, -1}}})));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error: grid spec: seed -1 is not a non-negative integer"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "grid"));

  EXPECT_EQ(RunCli("grid").code, 2);
  EXPECT_EQ(RunGrid(WriteSpec(dir, Spec(dir)), "--jobs 0").code, 2);
  EXPECT_FALSE(fs::exists(dir / "grid"));
}

}  // namespace
}  // namespace srl::testing
