// Error handling for plugin code: throw srl::sdk::Error inside, and let Guard turn any
// exception into a status code and a message at the C boundary.
#ifndef SRL_SDK_STATUS_H_
#define SRL_SDK_STATUS_H_

#include <algorithm>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

#include "srl/abi/srl_plugin.h"

namespace srl::sdk {

// A failure with the status it reports across the ABI.
class Error : public std::runtime_error {
 public:
  Error(srl_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  srl_status status() const { return status_; }

 private:
  srl_status status_;
};

// Copies `message` into a caller-owned error buffer, truncating to fit.
inline void WriteError(srl_error* err, std::string_view message) {
  if (err == nullptr || err->data == nullptr || err->capacity == 0) return;
  const size_t n = std::min(message.size(), err->capacity - 1);
  std::memcpy(err->data, message.data(), n);
  err->data[n] = '\0';
}

// Copies `bytes` into a caller-owned buffer, or reports the size it needs.
inline srl_status WriteBuffer(srl_buffer* out, std::string_view bytes, srl_error* err) {
  out->size = bytes.size();
  if (out->data == nullptr || out->capacity < bytes.size() + 1) {
    WriteError(err, "buffer too small: need " + std::to_string(bytes.size() + 1) + " bytes");
    return SRL_ERR_BUFFER_TOO_SMALL;
  }
  std::memcpy(out->data, bytes.data(), bytes.size());
  out->data[bytes.size()] = '\0';
  return SRL_OK;
}

// Runs `body` (returning void or srl_status); exceptions become status + message.
template <typename Body>
srl_status Guard(srl_error* err, Body&& body) noexcept {
  try {
    if constexpr (std::is_same_v<decltype(body()), void>) {
      body();
      return SRL_OK;
    } else {
      return body();
    }
  } catch (const Error& e) {
    WriteError(err, e.what());
    return e.status();
  } catch (const std::bad_alloc&) {
    WriteError(err, "out of memory");
    return SRL_ERR_INTERNAL;
  } catch (const std::exception& e) {
    WriteError(err, e.what());
    return SRL_ERR_INTERNAL;
  } catch (...) {
    WriteError(err, "unknown exception");
    return SRL_ERR_INTERNAL;
  }
}

}  // namespace srl::sdk

#endif  // SRL_SDK_STATUS_H_
