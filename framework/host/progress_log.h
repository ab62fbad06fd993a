// progress.jsonl and progress.csv: one row per iteration, appended and flushed, with the
// CSV columns fixed by the first row. Sizes and hashes are reported so a resume can cut both
// files back to the last checkpoint and check that nothing before it changed; Sync makes the
// rows durable before a checkpoint records them.
#ifndef SRL_HOST_PROGRESS_LOG_H_
#define SRL_HOST_PROGRESS_LOG_H_

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srl/sdk/hash.h"

namespace srl::host {

// What a checkpoint records of the progress files: their sizes and FNV-1a hashes at that
// point, and the CSV columns (fixed by the first row).
struct ProgressState {
  uint64_t jsonl_size = 0, csv_size = 0;
  uint64_t jsonl_hash = kFnv1a64Start, csv_hash = kFnv1a64Start;
  std::vector<std::string> columns;
};

class ProgressLog {
 public:
  // Opens (creating) both files in `run_dir`. When resuming (`from` not empty), first cuts
  // them to the recorded sizes and checks that what remains hashes as recorded: rows
  // changed since the checkpoint are refused, not built upon.
  ProgressLog(const std::filesystem::path& run_dir, ProgressState from);

  // Appends one row to both files and flushes them.
  void Append(const nlohmann::ordered_json& row);

  // fdatasyncs both files, so that after a power loss they are at least as long as a
  // checkpoint written afterwards records; throws Error naming the file.
  void Sync() const;

  const ProgressState& state() const { return state_; }

 private:
  void Write(std::ofstream& out, const std::string& text, uint64_t& size, uint64_t& hash,
             const std::filesystem::path& path);

  std::filesystem::path jsonl_path_, csv_path_;
  std::ofstream jsonl_, csv_;
  ProgressState state_;
};

}  // namespace srl::host

#endif  // SRL_HOST_PROGRESS_LOG_H_
