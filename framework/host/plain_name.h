// The rule for names a plugin gives the host (its own, its components', its metrics'):
// they become folder names of run directories and column names of progress files.
#ifndef SRL_HOST_PLAIN_NAME_H_
#define SRL_HOST_PLAIN_NAME_H_

#include <string_view>

namespace srl::host {

// What IsPlainName demands, worded to follow the name in a message.
inline constexpr const char* kPlainNameRule =
    "is not a plain name (1 to 64 letters, digits, '_', '-' or '.', not starting with '.')";

// True for 1 to 64 ASCII letters, digits, '_', '-' and '.', the first not a '.'.
inline bool IsPlainName(std::string_view name) {
  if (name.empty() || name.size() > 64 || name.front() == '.') return false;
  for (const char c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!plain) return false;
  }
  return true;
}

}  // namespace srl::host

#endif  // SRL_HOST_PLAIN_NAME_H_
