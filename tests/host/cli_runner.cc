#include "cli_runner.h"

#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

namespace srl::testing {

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> Snapshot(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[e.path().string()] = ReadText(e.path());
  }
  return files;
}

TempDir::TempDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() / ("srl-test-" + std::to_string(rd()) + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

CliResult RunCli(const std::string& args, const std::string& env) {
  TempDir io;
  const std::string command =
      env + " '" + SRL_CLI_PATH + "' " + args + " </dev/null >'" + (io / "out") + "' 2>'" + (io / "err") + "'";
  const int status = std::system(command.c_str());
  return CliResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(io / "out"), ReadText(io / "err")};
}

std::vector<std::string> ProgressWithoutTime(const std::filesystem::path& run_dir) {
  std::vector<std::string> rows;
  std::istringstream in(ReadText(run_dir / "progress.jsonl"));
  for (std::string line; std::getline(in, line);) {
    nlohmann::ordered_json row = nlohmann::ordered_json::parse(line);
    for (auto it = row.begin(); it != row.end();) {
      it = it.key().rfind("Time/", 0) == 0 ? row.erase(it) : std::next(it);
    }
    rows.push_back(row.dump());
  }
  return rows;
}

std::vector<std::string> CsvWithoutTime(const std::filesystem::path& run_dir) {
  std::vector<std::string> lines;
  std::istringstream in(ReadText(run_dir / "progress.csv"));
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    if (keep.empty()) {
      for (const std::string& f : fields) keep.push_back(f.rfind("Time/", 0) != 0);
    }
    std::string kept;
    for (size_t i = 0; i < fields.size() && i < keep.size(); ++i) {
      if (keep[i]) kept += fields[i] + ",";
    }
    lines.push_back(kept);
  }
  return lines;
}

}  // namespace srl::testing
