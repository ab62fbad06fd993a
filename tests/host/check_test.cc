// `safe-rl-bench check`: every bundled plugin passes every check, and each deliberately
// broken plugin fails the check for what it breaks (and only that where it is the one defect).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace srl::testing {
namespace {

namespace fs = std::filesystem;

// The FAIL lines of a check's output.
std::vector<std::string> Failures(const std::string& out) {
  std::vector<std::string> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("FAIL", 0) == 0) lines.push_back(line);
  }
  return lines;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// The plugins the build bundles, one test each (so that they run side by side, and a pass
// can leave one out).
const char* const kBundled[] = {"srl_classic",      "srl_cpo",
                                "srl_crpo",         "srl_cup",
                                "srl_focops",       "srl_mujoco",
                                "srl_navigation",   "srl_pcpo",
                                "srl_penalty",      "srl_pid_lagrangian",
                                "srl_ppo",          "srl_ppo_lagrangian",
                                "srl_rcpo",         "srl_trpo_lagrangian",
                                "srl_unconstrained"};

TEST(Check, TheBundledPluginsAreTheOnesChecked) {
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(SRL_TEST_PLUGIN_DIR)) {
    if (entry.path().extension() == ".so") found.insert(entry.path().stem().string());
  }
  EXPECT_EQ(found, std::set<std::string>(std::begin(kBundled), std::end(kBundled)));
}

class BundledPlugin : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledPlugin, PassesEveryCheck) {
  const std::string library = std::string(SRL_TEST_PLUGIN_DIR) + "/" + GetParam() + ".so";
  const CliResult r = RunCli("check '" + library + "'");
  EXPECT_EQ(r.code, 0) << library << "\n" << r.out << r.err;
  EXPECT_TRUE(Failures(r.out).empty()) << Joined(Failures(r.out));
  EXPECT_NE(r.out.find(": 0 checks failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS  descriptor"), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Check, BundledPlugin, ::testing::ValuesIn(kBundled),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

// The broken plugin `file` (in the bad-plugin folder) fails exactly the checks that contain
// one of `expected`.
void ExpectFailures(const std::string& file, const std::string& sets, const std::vector<std::string>& expected) {
  const CliResult r = RunCli("check '" + std::string(SRL_TEST_BAD_PLUGIN_DIR) + "/" + file + "'" + sets);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const std::vector<std::string> failures = Failures(r.out);
  EXPECT_EQ(failures.size(), expected.size()) << Joined(failures);
  for (const std::string& what : expected) {
    bool found = false;
    for (const std::string& f : failures) found = found || f.find(what) != std::string::npos;
    EXPECT_TRUE(found) << "no failure of '" << what << "' in\n" << Joined(failures);
  }
}

TEST(Check, BrokenPluginsFailTheCheckTheyBreak) {
  ExpectFailures("test_unseeded_env.so", "",
                 {"reset is seeded and restores the whole state",
                  "two instances with one seed and one action sequence step identically"});
  ExpectFailures("test_forgetful_algo.so", "",
                 {"continues identically after SaveState and LoadState (Gaussian policy)",
                  "continues identically after SaveState and LoadState (categorical policy)"});
  ExpectFailures("test_older_minor.so", "", {"a corrupt state is refused: it was loaded"});
  ExpectFailures("test_wrong_major.so", "", {"descriptor: loads"});
  // non-finite from the fourth step on: every check that steps it that far
  ExpectFailures("test_bad_env.so", " --set after=3 --set what=nan_obs",
                 {"reset is seeded", "random steps give finite outputs", "step identically", "never both set",
                  "a step after the episode ended"});
}

TEST(Check, RefusesAFileThatIsNoPluginAndABadSetting) {
  const CliResult missing = RunCli("check /nonexistent/plugin.so");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("FAIL  descriptor"), std::string::npos) << missing.out;
  EXPECT_NE(missing.out.find("cannot load plugin '/nonexistent/plugin.so': no such file"), std::string::npos)
      << missing.out;
  // a bare file name is the file in the working folder, not a search of the system's libraries
  TempDir dir;
  std::ofstream(dir / "fake.so") << "\x7f"
                                    "ELF";
  const CliResult fake = RunCli("check fake.so", "cd '" + dir.path().string() + "' &&");
  EXPECT_EQ(fake.code, 1);
  EXPECT_NE(fake.out.find("cannot load plugin 'fake.so': "), std::string::npos) << fake.out;
  EXPECT_EQ(fake.out.find("No such file"), std::string::npos) << fake.out;
  const CliResult system = RunCli("check libm.so.6", "cd '" + dir.path().string() + "' &&");
  EXPECT_NE(system.out.find("cannot load plugin 'libm.so.6': no such file"), std::string::npos) << system.out;
  const CliResult bad = RunCli("check '" + std::string(SRL_TEST_PLUGIN_DIR) + "/srl_ppo.so' --set nothing=1");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("FAIL  algorithm 'ppo': its schema parses and its defaults are valid"), std::string::npos)
      << bad.out;
}

}  // namespace
}  // namespace srl::testing
