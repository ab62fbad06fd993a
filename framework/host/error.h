// The host's user-facing failure: a message that names the problem, shown as is; and how a
// message quotes what a user or a file gave (a value, a key, a name): short and printable.
#ifndef SRL_HOST_ERROR_H_
#define SRL_HOST_ERROR_H_

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace srl::host {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// `text` with every byte outside printable ASCII shown as \xNN, so that a message quoting a
// corrupt file stays valid UTF-8 in a JSON document and writes no control character.
inline std::string Printable(std::string_view text) {
  std::string out;
  for (const unsigned char c : text) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

// The most bytes of a quoted text a message shows.
inline constexpr size_t kQuotedBytes = 100;

// `text` as a message quotes it: Printable, and beyond kQuotedBytes its first ones and its
// size ("aaaa... (8388608 bytes)"), so that an 8 MB value never makes an 8 MB message.
inline std::string Abbreviated(std::string_view text) {
  if (text.size() <= kQuotedBytes) return Printable(text);
  return Printable(text.substr(0, kQuotedBytes)) + "... (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace srl::host

#endif  // SRL_HOST_ERROR_H_
