#include "progress_log.h"

#include "error.h"

namespace srl::host {
namespace {

void CutTo(const std::filesystem::path& path, uint64_t size) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    if (size == 0) return;
    throw Error("'" + path.string() + "' is missing; the run directory is incomplete");
  }
  if (std::filesystem::file_size(path) < size) {
    throw Error("'" + path.string() + "' is shorter than its checkpoint records");
  }
  std::filesystem::resize_file(path, size, ec);
  if (ec) throw Error("cannot truncate '" + path.string() + "': " + ec.message());
}

std::string CsvField(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

ProgressLog::ProgressLog(const std::filesystem::path& run_dir, uint64_t jsonl_size, uint64_t csv_size,
                         std::vector<std::string> columns)
    : jsonl_path_(run_dir / "progress.jsonl"),
      csv_path_(run_dir / "progress.csv"),
      jsonl_size_(jsonl_size),
      csv_size_(csv_size),
      columns_(std::move(columns)) {
  CutTo(jsonl_path_, jsonl_size);
  CutTo(csv_path_, csv_size);
  jsonl_.open(jsonl_path_, std::ios::app | std::ios::binary);
  csv_.open(csv_path_, std::ios::app | std::ios::binary);
  if (!jsonl_ || !csv_) throw Error("cannot open the progress files in '" + run_dir.string() + "'");
}

void ProgressLog::Write(std::ofstream& out, const std::string& text, uint64_t& size,
                        const std::filesystem::path& path) {
  out << text;
  out.flush();
  if (!out) throw Error("cannot write '" + path.string() + "'");
  size += text.size();
}

void ProgressLog::Append(const nlohmann::ordered_json& row) {
  Write(jsonl_, row.dump() + "\n", jsonl_size_, jsonl_path_);
  std::string line;
  if (columns_.empty()) {
    for (const auto& [key, value] : row.items()) {
      columns_.push_back(key);
      line += (line.empty() ? "" : ",") + key;
    }
    line += "\n";
  }
  std::string values;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) values += ",";
    if (row.contains(columns_[i])) values += CsvField(row[columns_[i]]);
  }
  Write(csv_, line + values + "\n", csv_size_, csv_path_);
}

}  // namespace srl::host
