// Reading a JSON document a user wrote (a --config file, a grid or tune spec) strictly:
// syntax errors and duplicate keys are refused with a message that names the file and the
// place, without the JSON library's internal error codes.
#ifndef SRL_HOST_JSON_FILE_H_
#define SRL_HOST_JSON_FILE_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace srl::host {

// Parses `text` into `doc`; returns "" or what is wrong with it (a syntax error and its
// place, or a key repeated in one object), without the JSON library's error codes.
std::string StrictJsonProblem(const std::string& text, nlohmann::json& doc);

// Parses `text`; `what` names the document in errors ("grid spec 'g.json'"). Throws Error.
nlohmann::json ParseJsonStrictly(const std::string& text, const std::string& what);

// A JSON library error as a message for people: without its "[json.exception...]" tag.
std::string JsonErrorText(const nlohmann::json::exception& e);

// The largest settings file read (a --config, a spec, a run's config.json).
inline constexpr size_t kMaxJsonFileBytes = size_t{16} << 20;

// Reads and parses the file at `path` (at most kMaxJsonFileBytes); `kind` ("grid spec", "--config") and the path name
// it in errors. Throws Error.
nlohmann::json ReadJsonFileStrictly(const std::filesystem::path& path, const std::string& kind);

}  // namespace srl::host

#endif  // SRL_HOST_JSON_FILE_H_
