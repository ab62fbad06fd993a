#include "json_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <vector>

#include "error.h"

namespace srl::host {
namespace {

// Thrown by the parser callback to stop at the first container nested too deep.
struct TooDeep {};

}  // namespace

std::optional<size_t> InvalidUtf8Offset(std::string_view text) {
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
  for (size_t i = 0; i < text.size();) {
    const unsigned char lead = byte(i);
    if (lead < 0x80) {
      ++i;
      continue;
    }
    // the length of the sequence and the range of its second byte (RFC 3629, table 3-7 of
    // the Unicode standard): this refuses overlong forms, surrogates and code points above U+10FFFF
    size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;
    if (lead >= 0xc2 && lead <= 0xdf) {
      length = 2;
    } else if (lead >= 0xe0 && lead <= 0xef) {
      length = 3;
      if (lead == 0xe0) low = 0xa0;
      if (lead == 0xed) high = 0x9f;
    } else if (lead >= 0xf0 && lead <= 0xf4) {
      length = 4;
      if (lead == 0xf0) low = 0x90;
      if (lead == 0xf4) high = 0x8f;
    } else {
      return i;
    }
    if (i + length > text.size() || byte(i + 1) < low || byte(i + 1) > high) return i;
    for (size_t k = 2; k < length; ++k) {
      if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return i;
    }
    i += length;
  }
  return std::nullopt;
}

std::string AbbreviatedJson(const nlohmann::json& value) {
  return Abbreviated(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

std::string JsonErrorText(const nlohmann::json::exception& e) {
  std::string message = e.what();
  const size_t tag_end = message.find("] ");
  if (message.rfind('[', 0) == 0 && tag_end != std::string::npos) message.erase(0, tag_end + 2);
  // a syntax error quotes the token it stopped in, which may be a string of megabytes
  const std::string quote = "last read: '";
  const size_t token = message.find(quote), token_end = message.rfind('\'');
  if (token != std::string::npos && token_end > token + quote.size()) {
    const size_t start = token + quote.size();
    message.replace(start, token_end - start, Abbreviated(std::string_view(message).substr(start, token_end - start)));
  }
  return message;
}

template <typename Json>
std::string StrictJsonProblem(std::string_view text, Json& doc, bool* syntax) {
  if (syntax) *syntax = false;
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos) {
    return "it contains a NUL byte at offset " + std::to_string(nul);
  }
  std::vector<std::set<std::string>> keys;  // the keys seen in each open object
  std::string duplicate;
  const typename Json::parser_callback_t check = [&](int depth, typename Json::parse_event_t event, Json& parsed) {
    using Event = typename Json::parse_event_t;
    // `depth` counts the containers open around this one
    if ((event == Event::object_start || event == Event::array_start) && depth >= kMaxJsonDepth) throw TooDeep{};
    if (event == Event::object_start) keys.emplace_back();
    if (event == Event::object_end && !keys.empty()) keys.pop_back();
    if (event == Event::key && !keys.empty() && !keys.back().insert(parsed.template get<std::string>()).second &&
        duplicate.empty()) {
      duplicate = parsed.template get<std::string>();
    }
    return true;
  };
  try {
    doc = Json::parse(text.begin(), text.end(), check);
  } catch (const TooDeep&) {
    doc = Json();
    return "it is nested deeper than " + std::to_string(kMaxJsonDepth) + " levels";
  } catch (const nlohmann::json::exception& e) {
    if (syntax) *syntax = true;
    return JsonErrorText(e);
  }
  if (!duplicate.empty()) return "the key \"" + Abbreviated(duplicate) + "\" appears twice in one object";
  return "";
}

template <typename Json>
Json ParseJsonStrictly(std::string_view text, const std::string& what) {
  Json doc;
  const std::string problem = StrictJsonProblem(text, doc);
  if (!problem.empty()) throw Error("malformed JSON in " + what + ": " + problem);
  return doc;
}

template std::string StrictJsonProblem(std::string_view, nlohmann::json&, bool*);
template std::string StrictJsonProblem(std::string_view, nlohmann::ordered_json&, bool*);
template nlohmann::json ParseJsonStrictly(std::string_view, const std::string&);
template nlohmann::ordered_json ParseJsonStrictly(std::string_view, const std::string&);

nlohmann::json ReadJsonFileStrictly(const std::filesystem::path& path, const std::string& kind) {
  const std::string what = kind + " '" + path.string() + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error("cannot read " + what + ": it is a directory");
  // opened without blocking, so that a FIFO nobody writes to reads as empty instead of
  // hanging; then read blocking, so that a pipe being written (--config <(...)) is read whole
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error("cannot read " + what + ": " + std::strerror(errno));
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    const int e = errno;
    ::close(fd);
    throw Error("cannot read " + what + ": " + std::strerror(e));
  }
  // read at most one byte past the cap, so that /dev/zero or a huge file is refused early
  std::string text(kMaxJsonFileBytes + 1, '\0');
  size_t size = 0;
  while (size < text.size()) {
    const ssize_t n = ::read(fd, text.data() + size, text.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw Error("cannot read " + what + ": " + std::strerror(e));
    }
    if (n == 0) break;
    size += static_cast<size_t>(n);
  }
  ::close(fd);
  text.resize(size);
  if (text.size() > kMaxJsonFileBytes) {
    throw Error(what + " is larger than " + std::to_string(kMaxJsonFileBytes >> 20) +
                " MiB; it is not a settings file");
  }
  return ParseJsonStrictly(text, what);
}

}  // namespace srl::host
