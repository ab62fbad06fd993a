// Reading a JSON document from outside (a --config file, a grid or tune spec, a --set value,
// a run file, a plugin's schema) strictly: syntax errors, duplicate keys, NUL bytes and
// nesting beyond a limit are refused with a message that names the document and the place,
// without the JSON library's internal error codes.
#ifndef SRL_HOST_JSON_FILE_H_
#define SRL_HOST_JSON_FILE_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace srl::host {

// The deepest nesting of arrays and objects a document may have. Every legitimate file nests
// a few levels; a deeper one would overflow the stack of the JSON library's recursive
// dump(), comparison and copy.
inline constexpr int kMaxJsonDepth = 64;

// The offset of the first byte of `text` that is not well-formed UTF-8 (a stray
// continuation byte, a truncated or overlong sequence, a surrogate, beyond U+10FFFF);
// nullopt when there is none.
std::optional<size_t> InvalidUtf8Offset(std::string_view text);

// Parses `text` into `doc` (nlohmann::json or ordered_json): the one parse of every JSON
// text the host takes from outside. Refuses a NUL byte (the parser would silently end the
// text there), nesting deeper than kMaxJsonDepth and a key repeated in one object. Returns ""
// or what is wrong, without the JSON library's error codes; where `syntax` is given, it is
// set to whether the problem is that the text is not JSON at all (rather than a refused one).
template <typename Json>
std::string StrictJsonProblem(std::string_view text, Json& doc, bool* syntax = nullptr);

// Parses `text`; `what` names the document in errors ("grid spec 'g.json'"). Throws Error.
template <typename Json = nlohmann::json>
Json ParseJsonStrictly(std::string_view text, const std::string& what);

// `value` as a message quotes it: Abbreviated (error.h) text of its JSON, never throwing for
// a string that is not UTF-8.
std::string AbbreviatedJson(const nlohmann::json& value);

// A JSON library error as a message for people: without its "[json.exception...]" tag.
std::string JsonErrorText(const nlohmann::json::exception& e);

// The largest settings file read (a --config, a spec, a run's config.json).
inline constexpr size_t kMaxJsonFileBytes = size_t{16} << 20;

// Reads and parses the file at `path` (at most kMaxJsonFileBytes; a pipe such as
// `--config <(...)` is read too); `kind` ("grid spec", "--config") and the path name it in
// errors. Throws Error.
nlohmann::json ReadJsonFileStrictly(const std::filesystem::path& path, const std::string& kind);

}  // namespace srl::host

#endif  // SRL_HOST_JSON_FILE_H_
