// Runs the safe-rl-bench binary for tests and captures its exit code and output, and
// reads run directories back with the wall-clock fields removed.
#ifndef SRL_TESTS_HOST_CLI_RUNNER_H_
#define SRL_TESTS_HOST_CLI_RUNNER_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace srl::testing {

struct CliResult {
  int code;
  std::string out;
  std::string err;
};

// Runs `safe-rl-bench <args>` through the shell with no standard input; `env` is
// prepended to the command (e.g. "SRL_PLUGIN_PATH=/x").
CliResult RunCli(const std::string& args, const std::string& env = "");

// A fresh directory under the system temp folder, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

std::string ReadText(const std::filesystem::path& path);

// Every regular file under `dir` (by path) and its bytes.
std::map<std::string, std::string> Snapshot(const std::filesystem::path& dir);

// progress.jsonl rows, each re-serialized without its "Time/..." keys.
std::vector<std::string> ProgressWithoutTime(const std::filesystem::path& run_dir);
// progress.csv lines with the "Time/..." columns removed.
std::vector<std::string> CsvWithoutTime(const std::filesystem::path& run_dir);

}  // namespace srl::testing

#endif  // SRL_TESTS_HOST_CLI_RUNNER_H_
