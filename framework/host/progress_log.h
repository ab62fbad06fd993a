// progress.jsonl and progress.csv: one row per iteration, appended and flushed, with the
// CSV columns fixed by the first row. Sizes are reported so a resume can cut both files
// back to the last checkpoint.
#ifndef SRL_HOST_PROGRESS_LOG_H_
#define SRL_HOST_PROGRESS_LOG_H_

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace srl::host {

class ProgressLog {
 public:
  // Opens (creating) both files in `run_dir`; when resuming, first cuts them to the sizes
  // recorded in the checkpoint and restores the CSV columns.
  ProgressLog(const std::filesystem::path& run_dir, uint64_t jsonl_size, uint64_t csv_size,
              std::vector<std::string> columns);

  // Appends one row to both files and flushes them.
  void Append(const nlohmann::ordered_json& row);

  uint64_t jsonl_size() const { return jsonl_size_; }
  uint64_t csv_size() const { return csv_size_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void Write(std::ofstream& out, const std::string& text, uint64_t& size, const std::filesystem::path& path);

  std::filesystem::path jsonl_path_, csv_path_;
  std::ofstream jsonl_, csv_;
  uint64_t jsonl_size_, csv_size_;
  std::vector<std::string> columns_;
};

}  // namespace srl::host

#endif  // SRL_HOST_PROGRESS_LOG_H_
