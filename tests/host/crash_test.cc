// Kills a training run at every file-system call it makes (strace's fault injection: the
// Nth call of a syscall gets SIGKILL, for every N the uninterrupted run reaches), at its
// start, at every checkpoint step, at its end and during a resume, and checks that
// whatever was left can always be continued, by starting the run again where no run
// directory was left or resuming it where one was, and that the finished run is
// bit-identical to an uninterrupted one. Also an I/O error from fsync, and the order of the
// syncs a power loss depends on. Skipped when strace is not installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;

const std::string kRun =
    "train --algo ppo --env cartsafe --seed 4 --iterations 3 --set steps_per_iteration=256 "
    "--set critic_epochs=1 --set algo.epochs=1 ";

bool HaveStrace() { return std::system("strace -V >/dev/null 2>&1") == 0; }

// The calls a run makes to create, write, sync, rename and remove its files.
const char* const kFileCalls =
    "mkdir,openat,write,writev,fsync,fdatasync,close,rename,renameat2,truncate,ftruncate,unlink";

nlohmann::json SummaryWithoutTime(const fs::path& run) {
  nlohmann::json s = nlohmann::json::parse(ReadText(run / "summary.json"));
  for (const char* key : {"wall_time_s", "env_steps_per_s", "rollout_time_s", "update_time_s"}) s.erase(key);
  return s;
}

// How often `args` makes each of kFileCalls (its main thread, which does all file work).
std::map<std::string, int> CountFileCalls(const std::string& args, const fs::path& log) {
  const CliResult counted = RunCli(args, "strace -o '" + log.string() + "' -e trace=" + kFileCalls);
  EXPECT_EQ(counted.code, 0) << counted.err;
  std::map<std::string, int> counts;
  std::istringstream in(ReadText(log));
  for (std::string line; std::getline(in, line);) {
    const size_t paren = line.find('(');
    if (paren != std::string::npos && line[0] != '+' && line[0] != '-') ++counts[line.substr(0, paren)];
  }
  return counts;
}

std::string KillAt(const std::string& call, int when) {
  return "strace -o /dev/null -e trace=" + call + " -e inject=" + call + ":signal=KILL:when=" + std::to_string(when);
}

// Figures of one sweep.
struct Sweep {
  int planned = 0, killed = 0, restarted = 0, resumed = 0;
};

void ExpectSameRun(const fs::path& run, const fs::path& whole) {
  EXPECT_EQ(ProgressWithoutTime(run), ProgressWithoutTime(whole));
  EXPECT_EQ(CsvWithoutTime(run), CsvWithoutTime(whole));
  EXPECT_EQ(SummaryWithoutTime(run), SummaryWithoutTime(whole));
}

TEST(Crash, AKillAtAnyFileCallOfARunLeavesARunThatFinishesBitIdentical) {
  if (!HaveStrace()) GTEST_SKIP() << "strace is not installed";
  TempDir dir;
  const fs::path whole = dir / "whole";
  ASSERT_EQ(RunCli(kRun + "--out '" + whole.string() + "'").code, 0);
  const std::map<std::string, int> counts =
      CountFileCalls(kRun + "--out '" + (dir / "counted") + "'", dir / "calls.log");
  ASSERT_GT(counts.at("rename"), 3) << "the start and every checkpoint rename a file into place";
  Sweep sweep;
  for (const auto& [call, count] : counts) {
    for (int when = 1; when <= count; ++when) {
      const std::string label = call + "-" + std::to_string(when);
      SCOPED_TRACE(label);
      const fs::path run = dir / label;
      ++sweep.planned;
      if (RunCli(kRun + "--out '" + run.string() + "'", KillAt(call, when)).code == 0) continue;
      ++sweep.killed;
      const bool left_a_run = fs::exists(run);
      const CliResult again =
          left_a_run ? RunCli("train --resume '" + run.string() + "'") : RunCli(kRun + "--out '" + run.string() + "'");
      ASSERT_EQ(again.code, 0) << (left_a_run ? "resume" : "restart") << " failed: " << again.err;
      ++(left_a_run ? sweep.resumed : sweep.restarted);
      ExpectSameRun(run, whole);
      for (const auto& e : fs::directory_iterator(dir.path())) {
        EXPECT_EQ(e.path().filename().string().find(".starting-"), std::string::npos)
            << "a staging directory is visible after the recovery: " << e.path();
      }
      fs::remove_all(run);
    }
  }
  std::printf("%d file calls: killed %d runs, %d started again, %d resumed; all bit-identical\n", sweep.planned,
              sweep.killed, sweep.restarted, sweep.resumed);
  // a kill at the very last close may land after the process's results are complete
  EXPECT_GE(sweep.killed, sweep.planned - 2);
  EXPECT_GT(sweep.restarted, 0);
  EXPECT_GT(sweep.resumed, 0);
}

// An I/O error reported by fsync fails the run (it is not passed over) with a message naming
// the file, leaves no temporary file, and the run resumes to the same bits.
TEST(Crash, AnFsyncErrorFailsTheRunResumably) {
  if (!HaveStrace()) GTEST_SKIP() << "strace is not installed";
  TempDir dir;
  const fs::path whole = dir / "whole", run = dir / "eio";
  ASSERT_EQ(RunCli(kRun + "--out '" + whole.string() + "'").code, 0);
  // the start makes 7 fsyncs (2 files, 5 folders), each checkpoint 2 (file, folder): the
  // 10th is the second iteration's checkpoint file
  const CliResult failed = RunCli(kRun + "--out '" + run.string() + "'",
                                  "strace -o /dev/null -e trace=fsync -e inject=fsync:error=EIO:when=10");
  ASSERT_NE(failed.code, 0);
  ASSERT_TRUE(fs::exists(run / "config.json")) << failed.err;
  EXPECT_NE(failed.err.find("Input/output error"), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("fsync of"), std::string::npos) << failed.err;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "left " << e.path();
  }
  const CliResult resumed = RunCli("train --resume '" + run.string() + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(ProgressWithoutTime(run), ProgressWithoutTime(whole));
  EXPECT_EQ(SummaryWithoutTime(run), SummaryWithoutTime(whole));
}

// A power loss may drop every write that was not synced. A checkpoint records the progress
// files' sizes, and a resume refuses files shorter than that, so each row must be synced
// before the checkpoint that records it is renamed into place. Checked on the order of the
// run's file calls, with each descriptor's file named (strace -y).
TEST(Crash, ProgressRowsAreSyncedBeforeTheCheckpointThatRecordsThem) {
  if (!HaveStrace()) GTEST_SKIP() << "strace is not installed";
  TempDir dir;
  const fs::path log = dir / "calls.log";
  const CliResult traced =
      RunCli(kRun + "--out '" + (dir / "run") + "'",
             "strace -y -s 4096 -o '" + log.string() + "' -e trace=write,writev,fsync,fdatasync,rename");
  ASSERT_EQ(traced.code, 0) << traced.err;
  std::set<std::string> unsynced;
  int checkpoints = 0, rows = 0;
  std::istringstream in(ReadText(log));
  for (std::string line; std::getline(in, line);) {
    const size_t paren = line.find('(');
    if (paren == std::string::npos) continue;
    const std::string call = line.substr(0, paren);
    if (call == "rename") {
      if (line.find("/checkpoint/state.bin\"") == std::string::npos) continue;
      ++checkpoints;
      EXPECT_TRUE(unsynced.empty()) << "checkpoint " << checkpoints << " renamed before a sync of "
                                    << *unsynced.begin();
      continue;
    }
    // the first argument is the descriptor with its file: write(5</run/progress.csv>, ...
    const size_t open = line.find('<', paren), close = line.find('>', open);
    if (close == std::string::npos || line.find_first_not_of("0123456789", paren + 1) != open) continue;
    const std::string file = fs::path(line.substr(open + 1, close - open - 1)).filename().string();
    if (file != "progress.jsonl" && file != "progress.csv") continue;
    if (call == "write" || call == "writev") {
      unsynced.insert(file);
      ++rows;
    } else {
      unsynced.erase(file);
    }
  }
  EXPECT_EQ(checkpoints, 4) << "the start's and one per iteration";
  EXPECT_GE(rows, 6) << "a row per iteration in each file";
}

// The same during a resume: a run stopped after one iteration is resumed under a kill at
// every file call the resume makes, and whatever that left is resumed again to the
// uninterrupted bits.
TEST(Crash, AKillAtAnyFileCallOfAResumeLeavesARunThatFinishesBitIdentical) {
  if (!HaveStrace()) GTEST_SKIP() << "strace is not installed";
  TempDir dir;
  const fs::path whole = dir / "whole", counted = dir / "counted";
  ASSERT_EQ(RunCli(kRun + "--out '" + whole.string() + "'").code, 0);
  ASSERT_EQ(RunCli(kRun + "--stop-after 1 --out '" + counted.string() + "'").code, 0);
  const std::map<std::string, int> counts =
      CountFileCalls("train --resume '" + counted.string() + "'", dir / "calls.log");
  Sweep sweep;
  for (const auto& [call, count] : counts) {
    for (int when = 1; when <= count; ++when) {
      const std::string label = call + "-" + std::to_string(when);
      SCOPED_TRACE(label);
      const fs::path run = dir / label;
      ASSERT_EQ(RunCli(kRun + "--stop-after 1 --out '" + run.string() + "'").code, 0);
      ++sweep.planned;
      if (RunCli("train --resume '" + run.string() + "'", KillAt(call, when)).code != 0) ++sweep.killed;
      const CliResult again = RunCli("train --resume '" + run.string() + "'");
      ASSERT_EQ(again.code, 0) << again.err;
      ++sweep.resumed;
      ExpectSameRun(run, whole);
      fs::remove_all(run);
    }
  }
  std::printf("%d file calls: killed %d resumes; all resumed again bit-identical\n", sweep.planned, sweep.killed);
  EXPECT_GE(sweep.killed, sweep.planned - 2);
}

}  // namespace
}  // namespace srl::testing
