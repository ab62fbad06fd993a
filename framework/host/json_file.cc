#include "json_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <vector>

#include "error.h"

namespace srl::host {
std::string JsonErrorText(const nlohmann::json::exception& e) {
  const std::string message = e.what();
  const size_t end = message.find("] ");
  return message.rfind('[', 0) == 0 && end != std::string::npos ? message.substr(end + 2) : message;
}

std::string StrictJsonProblem(const std::string& text, nlohmann::json& doc) {
  std::vector<std::set<std::string>> keys;  // the keys seen in each open object
  std::string duplicate;
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed) {
    if (event == nlohmann::json::parse_event_t::object_start) keys.emplace_back();
    if (event == nlohmann::json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == nlohmann::json::parse_event_t::key && !keys.empty() &&
        !keys.back().insert(parsed.get<std::string>()).second && duplicate.empty()) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  try {
    doc = nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::exception& e) {
    return JsonErrorText(e);
  }
  if (!duplicate.empty()) return "the key \"" + duplicate + "\" appears twice in one object";
  return "";
}

nlohmann::json ParseJsonStrictly(const std::string& text, const std::string& what) {
  nlohmann::json doc;
  const std::string problem = StrictJsonProblem(text, doc);
  if (!problem.empty()) throw Error("malformed JSON in " + what + ": " + problem);
  return doc;
}

nlohmann::json ReadJsonFileStrictly(const std::filesystem::path& path, const std::string& kind) {
  const std::string what = kind + " '" + path.string() + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error("cannot read " + what + ": it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + what + ": " + std::strerror(errno));
  // read at most one byte past the cap, so that /dev/zero or a huge file is refused early
  std::string text(kMaxJsonFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxJsonFileBytes) {
    throw Error(what + " is larger than " + std::to_string(kMaxJsonFileBytes >> 20) +
                " MiB; it is not a settings file");
  }
  return ParseJsonStrictly(text, what);
}

}  // namespace srl::host
