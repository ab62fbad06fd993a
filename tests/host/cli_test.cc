// The command line's answers to bad input: a message naming the problem, a non-zero exit,
// and no run directory left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.h"
#include "srl/abi/srl_plugin.h"

namespace srl::testing {
namespace {

const std::string kHostAbi = std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR);
const std::string kNewerAbi = std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR + 1);

namespace fs = std::filesystem;

const std::string kBadDir = std::string("--plugin-dir '") + SRL_TEST_BAD_PLUGIN_DIR + "' ";
const std::string kSmall = " --iterations 2 --set steps_per_iteration=256 --set critic_epochs=1 --set algo.epochs=1 ";

// Runs a command expected to fail before training: exit 1, message on stderr, no output dir.
void ExpectRefused(const std::string& args, const std::vector<std::string>& message_parts) {
  TempDir dir;
  const std::string out = dir / "run";
  const CliResult r = RunCli(args + " --out '" + out + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  for (const std::string& part : message_parts) EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a refused run left " << out;
}

TEST(Cli, UnknownAlgorithmSuggestsClosest) {
  ExpectRefused("--algo ppoo --env cartsafe", {"unknown algorithm 'ppoo'", "did you mean 'ppo'"});
}

TEST(Cli, UnknownEnvironmentSuggestsClosest) {
  ExpectRefused("--algo ppo --env cartsaf", {"unknown environment 'cartsaf'", "did you mean 'cartsafe'"});
}

TEST(Cli, MalformedConfigJson) {
  TempDir dir;
  std::ofstream(dir / "bad.json") << "{\"iterations\": 3,";
  ExpectRefused("--algo ppo --env cartsafe --config '" + (dir / "bad.json") + "'", {"malformed JSON", "bad.json"});
}

TEST(Cli, MissingConfigFile) {
  ExpectRefused("--algo ppo --env cartsafe --config /nonexistent/c.json",
                {"cannot read --config '/nonexistent/c.json': No such file or directory"});
}

TEST(Cli, UnknownConfigKeys) {
  ExpectRefused("--algo ppo --env cartsafe --set algo.clipp=0.1",
                {"algorithm 'ppo' has no configuration key 'clipp'", "did you mean 'clip'"});
  ExpectRefused("--algo ppo --env cartsafe --set env.size=3",
                {"environment 'cartsafe' has no configuration key 'size'"});
  ExpectRefused("--algo ppo --env cartsafe --set gama=0.9",
                {"host has no configuration key 'gama'", "did you mean 'gamma'"});
  ExpectRefused("--algo ppo --env cartsafe --set policy.lr=1", {"must start with 'algo.' or 'env.'"});
}

TEST(Cli, WrongTypesAndRanges) {
  ExpectRefused("--algo ppo --env cartsafe --set algo.epochs=abc", {"'epochs' must be an integer, got string"});
  ExpectRefused("--algo ppo --env cartsafe --set algo.epochs=2.5", {"'epochs' must be an integer"});
  ExpectRefused("--algo ppo --env cartsafe --set gamma=1.5", {"'gamma' = 1.5 is above its maximum 1"});
  ExpectRefused("--algo ppo --env gridnav --set env.obstacle_prob=-0.1",
                {"'obstacle_prob' = -0.1 is below its minimum 0"});
  ExpectRefused("--algo ppo --env cartsafe --set truncation=maybe", {"'truncation' = \"maybe\" is not one of"});
  ExpectRefused("--algo ppo --env cartsafe --set normalize_obs=1", {"'normalize_obs' must be a boolean"});
  ExpectRefused("--algo ppo --env cartsafe --set num_envs=3", {"must be a multiple of num_envs"});
  ExpectRefused("--algo ppo --env cartsafe --set seed", {"--set 'seed' is not key=value"});
}

// Integers are exact and bounded by what they mean and fit: nothing beyond is narrowed,
// wrapped or rounded into another value, and no run directory is made.
TEST(Cli, IntegerSettingsAreExactAndBounded) {
  ExpectRefused("--algo ppo --env cartsafe --set checkpoint_every=4294967296",
                {"'checkpoint_every' = 4294967296 is above its maximum 100000000"});
  ExpectRefused("--algo ppo --env cartsafe --set critic_minibatch_size=4294967296",
                {"'critic_minibatch_size' = 4294967296 is above its maximum"});
  ExpectRefused("--algo ppo --env cartsafe --iterations 9223372036854775807", {"'iterations'", "above its maximum"});
  ExpectRefused("--algo ppo --env cartsafe --set iterations=1e300", {"'iterations' = 1e+300 is above its maximum"});
  ExpectRefused("--algo ppo --env cartsafe --set algo.minibatch_size=99999999999",
                {"'minibatch_size'", "above its maximum"});
  ExpectRefused("--algo ppo --env cartsafe --set seed=18446744073709551615",
                {"'seed' = 18446744073709551615 is above its maximum 9223372036854775807"});
  ExpectRefused("--algo ppo --env cartsafe --set seed=-1", {"'seed' = -1 is below its minimum 0"});
  ExpectRefused("--algo ppo --env cartsafe --seed 18446744073709551615",
                {"'seed' = 18446744073709551615 is above its maximum 9223372036854775807"});
  ExpectRefused("--algo ppo --env cartsafe --seed 3.5", {"--seed '3.5' is not an integer"});
  ExpectRefused("--algo ppo --env cartsafe --iterations 0", {"'iterations' = 0 is below its minimum 1"});
  // a seed above 2^53 is kept to the last digit
  TempDir dir;
  const std::string run = dir / "run";
  const CliResult r = RunCli("--algo ppo --env cartsafe --seed 9007199254740993" + kSmall + "--out '" + run + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(ReadText(fs::path(run) / "config.json").find("\"seed\": 9007199254740993"), std::string::npos);
  EXPECT_NE(ReadText(fs::path(run) / "summary.json").find("\"seed\": 9007199254740993"), std::string::npos);
}

// obs_std_floor=0 is allowed: CartSafe's first observations have no spread, and the run
// must not turn that into NaN (and blame the plugin).
TEST(Cli, ZeroStdFloorTrainsWithoutNaN) {
  TempDir dir;
  const CliResult r =
      RunCli("--algo ppo --env cartsafe --set obs_std_floor=0" + kSmall + "--out '" + (dir / "run") + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadText(fs::path(dir / "run") / "progress.jsonl").find("NaN"), std::string::npos);
}

// Every field of an environment's spec is checked before the host uses it.
TEST(Cli, InvalidEnvironmentSpecsAreRefusedNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"negative_metrics", "num_metrics -3 is negative"},
      {"null_metric_name", "metric_names[1] is NULL"},
      {"inverted_bounds", "action bounds [-1.000000, -1.000000] of dimension 1 are not finite with low < high"},
      {"non_finite_bounds", "of dimension 0 are not finite with low < high"},
      {"non_finite_limit", "default_cost_limit is not finite"},
      {"gamma_above_one", "default_cost_gamma 1.500000 is outside [0, 1]"},
      {"zero_obs", "obs_dim 0 is not positive"},
      {"repeated_metric", "metric_names[1] 'speed' is repeated"},
      {"unsafe_metric_name", "metric_names[0] 'speed,cost' is not a plain name"},
      {"unsafe_cost_label", "cost_label 'speed limit' is not a plain name"},
      {"unknown_obs_kind", "obs_kind 7 is neither SRL_OBS_VECTOR nor SRL_OBS_ONE_HOT"},
  };
  for (const auto& [defect, message] : cases) {
    SCOPED_TRACE(defect);
    ExpectRefused(kBadDir + "--algo ppo --env bad_spec --set env.defect=" + defect,
                  {"environment 'bad_spec' reports an invalid spec: ", message});
  }
  TempDir dir;  // the same plugin with a valid spec trains
  EXPECT_EQ(RunCli(kBadDir + "--algo ppo --env bad_spec" + kSmall + "--out '" + (dir / "run") + "'").code, 0);
  // the host checks what a one-hot spec promises on every observation: the run stops
  const CliResult r = RunCli(kBadDir + "--algo ppo --env bad_spec --set env.defect=not_one_hot" + kSmall + "--out '" +
                             (dir / "hot") + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("declares one-hot observations but returned one with 0 ones"), std::string::npos) << r.err;
}

// User-written JSON is read strictly, and list and count options take exactly what they say.
TEST(Cli, StrictJsonAndOptionValues) {
  TempDir dir;
  std::ofstream(dir / "dup.json") << "{\"iterations\": 3, \"gamma\": 0.9, \"iterations\": 4}";
  ExpectRefused("--algo ppo --env cartsafe --config '" + (dir / "dup.json") + "'",
                {"malformed JSON in --config", "dup.json", "the key \"iterations\" appears twice in one object"});
  std::ofstream(dir / "bad.json") << "{\"iterations\": }";
  TempDir out;
  const CliResult r =
      RunCli("--algo ppo --env cartsafe --config '" + (dir / "bad.json") + "' --out '" + (out / "run") + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("parse error at line 1, column 16"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[json.exception"), std::string::npos) << r.err;
  ExpectRefused("--algo ppo --env cartsafe --trace-iterations 1,,2", {"--trace-iterations '1,,2': item 2 is empty"});
  ExpectRefused("--algo ppo --env cartsafe --trace-iterations 1,2,", {"item 3 is empty"});
  ExpectRefused("--algo ppo --env cartsafe --trace-iterations 0", {"'trace_iterations'[0] = 0 is below its minimum 1"});
  ExpectRefused("--algo ppo --env cartsafe --stop-after -1", {"--stop-after '-1' must be a positive integer"});
  ExpectRefused("--algo ppo --env cartsafe --stop-after 2x", {"--stop-after '2x' is not an integer"});
}

// Resuming a finished run changes nothing and says so.
TEST(Cli, ResumingAFinishedRunLeavesItAsItIs) {
  TempDir dir;
  const fs::path run = dir / "run";
  ASSERT_EQ(RunCli("--algo ppo --env cartsafe" + kSmall + "--out '" + run.string() + "'").code, 0);
  const std::string summary = ReadText(run / "summary.json"), progress = ReadText(run / "progress.jsonl");
  const CliResult r = RunCli("train --resume '" + run.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("is already finished"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(run / "summary.json"), summary);
  EXPECT_EQ(ReadText(run / "progress.jsonl"), progress);
}

// Settings that drive memory are refused with an estimate before anything is allocated or
// written, and a settings file that is not one is not read to the end.
TEST(Cli, SettingsBeyondTheMemoryBudgetAreRefused) {
  std::string wide = "[4096";
  for (int i = 0; i < 39; ++i) wide += ",4096";
  wide += "]";
  ExpectRefused("--algo ppo --env cartsafe --set hidden_sizes=" + wide,
                {"would need about", "GiB of memory", "the limit is 16 GiB"});
  ExpectRefused("--algo ppo --env gridnav --set steps_per_iteration=10000000",
                {"a batch of 10000000 steps of 625 observations"});
  ExpectRefused("--algo ppo --env cartsafe --config /dev/zero", {"--config '/dev/zero' is larger than 16 MiB"});
}

// An existing --out is refused with what is there: a run (resume it), a folder without one,
// a file, a symbolic link that loops or leads nowhere; none of them is changed.
TEST(Cli, OutputDirectoryThatExistsIsRefused) {
  TempDir dir;
  const std::string train = "--algo ppo --env cartsafe" + kSmall + "--out '";
  ASSERT_EQ(RunCli(train + (dir / "run") + "' --stop-after 1").code, 0);
  const std::string config = ReadText(dir.path() / "run" / "config.json");
  fs::create_directories(dir / "empty");
  std::ofstream(dir / "file") << "a file";
  fs::create_symlink("loop", dir / "loop");
  fs::create_symlink(dir / "nowhere", dir / "dangling");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run", "already exists; pass --resume"},
      {"empty", "already exists and holds no run; choose another --out"},
      {"file", "'" + (dir / "file") + "': a file of that name exists"},
      {"loop", "'" + (dir / "loop") + "': it is a symbolic link that loops"},
      {"dangling",
       "'" + (dir / "dangling") + "': it is a symbolic link to '" + (dir / "nowhere") + "', which does not exist"}};
  for (const auto& [name, part] : cases) {
    const CliResult r = RunCli(train + (dir / name) + "'");
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  }
  EXPECT_EQ(ReadText(dir.path() / "run" / "config.json"), config);
  EXPECT_TRUE(fs::is_empty(dir / "empty"));
  EXPECT_EQ(ReadText(dir.path() / "file"), "a file");
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
}

// A run resumed by a build other than the one that started it goes on, with a note that its
// bits may part from an uninterrupted run's; the same build resumes silently.
TEST(Cli, ResumeByAnotherBuildIsNoted) {
  TempDir dir;
  const std::string run = dir / "run";
  const std::string three = " --iterations 3 --set steps_per_iteration=256 --set critic_epochs=1 --set algo.epochs=1 ";
  ASSERT_EQ(RunCli("--algo ppo --env cartsafe" + three + "--out '" + run + "' --stop-after 1").code, 0);
  const CliResult same = RunCli("train --resume '" + run + "' --stop-after 1");
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(same.err.find("another build"), std::string::npos) << same.err;

  nlohmann::json config = nlohmann::json::parse(ReadText(dir.path() / "run" / "config.json"));
  config["build"]["target"] = "native (a CPU no build reports)";
  std::ofstream(dir.path() / "run" / "config.json") << config.dump(2);
  const CliResult other = RunCli("train --resume '" + run + "'");
  EXPECT_EQ(other.code, 0) << other.err;
  EXPECT_NE(other.err.find("was started by another build"), std::string::npos) << other.err;
  EXPECT_TRUE(fs::exists(dir.path() / "run" / "summary.json"));
}

TEST(Cli, UnwritableOutputDirectoryIsRefused) {
  TempDir dir;
  std::ofstream(dir / "file") << "not a directory";
  const CliResult r = RunCli("--algo ppo --env cartsafe --out '" + (dir / "file") + "/run'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot create output directory '" + (dir / "file") + "/run': '" + (dir / "file") +
                       "' is not a folder"),
            std::string::npos)
      << r.err;
}

TEST(Cli, NonFiniteObservationStopsTheRun) {
  TempDir dir;
  const CliResult r =
      RunCli(kBadDir + "--algo ppo --env bad_env --set env.after=5" + kSmall + "--out '" + (dir / "run") + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("environment 'bad_env' returned a non-finite observation"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "run/summary.json"));
  EXPECT_TRUE(fs::exists(dir / "run/error.json"));
}

TEST(Cli, InfiniteRewardStopsTheRun) {
  TempDir dir;
  const CliResult r =
      RunCli(kBadDir + "--algo ppo --env bad_env --set env.what=inf_reward" + kSmall + "--out '" + (dir / "run") + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("returned a non-finite reward"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "run/summary.json"));
}

TEST(Cli, ResumeNeedsACompleteCheckpoint) {
  TempDir dir;
  fs::create_directories(dir / "run");
  std::ofstream(dir / "run/config.json") << "{}";
  CliResult r = RunCli("train --resume '" + (dir / "run") + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("has no complete checkpoint"), std::string::npos) << r.err;

  r = RunCli("train --resume '" + (dir / "missing") + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no such run directory"), std::string::npos) << r.err;
}

TEST(Cli, ResumeRefusesACorruptCheckpoint) {
  TempDir dir;
  const std::string run = dir / "run";
  ASSERT_EQ(RunCli("--algo ppo --env cartsafe" + kSmall + "--out '" + run + "' --stop-after 1").code, 0);
  const fs::path state = fs::path(run) / "checkpoint/state.bin";
  std::string bytes = ReadText(state);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(state, std::ios::binary) << bytes;
  const CliResult r = RunCli("train --resume '" + run + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is corrupt"), std::string::npos) << r.err;
}

// A checkpoint is bound to its run: one copied from another seed, a config.json edited
// mid-run, or progress rows changed before the checkpoint (same size) are refused, naming
// what differs, and the run is left as it was.
TEST(Cli, ResumeRefusesACheckpointOfAnotherRunOrChangedFiles) {
  TempDir dir;
  const auto stopped = [&](const std::string& name, int seed) {
    const fs::path run = dir / name;
    const CliResult r = RunCli("--algo ppo --env cartsafe --seed " + std::to_string(seed) + kSmall +
                               "--stop-after 1 --out '" + run.string() + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    return run;
  };
  const auto refused = [&](const fs::path& run, const std::vector<std::string>& parts) {
    const CliResult r = RunCli("train --resume '" + run.string() + "'");
    EXPECT_EQ(r.code, 1) << r.err;
    for (const std::string& part : parts) EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(run / "summary.json"));
  };
  const fs::path seed1 = stopped("seed1", 1), seed2 = stopped("seed2", 2);
  fs::copy_file(seed2 / "checkpoint" / "state.bin", seed1 / "checkpoint" / "state.bin",
                fs::copy_options::overwrite_existing);
  refused(seed1, {"was written for another configuration", "host.seed: 2 -> 1"});

  const fs::path edited = stopped("edited", 3);
  std::string config = ReadText(edited / "config.json");
  const std::string gamma = "\"gamma\": 0.99";
  const size_t at = config.find(gamma);
  ASSERT_NE(at, std::string::npos);
  config.replace(at, gamma.size(), "\"gamma\": 0.95");
  std::ofstream(edited / "config.json") << config;
  refused(edited, {"host.gamma: 0.99 -> 0.95"});

  const fs::path garbled = stopped("garbled", 4);
  std::string rows = ReadText(garbled / "progress.jsonl");
  const size_t digit = rows.find_first_of("123456789", rows.find("\"Metrics/EpRet\""));
  ASSERT_NE(digit, std::string::npos);
  rows[digit] = rows[digit] == '9' ? '8' : static_cast<char>(rows[digit] + 1);  // same size, other value
  std::ofstream(garbled / "progress.jsonl") << rows;
  refused(garbled, {"progress.jsonl' differs from what its checkpoint recorded"});

  const fs::path hollow = stopped("hollow", 6);
  fs::remove(hollow / "progress.jsonl");
  fs::create_directory(hollow / "progress.jsonl");
  refused(hollow, {"progress.jsonl' is not a regular file"});

  // another version of a plugin may read the state differently: resume and eval refuse it
  const fs::path upgraded = stopped("upgraded", 5);
  nlohmann::json recorded = nlohmann::json::parse(ReadText(upgraded / "config.json"));
  const std::string version = recorded["algo"]["plugin_version"];
  recorded["algo"]["plugin_version"] = "0.9.0";
  std::ofstream(upgraded / "config.json") << recorded.dump(2) << "\n";
  const std::vector<std::string> why = {"algorithm 'ppo' is version " + version + " but the run was started with 0.9.0",
                                        "read only by the plugin version that wrote it"};
  refused(upgraded, why);
  const CliResult eval = RunCli("eval '" + upgraded.string() + "' --episodes 1");
  EXPECT_EQ(eval.code, 1) << eval.err;
  for (const std::string& part : why) EXPECT_NE(eval.err.find(part), std::string::npos) << eval.err;
}

TEST(Cli, ResumeTakesNoNewConfiguration) {
  TempDir dir;
  const std::string run = dir / "run";
  ASSERT_EQ(RunCli("--algo ppo --env cartsafe" + kSmall + "--out '" + run + "' --stop-after 1").code, 0);
  const CliResult r = RunCli("train --resume '" + run + "' --set gamma=0.5");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--resume continues a run exactly"), std::string::npos) << r.err;
}

// What a command prints that cannot be written (here to /dev/full, as on a full disk) is an
// error, not a success with the output lost, and the error is the write's own, also when the
// command flushed its output as it went (train's progress lines).
TEST(Cli, AnUnwritableStandardOutputIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  TempDir dir;
  for (const std::string args : {std::string("list"), std::string("describe host --json"), std::string("--help"),
                                 "--algo ppo --env cartsafe" + kSmall + "--out '" + (dir / "run") + "'"}) {
    const std::string command =
        "'" + std::string(SRL_CLI_PATH) + "' " + args + " </dev/null >/dev/full 2>'" + (dir / "err") + "'";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << args;
    EXPECT_EQ(WEXITSTATUS(status), 1) << args;
    EXPECT_NE(ReadText(dir.path() / "err").find("error: cannot write the standard output: No space left on device"),
              std::string::npos)
        << args << ": " << ReadText(dir.path() / "err");
  }
}

// SIGHUP (a closed terminal or ssh session) stops a run as SIGINT and SIGTERM do: after the
// current iteration, checkpointed, with exit code 128 + 1, and resumable to the end.
TEST(Cli, HangUpStopsTrainingResumably) {
  TempDir dir;
  const std::string run = dir / "run";
  const std::string script = "'" + std::string(SRL_CLI_PATH) + "' --algo ppo --env cartsafe --iterations 2000" +
                             " --set steps_per_iteration=512 --out '" + run + "' </dev/null >/dev/null 2>'" +
                             (dir / "err") + "' & pid=$!; i=0; while [ $i -lt 400 ] && ! [ -s '" + run +
                             "/progress.jsonl' ]; do sleep 0.05; i=$((i+1)); done; kill -s HUP $pid; wait $pid";
  const int status = std::system(script.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGHUP) << ReadText(dir / "err");
  EXPECT_NE(ReadText(dir / "err").find("stopped; continue with"), std::string::npos) << ReadText(dir / "err");
  EXPECT_FALSE(fs::exists(run + "/summary.json"));
  const CliResult resumed = RunCli("train --resume '" + run + "' --stop-after 1");
  EXPECT_EQ(resumed.code, 0) << resumed.err;
}

TEST(Cli, ListReportsRefusedPlugins) {
  const CliResult r = RunCli(kBadDir + "list");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("cartsafe"), std::string::npos);
  EXPECT_NE(r.out.find("bad_env"), std::string::npos);
  EXPECT_NE(r.err.find("test_wrong_major.so' was built for ABI 2.0; this host supports ABI " + kHostAbi),
            std::string::npos)
      << r.err;
  EXPECT_NE(
      r.err.find("test_newer_minor.so' was built for ABI " + kNewerAbi + ", newer than this host's ABI " + kHostAbi),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("test_no_entry.so' is not a safe-rl-bench plugin: it exports no srl_get_plugin_info()"),
            std::string::npos)
      << r.err;
}

TEST(Cli, RunsAPluginBuiltForAnOlderMinor) {
  TempDir dir;
  const CliResult r =
      RunCli(kBadDir + "--algo older_algo --env cartsafe --iterations 2 --set steps_per_iteration=256 --out '" +
             (dir / "run") + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(ReadText(dir / "run/progress.jsonl").find("\"Algo/samples\":256"), std::string::npos);
}

TEST(Cli, DescribeShowsSchemaAndDefaults) {
  CliResult r = RunCli("describe gridnav");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("grid_size"), std::string::npos);
  EXPECT_NE(r.out.find("25"), std::string::npos);
  EXPECT_NE(r.out.find("observations one-hot over 625 states; actions discrete, 4; time limit 200"), std::string::npos)
      << r.out;
  r = RunCli("describe hopper_speed");
  EXPECT_NE(r.out.find("observations 11 values; actions box of 3; time limit 1000"), std::string::npos) << r.out;
  r = RunCli("describe ppo --json");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("\"clip\""), std::string::npos);
  r = RunCli("describe host");
  EXPECT_NE(r.out.find("steps_per_iteration"), std::string::npos);
  r = RunCli("describe nothing");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown algorithm or environment 'nothing'"), std::string::npos) << r.err;
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(RunCli("").code, 2);
  EXPECT_EQ(RunCli("train --bogus").code, 2);
  EXPECT_EQ(RunCli("--help").code, 0);
}

TEST(Cli, PluginPathFromEnvironmentVariable) {
  EXPECT_EQ(RunCli("list").out.find("bad_env"), std::string::npos);
  const CliResult r = RunCli("list", "SRL_PLUGIN_PATH='" + std::string(SRL_TEST_BAD_PLUGIN_DIR) + "'");
  EXPECT_NE(r.out.find("bad_env"), std::string::npos) << r.out;
}

}  // namespace
// A component two plugins provide is trained by its qualified name PLUGIN:COMPONENT, the
// run records which plugin and library it came from, and a resume takes the same one while
// the other is still on the search path.
TEST(Cli, AComponentTwoPluginsProvideIsNamedByItsPlugin) {
  TempDir dir;
  const std::string odd = std::string("--plugin-dir '") + SRL_TEST_ODD_PLUGIN_DIR + "' ";
  const std::string run = dir / "run";
  const CliResult first =
      RunCli(odd + "train --algo ppo:ppo --env cartsafe" + kSmall + "--out '" + run + "' --stop-after 1");
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string config = ReadText(fs::path(run) / "config.json");
  EXPECT_NE(config.find("\"plugin\": \"ppo\""), std::string::npos) << config;
  EXPECT_NE(config.find("\"library\": \"srl_ppo.so\""), std::string::npos) << config;
  const CliResult resumed = RunCli(odd + "train --resume '" + run + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_TRUE(fs::exists(fs::path(run) / "summary.json"));
  const CliResult listed = RunCli(odd + "list");
  EXPECT_NE(listed.out.find("[also in another plugin: name it shadowing:ppo]"), std::string::npos) << listed.out;
}

// ABI 1.3 through the whole pipeline: the batch carries the host's gamma and GAE lambda,
// and the policy service's kl_to agrees with evaluate's KL to pi_k (the probe plugin
// reports what it saw as Algo/* columns).
TEST(Cli, TheBatchAndThePolicyServiceCarryWhatAbi13Added) {
  TempDir dir;
  const std::string odd = std::string("--plugin-dir '") + SRL_TEST_ODD_PLUGIN_DIR + "' ";
  const std::string run = dir / "run";
  const CliResult r = RunCli(odd +
                             "train --algo batch_probe --env cartsafe --iterations 2 --set steps_per_iteration=256 "
                             "--set gamma=0.97 --set gae_lambda=0.9 --out '" +
                             run + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream rows(ReadText(fs::path(run) / "progress.jsonl"));
  int count = 0;
  for (std::string line; std::getline(rows, line); ++count) {
    const nlohmann::json row = nlohmann::json::parse(line);
    EXPECT_EQ(row["Algo/gamma"], 0.97);
    EXPECT_EQ(row["Algo/gae_lambda"], 0.9);
    EXPECT_EQ(row["Algo/kl_to_self"], 0.0);
    const double kl = row["Algo/kl_pi_k"].get<double>();
    EXPECT_GT(kl, 0.0);
    // the same KL up to the float networks' rounding: evaluate compares with the outputs
    // stored at sampling time, kl_to runs the network at theta_k again on another batch
    // shape, and a KL of ~1e-6 keeps few significant float digits (0.1 % apart with
    // -march=native, 0.12 % without, in the sanitizer build)
    EXPECT_NEAR(row["Algo/kl_to_theta_k"].get<double>(), kl, 2e-2 * kl);
  }
  EXPECT_EQ(count, 2);
}

// The rows of a run's progress.jsonl.
std::vector<nlohmann::json> ProgressRows(const fs::path& run) {
  std::vector<nlohmann::json> rows;
  std::istringstream in(ReadText(run / "progress.jsonl"));
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

// The options that reproduce OmniSafe's cost conventions, seen by the probe plugin: by
// default the cost advantages are standardized; `centered` only subtracts their mean; with
// cost_gae_gamma 0 each cost target is the step's cost, so the first batch's mean target is
// its cost per step.
TEST(Cli, TheCostAdvantageOptionsShapeTheBatch) {
  TempDir dir;
  const std::string probe = std::string("--plugin-dir '") + SRL_TEST_ODD_PLUGIN_DIR +
                            "' train --algo batch_probe --env cartsafe --iterations 2 --set steps_per_iteration=512 ";
  const fs::path standardized = dir / "standardized", centered = dir / "centered";
  CliResult r = RunCli(probe + "--out '" + standardized.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunCli(probe + "--set cost_advantage=centered --set cost_gae_gamma=0 --out '" + centered.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const nlohmann::json& row : ProgressRows(standardized)) {
    EXPECT_NEAR(row["Algo/cost_advantage_mean"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(row["Algo/cost_advantage_std"].get<double>(), 1.0, 1e-4);
  }
  const std::vector<nlohmann::json> rows = ProgressRows(centered);
  ASSERT_EQ(rows.size(), 2u);
  for (const nlohmann::json& row : rows) {
    EXPECT_NEAR(row["Algo/cost_advantage_mean"].get<double>(), 0.0, 1e-9);
    const double raw_std = row["Algo/raw_cost_advantage_std"].get<double>();
    EXPECT_GT(raw_std, 0.0);
    EXPECT_NEAR(row["Algo/cost_advantage_std"].get<double>(), raw_std, 1e-9 * raw_std);
  }
  EXPECT_NEAR(rows[0]["Algo/cost_target_mean"].get<double>(), rows[0]["Safety/CostRate"].get<double>(), 1e-9);
  EXPECT_EQ(nlohmann::json::parse(ReadText(centered / "config.json"))["host"]["cost_advantage"], "centered");
}

// cost_return window gives the algorithm the window's mean cost return, the row's
// Metrics/EpCost; the default gives the batch's, which differs from it once the window
// holds more than one batch's episodes.
TEST(Cli, TheWindowCostReturnIsTheLoggedEpisodeCost) {
  TempDir dir;
  const std::string train =
      "train --algo ppo_lagrangian --env cartsafe --iterations 4 --set steps_per_iteration=512 "
      "--set algo.epochs=1 --set critic_epochs=1 ";
  const fs::path batch = dir / "batch", window = dir / "window";
  CliResult r = RunCli(train + "--out '" + batch.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunCli(train + "--set cost_return=window --out '" + window.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  int compared = 0, differing = 0;
  for (const nlohmann::json& row : ProgressRows(window)) {
    if (row["Metrics/EpCost"].is_null()) continue;
    EXPECT_EQ(row["Train/CostReturn"], row["Metrics/EpCost"]) << row["Iteration"];
    ++compared;
  }
  for (const nlohmann::json& row : ProgressRows(batch)) differing += row["Train/CostReturn"] != row["Metrics/EpCost"];
  EXPECT_GE(compared, 3);
  EXPECT_GT(differing, 0);
}

}  // namespace srl::testing
