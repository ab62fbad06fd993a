// Kills a training run at exact system calls of its start and first iterations (strace's
// fault injection: the Nth call of a syscall gets SIGKILL) and checks that whatever was
// left can always be continued, by starting the run again where no run directory was left
// or resuming it where one was, and that the finished run is bit-identical to an
// uninterrupted one; the same for kills during a resume; and an I/O error from fsync.
// Skipped when strace is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;

const std::string kRun = "train --algo ppo --env cartsafe --seed 4 --iterations 3 --set steps_per_iteration=256 "
                         "--set critic_epochs=1 --set algo.epochs=1 ";

bool HaveStrace() { return std::system("strace -V >/dev/null 2>&1") == 0; }

nlohmann::json SummaryWithoutTime(const fs::path& run) {
  nlohmann::json s = nlohmann::json::parse(ReadText(run / "summary.json"));
  for (const char* key : {"wall_time_s", "env_steps_per_s", "rollout_time_s", "update_time_s"}) s.erase(key);
  return s;
}

TEST(Crash, AKillAtAnySyscallOfTheStartLeavesARunThatFinishesBitIdentical) {
  if (!HaveStrace()) GTEST_SKIP() << "strace is not installed";
  TempDir dir;
  const fs::path whole = dir / "whole";
  ASSERT_EQ(RunCli(kRun + "--out '" + whole.string() + "'").code, 0);
  int killed = 0, restarted = 0, resumed = 0;
  for (const char* syscall : {"mkdir", "openat", "write", "fsync", "rename", "renameat2", "ftruncate"}) {
    for (int when : {1, 2, 3, 5}) {
      const std::string label = std::string(syscall) + "-" + std::to_string(when);
      SCOPED_TRACE(label);
      const fs::path run = dir / label;
      const std::string inject =
          "strace -o /dev/null -e trace=" + std::string(syscall) + " -e inject=" + syscall + ":signal=KILL:when=" +
          std::to_string(when);
      const CliResult first = RunCli(kRun + "--out '" + run.string() + "'", inject);
      if (first.code == 0) continue;  // the run made fewer such calls: nothing was killed
      ++killed;
      const bool left_a_run = fs::exists(run);
      const CliResult again = left_a_run ? RunCli("train --resume '" + run.string() + "'")
                                         : RunCli(kRun + "--out '" + run.string() + "'");
      ASSERT_EQ(again.code, 0) << (left_a_run ? "resume" : "restart") << " failed: " << again.err;
      ++(left_a_run ? resumed : restarted);
      EXPECT_EQ(ProgressWithoutTime(run), ProgressWithoutTime(whole));
      EXPECT_EQ(SummaryWithoutTime(run), SummaryWithoutTime(whole));
      for (const auto& e : fs::directory_iterator(dir.path())) {
        EXPECT_EQ(e.path().filename().string().find(".starting-"), std::string::npos)
            << "a staging directory is visible after the recovery: " << e.path();
      }
    }
  }
  std::printf("killed %d runs: %d started again, %d resumed; all bit-identical\n", killed, restarted, resumed);
  EXPECT_GE(killed, 15);
  EXPECT_GT(restarted, 0);
  EXPECT_GT(resumed, 0);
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
  const CliResult failed =
      RunCli(kRun + "--out '" + run.string() + "'", "strace -o /dev/null -e trace=fsync -e inject=fsync:error=EIO:when=10");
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


// The same during a resume: a run stopped after one iteration is resumed under a kill at
// the Nth call, and whatever that left is resumed again to the uninterrupted bits.
TEST(Crash, AKillDuringAResumeLeavesARunThatFinishesBitIdentical) {
  if (!HaveStrace()) GTEST_SKIP() << "strace is not installed";
  TempDir dir;
  const fs::path whole = dir / "whole";
  ASSERT_EQ(RunCli(kRun + "--out '" + whole.string() + "'").code, 0);
  int killed = 0;
  for (const char* syscall : {"openat", "write", "ftruncate", "fsync", "rename"}) {
    for (int when : {1, 2, 4}) {
      const std::string label = std::string(syscall) + "-" + std::to_string(when);
      SCOPED_TRACE(label);
      const fs::path run = dir / label;
      ASSERT_EQ(RunCli(kRun + "--stop-after 1 --out '" + run.string() + "'").code, 0);
      const std::string inject =
          "strace -o /dev/null -e trace=" + std::string(syscall) + " -e inject=" + syscall + ":signal=KILL:when=" +
          std::to_string(when);
      if (RunCli("train --resume '" + run.string() + "'", inject).code != 0) ++killed;
      const CliResult again = RunCli("train --resume '" + run.string() + "'");
      ASSERT_EQ(again.code, 0) << again.err;
      EXPECT_EQ(ProgressWithoutTime(run), ProgressWithoutTime(whole));
      EXPECT_EQ(SummaryWithoutTime(run), SummaryWithoutTime(whole));
    }
  }
  std::printf("killed %d resumes; all resumed again bit-identical\n", killed);
  EXPECT_GE(killed, 10);
}

}  // namespace
}  // namespace srl::testing
