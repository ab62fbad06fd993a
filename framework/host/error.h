// The host's user-facing failure: a message that names the problem, shown as is.
#ifndef SRL_HOST_ERROR_H_
#define SRL_HOST_ERROR_H_

#include <stdexcept>
#include <string>

namespace srl::host {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace srl::host

#endif  // SRL_HOST_ERROR_H_
