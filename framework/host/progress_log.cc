#include "progress_log.h"

#include "error.h"
#include "run_directory.h"

namespace srl::host {
namespace {

// Cuts `path` to `size` bytes and checks that they hash to `hash`.
void CutTo(const std::filesystem::path& path, uint64_t size, uint64_t hash) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    if (size == 0) return;
    throw Error("'" + path.string() + "' is missing; the run directory is incomplete");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error("'" + path.string() + "' is not a regular file; the run directory is damaged");
  }
  if (std::filesystem::file_size(path, ec) < size || ec) {
    throw Error("'" + path.string() + "' is shorter than its checkpoint records");
  }
  std::filesystem::resize_file(path, size, ec);
  if (ec) throw Error("cannot truncate '" + path.string() + "': " + ec.message());
  std::ifstream in(path, std::ios::binary);
  std::string chunk(1 << 16, '\0');
  uint64_t h = kFnv1a64Start;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    h = Fnv1a64(std::string_view(chunk.data(), static_cast<size_t>(in.gcount())), h);
  }
  if (h != hash) {
    throw Error("'" + path.string() +
                "' differs from what its checkpoint recorded (rows before the checkpoint "
                "were changed); the run cannot be continued exactly");
  }
}

std::string CsvField(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

ProgressLog::ProgressLog(const std::filesystem::path& run_dir, ProgressState from)
    : jsonl_path_(RunPaths{run_dir}.progress()), csv_path_(RunPaths{run_dir}.progress_csv()), state_(std::move(from)) {
  CutTo(jsonl_path_, state_.jsonl_size, state_.jsonl_hash);
  CutTo(csv_path_, state_.csv_size, state_.csv_hash);
  jsonl_.open(jsonl_path_, std::ios::app | std::ios::binary);
  csv_.open(csv_path_, std::ios::app | std::ios::binary);
  if (!jsonl_ || !csv_) throw Error("cannot open the progress files in '" + run_dir.string() + "'");
}

void ProgressLog::Write(std::ofstream& out, const std::string& text, uint64_t& size, uint64_t& hash,
                        const std::filesystem::path& path) {
  out << text;
  out.flush();
  if (!out) throw Error("cannot write '" + path.string() + "'");
  size += text.size();
  hash = Fnv1a64(text, hash);
}

void ProgressLog::Append(const nlohmann::ordered_json& row) {
  Write(jsonl_, row.dump() + "\n", state_.jsonl_size, state_.jsonl_hash, jsonl_path_);
  std::string line;
  std::vector<std::string>& columns = state_.columns;
  if (columns.empty()) {
    for (const auto& [key, value] : row.items()) {
      columns.push_back(key);
      line += (line.empty() ? "" : ",") + key;
    }
    line += "\n";
  }
  std::string values;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) values += ",";
    if (row.contains(columns[i])) values += CsvField(row[columns[i]]);
  }
  Write(csv_, line + values + "\n", state_.csv_size, state_.csv_hash, csv_path_);
}

void ProgressLog::Sync() const {
  SyncFile(jsonl_path_);
  SyncFile(csv_path_);
}

}  // namespace srl::host
