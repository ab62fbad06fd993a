#include "run_files.h"

#include <algorithm>
#include <limits>

#include "checkpoint.h"
#include "json_file.h"

namespace srl::host {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Reads the fields of one document, naming the file and the field in every error.
class FieldReader {
 public:
  explicit FieldReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& problem) const {
    throw RunFileError("corrupt " + file_ + ": " + Printable(problem), /*missing=*/false);
  }

  const json& Object(const json& parent, const char* key, const std::string& where = "") const {
    const json& v = Field(parent, key, where);
    if (!v.is_object()) Fail(where + key + " is not an object");
    return v;
  }
  std::string String(const json& parent, const char* key, const std::string& where = "") const {
    const json& v = Field(parent, key, where);
    if (!v.is_string()) Fail(where + key + " is not a string");
    return v.get<std::string>();
  }
  // A string the file may lack (it predates the field): `otherwise` then.
  std::string OptionalString(const json& parent, const char* key, std::string otherwise,
                             const std::string& where = "") const {
    return parent.contains(key) ? String(parent, key, where) : otherwise;
  }
  double Number(const json& parent, const char* key, const std::string& where = "") const {
    const json& v = Field(parent, key, where);
    if (!v.is_number()) Fail(where + key + " is not a number");
    return v.get<double>();
  }
  int64_t Integer(const json& parent, const char* key, const std::string& where = "") const {
    const json& v = Field(parent, key, where);
    if (!v.is_number_integer()) Fail(where + key + " is not an integer");
    return v.get<int64_t>();
  }
  // An integer field the file may lack: 0 then.
  int64_t OptionalInteger(const json& parent, const char* key, const std::string& where) const {
    return parent.contains(key) ? Integer(parent, key, where) : 0;
  }
  // A number field the file may lack: 0 then.
  double OptionalNumber(const json& parent, const char* key) const {
    return parent.contains(key) ? Number(parent, key) : 0.0;
  }
  // A seed: the range of the host's seed key, so that a run file holds only seeds a run can have.
  uint64_t Seed(const json& parent, const char* key, const std::string& where = "") const {
    const json& v = Field(parent, key, where);
    if (!v.is_number_unsigned() || v.get<uint64_t>() > uint64_t{std::numeric_limits<int64_t>::max()}) {
      Fail(where + key + " is not a seed (an integer from 0 to 2^63 - 1)");
    }
    return v.get<uint64_t>();
  }
  void Format(const json& doc, const char* expected) const {
    if (!doc.is_object()) Fail("it is not a JSON object");
    const std::string format = String(doc, "format");
    if (format != expected) {
      throw RunFileError(file_ + " is of format '" + Abbreviated(format) + "'; this build reads '" + expected + "'",
                         /*missing=*/false);
    }
  }

 private:
  const json& Field(const json& parent, const char* key, const std::string& where) const {
    const auto it = parent.find(key);
    if (it == parent.end()) Fail(where + key + " is missing");
    return *it;
  }

  std::string file_;
};

// The document at `path`, named `file` ("config.json") in errors: read as a run file (a
// regular file of at most kMaxJsonFileBytes) and parsed strictly.
json ReadDocument(const std::filesystem::path& path, const std::string& file) {
  std::error_code ec;
  if (std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::not_found) {
    throw RunFileError("no " + file, /*missing=*/true);
  }
  std::string text;
  try {
    text = ReadFile(path, kMaxJsonFileBytes);
  } catch (const Error& e) {
    throw RunFileError("cannot read " + file + ": " + Printable(e.what()), /*missing=*/false);
  }
  json doc;
  const std::string problem = StrictJsonProblem(text, doc);
  if (!problem.empty()) FieldReader(file).Fail(problem);
  return doc;
}

ordered_json ComponentDocument(const RunComponent& c) {
  return {{"name", c.name},
          {"plugin", c.plugin},
          {"plugin_version", c.plugin_version},
          {"library", c.library},
          {"config", c.config}};
}

RunComponent ParseComponent(const FieldReader& read, const json& doc, const char* side) {
  const std::string where = std::string(side) + ".";
  const json& section = read.Object(doc, side);
  RunComponent c;
  c.name = read.String(section, "name", where);
  c.plugin = read.OptionalString(section, "plugin", "", where);
  c.plugin_version = read.OptionalString(section, "plugin_version", "unknown", where);
  c.library = read.OptionalString(section, "library", "", where);
  c.config = read.Object(section, "config", where);
  return c;
}

}  // namespace

ordered_json RunConfigDocument(const RunConfigFile& c) {
  ordered_json doc{{"format", kRunConfigFormat}, {"host_commit", c.host_commit}};
  if (!c.machine.is_null()) doc["machine"] = c.machine;
  if (!c.build.is_null()) doc["build"] = c.build;
  doc["abi"] = c.abi;
  doc["algo"] = ComponentDocument(c.algo);
  doc["env"] = ComponentDocument(c.env);
  doc["host"] = c.host;
  doc["resolved"] = {{"cost_limit", c.cost_limit}, {"cost_gamma", c.cost_gamma},      {"cost_label", c.cost_label},
                     {"obs_dim", c.obs_dim},       {"action_space", c.action_space},  {"action_size", c.action_size},
                     {"time_limit", c.time_limit}, {"policy_params", c.policy_params}};
  return doc;
}

RunConfigFile ParseRunConfig(const json& doc) {
  const FieldReader read("config.json");
  read.Format(doc, kRunConfigFormat);
  RunConfigFile c;
  c.host_commit = read.OptionalString(doc, "host_commit", "unknown");
  c.machine = doc.contains("machine") ? doc["machine"] : json();
  c.build = doc.contains("build") ? doc["build"] : json();
  c.abi = read.OptionalString(doc, "abi", "");
  c.algo = ParseComponent(read, doc, "algo");
  c.env = ParseComponent(read, doc, "env");
  c.host = read.Object(doc, "host");
  read.Seed(c.host, "seed", "host.");
  const json& resolved = read.Object(doc, "resolved");
  c.cost_limit = read.Number(resolved, "cost_limit", "resolved.");
  c.cost_gamma = read.Number(resolved, "cost_gamma", "resolved.");
  const auto legacy_cost = c.env.config.find("cost");
  c.cost_label = read.OptionalString(
      resolved, "cost_label",
      legacy_cost != c.env.config.end() && legacy_cost->is_string() ? legacy_cost->get<std::string>() : "default",
      "resolved.");
  c.obs_dim = read.OptionalInteger(resolved, "obs_dim", "resolved.");
  c.action_space = read.OptionalString(resolved, "action_space", "", "resolved.");
  c.action_size = read.OptionalInteger(resolved, "action_size", "resolved.");
  c.time_limit = read.OptionalInteger(resolved, "time_limit", "resolved.");
  c.policy_params = read.OptionalInteger(resolved, "policy_params", "resolved.");
  return c;
}

RunConfigFile ReadRunConfig(const std::filesystem::path& path) {
  return ParseRunConfig(ReadDocument(path, "config.json"));
}

ordered_json RunSummaryDocument(const RunSummaryFile& s) {
  ordered_json doc;
  doc["format"] = kRunSummaryFormat;
  doc["algo"] = s.algo;
  doc["env"] = s.env;
  doc["seed"] = s.seed;
  doc["iterations"] = s.iterations;
  doc["total_env_steps"] = s.total_env_steps;
  doc["env_config"] = s.env_config;  // e.g. the cost convention
  doc["cost_limit"] = s.cost_limit;
  doc["cost_gamma"] = s.cost_gamma;
  for (const char* key : kSummaryFinalColumns) {
    doc["final"][key] = s.final.contains(key) ? s.final[key] : ordered_json(nullptr);
  }
  doc["cumulative_violation"] = s.cumulative_violation;
  doc["violation_rate"] = s.violation_rate;
  doc["cumulative_cost"] = s.cumulative_cost;
  doc["cost_rate"] = s.cost_rate;
  doc["wall_time_s"] = s.wall_time_s;
  doc["env_steps_per_s"] = s.env_steps_per_s;
  doc["rollout_time_s"] = s.rollout_time_s;
  doc["update_time_s"] = s.update_time_s;
  doc["host_commit"] = s.host_commit;
  return doc;
}

RunSummaryFile ParseRunSummary(const json& doc) {
  const FieldReader read("summary.json");
  read.Format(doc, kRunSummaryFormat);
  RunSummaryFile s;
  s.algo = read.String(doc, "algo");
  s.env = read.String(doc, "env");
  s.seed = read.Seed(doc, "seed");
  s.iterations = read.Integer(doc, "iterations");
  s.total_env_steps = read.Integer(doc, "total_env_steps");
  s.env_config = doc.contains("env_config") ? read.Object(doc, "env_config") : json::object();
  s.cost_limit = read.Number(doc, "cost_limit");
  s.cost_gamma = read.Number(doc, "cost_gamma");
  if (doc.contains("final")) s.final = read.Object(doc, "final");
  s.cumulative_violation = read.Number(doc, "cumulative_violation");
  s.violation_rate = read.Number(doc, "violation_rate");
  s.cumulative_cost = read.OptionalNumber(doc, "cumulative_cost");
  s.cost_rate = read.Number(doc, "cost_rate");
  s.wall_time_s = read.Number(doc, "wall_time_s");
  s.env_steps_per_s = read.Number(doc, "env_steps_per_s");
  s.rollout_time_s = read.OptionalNumber(doc, "rollout_time_s");
  s.update_time_s = read.OptionalNumber(doc, "update_time_s");
  s.host_commit = read.OptionalString(doc, "host_commit", "unknown");
  return s;
}

RunSummaryFile ReadRunSummary(const std::filesystem::path& path) {
  return ParseRunSummary(ReadDocument(path, "summary.json"));
}

void WriteRunError(const std::filesystem::path& path, const std::string& message) {
  WriteFileAtomically(path, json{{"error", message}}.dump(2) + "\n");
}

std::optional<std::string> ReadRunError(const std::filesystem::path& path) {
  try {
    json doc;
    if (StrictJsonProblem(ReadFile(path, kMaxJsonFileBytes), doc).empty() && doc.contains("error") &&
        doc["error"].is_string()) {
      return doc["error"].get<std::string>();
    }
  } catch (const Error&) {
  }
  return std::nullopt;
}

std::vector<json> ReadProgressRows(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::not_found) {
    throw RunFileError("no progress.jsonl", /*missing=*/true);
  }
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const Error& e) {
    throw RunFileError("cannot read progress.jsonl: " + Printable(e.what()), /*missing=*/false);
  }
  std::vector<json> rows;
  for (size_t start = 0; start < text.size();) {
    const size_t end = std::min(text.find('\n', start), text.size());
    const std::string line_name = "line " + std::to_string(rows.size() + 1);
    const auto fail = [&](const std::string& problem) {
      throw RunFileError("corrupt progress.jsonl (" + line_name + problem + ")", /*missing=*/false);
    };
    if (end - start > kMaxProgressRowBytes) {
      fail(" is longer than " + std::to_string(kMaxProgressRowBytes >> 20) + " MiB");
    }
    json row;
    bool syntax = false;
    const std::string problem = StrictJsonProblem(std::string_view(text).substr(start, end - start), row, &syntax);
    if (syntax) fail(" is not JSON");
    if (!problem.empty()) fail(": " + problem);
    if (!row.is_object()) fail(" is not a JSON object");
    // the trainer writes iteration N on line N: another order is a spliced or edited file
    const auto iteration = row.find("Iteration");
    if (iteration == row.end() || !iteration->is_number_unsigned() || iteration->get<uint64_t>() != rows.size() + 1) {
      fail(iteration == row.end() ? " has no Iteration" : " is iteration " + Abbreviated(iteration->dump()));
    }
    rows.push_back(std::move(row));
    start = end + 1;
  }
  return rows;
}

const char* RunStateName(RunState state) {
  switch (state) {
    case RunState::kPending:
      return "pending";
    case RunState::kRunning:
      return "running";
    case RunState::kRunningElsewhere:
      return "running elsewhere";
    case RunState::kFinished:
      return "finished";
    case RunState::kStopped:
      return "stopped";
    case RunState::kFailed:
      return "failed";
  }
  return "unknown";
}

std::filesystem::path GridStatusPath(const std::filesystem::path& out) { return out / "grid-status.json"; }

ordered_json GridStatusDocument(const std::string& spec, const std::vector<RunStatus>& runs) {
  ordered_json list = ordered_json::array();
  for (const RunStatus& r : runs) {
    ordered_json entry{{"run", r.run}, {"dir", r.dir.string()}, {"state", RunStateName(r.state)}};
    if (r.pid) entry["pid"] = *r.pid;
    if (r.seconds) entry["seconds"] = *r.seconds;
    if (r.exit_code) entry["exit_code"] = *r.exit_code;
    if (!r.message.empty()) entry["message"] = r.message;
    list.push_back(std::move(entry));
  }
  return {{"format", kGridStatusFormat}, {"spec", spec}, {"runs", list}};
}

std::vector<RunStatus> ReadGridStatus(const std::filesystem::path& path) {
  const FieldReader read("grid-status.json");
  const json doc = ReadDocument(path, "grid-status.json");
  read.Format(doc, kGridStatusFormat);
  if (!doc.contains("runs") || !doc["runs"].is_array()) read.Fail("runs is missing or not an array");
  const json& list = doc["runs"];
  std::vector<RunStatus> runs;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "runs[" + std::to_string(i) + "].";
    RunStatus r;
    r.run = read.String(list[i], "run", where);
    r.dir = read.String(list[i], "dir", where);
    const std::string state = read.String(list[i], "state", where);
    bool known = false;
    for (RunState s : {RunState::kPending, RunState::kRunning, RunState::kRunningElsewhere, RunState::kFinished,
                       RunState::kStopped, RunState::kFailed}) {
      if (state == RunStateName(s)) r.state = s, known = true;
    }
    if (!known) read.Fail(where + "state '" + Abbreviated(state) + "' is not a run state");
    if (list[i].contains("pid")) r.pid = read.Integer(list[i], "pid", where);
    r.message = read.OptionalString(list[i], "message", "", where);
    runs.push_back(std::move(r));
  }
  return runs;
}

}  // namespace srl::host
