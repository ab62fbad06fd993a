// The bad-input sweep: every command line of data/bad_inputs.txt (unknown names, malformed
// files, settings out of range or of the wrong type, unwritable or occupied folders,
// corrupt run directories, defective plugins, bad grid, tune and leaderboard inputs) must
// be refused with a one-message error naming the problem and exit status 1 or 2: no
// crash, no raw library exception, no output folder left behind, and no change to the
// finished run it is pointed at.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSmall =
    "--algo ppo --env cartsafe --iterations 3 --set steps_per_iteration=256 --set critic_epochs=1 "
    "--set algo.epochs=1 ";

void Write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The run folders and files of the "hostile file contents" lines: nesting, NUL bytes and
// sizes beyond what the host reads, run files that are no regular files, tampered headers.
void MakeHostileFixtures(const fs::path& tmp) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string tune_head =
      R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "out": "t", )"
      R"("parameters": {"algo.lambda": {"min": 1, "max": 2, "init": 1.5}}, )";
  const auto seeds = [](int n) {
    std::string list;
    for (int i = 0; i < n; ++i) list += (i ? "," : "") + std::to_string(i);
    return "[" + list + "]";
  };
  const std::map<std::string, std::string> files = {
      {"deep.json", "{\"gamma\": " + deep + "}"},
      {"g_deep.json", R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [0], )"
                      R"("out": "g", "set": {"gamma": )" +
                          deep + "}}"},
      {"t_deep.json", tune_head + R"("seeds": [0], "set": {"gamma": )" + deep + "}}"},
      {"nul.json", std::string("{\"gamma\": 0.9}\0{\"gamma\": 2}", 27)},
      {"bigstring.json", "{\"truncation\": \"" + std::string(8 << 20, 'a') + "\"}"},
      {"ctrlkey.json", R"({"gam\u001bma": 0.9})"},
      {"longkey.json", "{\"" + std::string(1 << 20, 'k') + "\": 1}"},
      {"hugeint.json", R"({"iterations": 123456789012345678901234567890})"},
      {"overflow.json", R"({"iterations": 1e999})"},
      {"negzero.json", R"({"iterations": -0.0})"},
      {"g_many.json", R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "out": "g", )"
                      R"("seeds": )" +
                          seeds(200001) + "}"},
      {"t_manyseeds.json", tune_head + R"("seeds": )" + seeds(5001) + "}"},
      {"g_emptyout.json", R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [0], )"
                          R"("out": ""})"},
  };
  for (const auto& [name, text] : files) Write(tmp / name, text);
  for (const auto& [dir, text] :
       {std::pair{"gs_corrupt", std::string(R"({"format": "safe-rl-bench grid status 1", "ru)")},
        std::pair{"gs_state", std::string(R"({"format": "safe-rl-bench grid status 1", "runs": )"
                                          R"([{"run": "a", "dir": "a", "state": "exploded"}]})")},
        std::pair{"gs_format", std::string(R"({"format": "safe-rl-bench grid status 9", "runs": []})")}}) {
    fs::create_directories(tmp / dir);
    Write(tmp / dir / "grid-status.json", text);
  }
  for (const char* run : {"c_deep", "c_fifo", "c_zero", "c_cfgfifo", "c_nul", "c_fmt", "c_magic", "c_bigsize"}) {
    fs::copy(tmp / "stopped", tmp / run, fs::copy_options::recursive);
  }
  const std::string config = ReadText(tmp / "stopped/config.json");
  Write(tmp / "c_deep/config.json", Replace(config, "\"gamma\": 0.99", "\"gamma\": " + deep));
  Write(tmp / "c_nul/config.json", config + std::string(1, '\0') + "{}");
  Write(tmp / "c_fmt/config.json", Replace(config, "safe-rl-bench run 1", "safe-rl-bench run 9"));
  fs::remove(tmp / "c_fifo/checkpoint/state.bin");
  ASSERT_EQ(::mkfifo((tmp / "c_fifo/checkpoint/state.bin").c_str(), 0644), 0);
  fs::remove(tmp / "c_zero/checkpoint/state.bin");
  fs::create_symlink("/dev/zero", tmp / "c_zero/checkpoint/state.bin");
  fs::remove(tmp / "c_cfgfifo/config.json");
  ASSERT_EQ(::mkfifo((tmp / "c_cfgfifo/config.json").c_str(), 0644), 0);
  ASSERT_EQ(::mkfifo((tmp / "fifo.json").c_str(), 0644), 0);  // a settings file nobody writes to
  Write(tmp / "c_magic/checkpoint/state.bin", "SRLCKPT\x01" + std::string(24, 'a'));
  // the length field after the magic, far beyond the file
  std::string state = ReadText(tmp / "stopped/checkpoint/state.bin");
  state[15] = '\x40';
  Write(tmp / "c_bigsize/checkpoint/state.bin", state);
}

// The run folders and files the sweep's lines point at.
void MakeFixtures(const fs::path& tmp) {
  const std::string q = "'" + tmp.string() + "/";
  ASSERT_EQ(RunCli("train " + kSmall + "--out " + q + "finished'").code, 0);
  ASSERT_EQ(RunCli("train " + kSmall + "--stop-after 1 --out " + q + "stopped'").code, 0);
  ASSERT_EQ(RunCli("train " + kSmall + "--seed 1 --stop-after 1 --out " + q + "other-seed'").code, 0);
  for (const char* corrupt :
       {"c_trunc", "c_garbage", "c_gamma", "c_progress", "c_otherseed", "c_noconfig", "c_badconfig", "c_nockpt"}) {
    fs::copy(tmp / "stopped", tmp / corrupt, fs::copy_options::recursive);
  }
  const std::string state = ReadText(tmp / "stopped/checkpoint/state.bin");
  Write(tmp / "c_trunc/checkpoint/state.bin", state.substr(0, state.size() / 2));
  Write(tmp / "c_garbage/checkpoint/state.bin", std::string(state.size(), '\x5a'));
  fs::copy_file(tmp / "other-seed/checkpoint/state.bin", tmp / "c_otherseed/checkpoint/state.bin",
                fs::copy_options::overwrite_existing);
  const std::string config = ReadText(tmp / "stopped/config.json");
  Write(tmp / "c_gamma/config.json", Replace(config, "\"gamma\": 0.99", "\"gamma\": 0.9"));
  ASSERT_NE(ReadText(tmp / "c_gamma/config.json"), config);
  std::string progress = ReadText(tmp / "stopped/progress.jsonl");
  progress[progress.size() / 2] = progress[progress.size() / 2] == '1' ? '2' : '1';
  Write(tmp / "c_progress/progress.jsonl", progress);
  fs::remove(tmp / "c_noconfig/config.json");
  Write(tmp / "c_badconfig/config.json", config.substr(0, config.size() / 2));
  fs::remove_all(tmp / "c_nockpt/checkpoint");
  fs::create_directories(tmp / "emptydir");
  fs::create_directories(tmp / "adir");
  Write(tmp / "afile", "not a folder\n");

  const std::map<std::string, std::string> files = {
      {"malformed.json", R"({"gamma": )"},
      {"array.json", "[1, 2]"},
      {"dup.json", R"({"gamma": 0.9, "gamma": 0.8})"},
      {"unknown.json", R"({"gama": 0.9})"},
      {"wrongtype.json", R"({"gamma": "high"})"},
      {"badalgo.json", R"({"algo": {"clip": 5}})"},
      {"badenv.json", R"({"env": {"time_limit": 0}})"},
      {"notutf8.json", "{\"algo\": {\"x\xff\": 1}}"},
      {"trailing.json", R"({"gamma": 0.9} x)"},
      {"empty.json", ""},
      {"big.json", "{\"gamma\": 0.9" + std::string(17 << 20, ' ') + "}"},
      {"g_longalgo.json", R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": [")" +
                              std::string(100000, 'q') + R"("], "seeds": [0], "out": "g"})"},
      {"g_ok.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [0], "out": "g-ok"})"},
      {"g_noalgos.json", R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "seeds": [0], "out": "g"})"},
      {"g_unknown.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [0], "out": "g", "colour": 1})"},
      {"g_badset.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [0], "out": "g", "set": {"gamma": 2}})"},
      {"g_unknownalgo.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppoo"], "seeds": [0], "out": "g"})"},
      {"g_emptyseeds.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [], "out": "g"})"},
      {"g_badseed.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [-1], "out": "g"})"},
      {"g_dupaxis.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe", "cartsafe"], "algos": ["ppo"], "seeds": [0], "out": "g"})"},
      {"g_badenv.json", R"({"format": "safe-rl-bench grid 1", "envs": ["hopper_speed"], "algos": ["ppo"], "seeds": [0],
                            "out": "g-badenv", "set": {"env.model_file": "/nonexistent.xml"}})"},
      {"g_badout.json",
       R"({"format": "safe-rl-bench grid 1", "envs": ["cartsafe"], "algos": ["ppo"], "seeds": [0], "set": {"iterations": 1},
                            "out": "/proc/srl-grid"})"},
      {"t_wide.json",
       R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "seeds": [0], "out": "t",
                         "parameters": {"algo.lambda": {"min": 1, "max": 1e200, "init": 2}}})"},
      {"t_inverted.json",
       R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "seeds": [0], "out": "t",
                             "parameters": {"algo.lambda": {"min": 3, "max": 1, "init": 2}}})"},
      {"t_unknown.json",
       R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "seeds": [0], "out": "t",
                            "parameters": {"gama": {"min": 0.9, "max": 0.99, "init": 0.95}}})"},
      {"t_noalgo.json", R"({"format": "safe-rl-bench tune 1", "env": "cartsafe", "seeds": [0], "out": "t",
                           "parameters": {"gamma": {"min": 0.9, "max": 0.99, "init": 0.95}}})"},
      {"t_string.json",
       R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "seeds": [0], "out": "t",
                           "parameters": {"truncation": {"min": 0, "max": 1, "init": 0.5}}})"},
      {"t_manyevals.json", R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "seeds": [0],
                               "out": "t", "max_evaluations": 4294967297,
                               "parameters": {"algo.lambda": {"min": 1, "max": 2, "init": 1.5}}})"},
      {"t_init.json",
       R"({"format": "safe-rl-bench tune 1", "algo": "focops", "env": "cartsafe", "seeds": [0], "out": "t",
                         "parameters": {"algo.lambda": {"min": 1, "max": 2, "init": 5}}})"},
  };
  for (const auto& [name, text] : files) Write(tmp / name, text);
  MakeHostileFixtures(tmp);
}

struct BadInput {
  int line;
  std::string args, fragment;
};

std::vector<BadInput> ReadBadInputs() {
  std::vector<BadInput> inputs;
  std::istringstream in(ReadText(SRL_TEST_DATA_DIR "/bad_inputs.txt"));
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const size_t arrow = line.rfind(" => ");
    if (line.empty() || line[0] == '#') continue;
    EXPECT_NE(arrow, std::string::npos) << "line " << number << " has no ' => '";
    if (arrow != std::string::npos) inputs.push_back({number, line.substr(0, arrow), line.substr(arrow + 4)});
  }
  return inputs;
}

TEST(BadInput, EveryOneIsRefusedWithAMessageNamingTheProblem) {
  TempDir dir;
  const fs::path tmp = dir.path();
  MakeFixtures(tmp);
  const auto finished = Snapshot(tmp / "finished"), stopped = Snapshot(tmp / "stopped");
  const std::vector<BadInput> inputs = ReadBadInputs();
  int refused = 0;
  for (const BadInput& input : inputs) {
    const fs::path out = tmp / ("out-" + std::to_string(input.line));
    std::string args = Replace(input.args, "{bad}", std::string("--plugin-dir '") + SRL_TEST_BAD_PLUGIN_DIR + "'");
    args = Replace(args, "{odd}", std::string("--plugin-dir '") + SRL_TEST_ODD_PLUGIN_DIR + "'");
    args = Replace(Replace(args, "{out}", "'" + out.string() + "'"), "{tmp}", tmp.string());
    args = Replace(Replace(args, "{finished}", (tmp / "finished").string()), "{stopped}", (tmp / "stopped").string());
    SCOPED_TRACE("bad_inputs.txt:" + std::to_string(input.line) + ": " + args);
    // grids and tunes resolve a relative "out" against the working folder: keep it in tmp
    const CliResult r = RunCli(args, "cd '" + tmp.string() + "' &&");
    const bool clean = (r.code == 1 || r.code == 2) && r.err.find(input.fragment) != std::string::npos &&
                       r.err.size() < 4096 && r.err.find("terminate called") == std::string::npos &&
                       r.err.find("json.exception") == std::string::npos && r.err.find("what()") == std::string::npos &&
                       r.err.find("Sanitizer") == std::string::npos && !fs::exists(out);
    EXPECT_TRUE(clean) << "exit " << r.code << ", stderr:\n"
                       << r.err << (fs::exists(out) ? "\nleft " + out.string() : "");
    refused += clean;
  }
  EXPECT_EQ(Snapshot(tmp / "finished"), finished) << "a refused command changed the finished run";
  EXPECT_EQ(Snapshot(tmp / "stopped"), stopped) << "a refused command changed the stopped run";
  std::printf("%d of %zu bad inputs refused cleanly\n", refused, inputs.size());
  EXPECT_GE(inputs.size(), 200u);
}

}  // namespace
}  // namespace srl::testing
