// Binary checkpoint encoding: an untagged byte stream in the machine's byte order, sealed
// with a magic header, its length and a checksum (a checkpoint is read back by the same
// build on the same kind of machine), and the atomic file write (temporary file, fsync,
// rename) that keeps the last one complete.
#ifndef SRL_HOST_CHECKPOINT_H_
#define SRL_HOST_CHECKPOINT_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace srl::host {

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <typename T, typename Allocator>
  void PutVector(const std::vector<T, Allocator>& values) {
    Put<uint64_t>(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  void PutString(std::string_view s) {
    Put<uint64_t>(s.size());
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what ByteWriter wrote; throws Error on truncated or malformed input.
class ByteReader {
 public:
  explicit ByteReader(std::string bytes) : bytes_(std::move(bytes)) {}
  template <typename T>
  T Get() {
    T value;
    std::memcpy(&value, Take(sizeof(T)), sizeof(T));
    return value;
  }
  template <typename T>
  std::vector<T> GetVector() {
    const uint64_t n = Get<uint64_t>();
    if (n > bytes_.size() / sizeof(T) + 1) Take(bytes_.size() + 1);  // reports the truncation
    std::vector<T> values(n);
    const char* source = Take(n * sizeof(T));
    if (n > 0) std::memcpy(values.data(), source, n * sizeof(T));  // data() may be null when empty
    return values;
  }
  std::string GetString() {
    const uint64_t n = Get<uint64_t>();
    return std::string(Take(n), n);
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  const char* Take(size_t n);
  std::string bytes_;
  size_t pos_ = 0;
};

// Seals `payload` with a magic header and checksum.
std::string SealCheckpoint(const std::string& payload);
// Returns the payload of a sealed checkpoint; throws Error if it is not complete.
std::string UnsealCheckpoint(const std::string& sealed, const std::string& file);

// Writes `bytes` to `path` durably: a temporary file of this writer's own beside it, written,
// fsynced and closed (each result checked), renamed over `path`, then the folder synced. A
// symbolic link at `path` is followed (its target is replaced); any other file there that
// is not a regular one is refused. Throws Error naming `path` and the failed step; the
// temporary file never stays behind.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);
// Reads the regular file at `path` whole, at most `max_bytes` (a multiple of 1 MiB) of it. A
// run file that is something else (a folder, a FIFO, a device such as /dev/zero, a socket)
// is refused, without blocking or reading from it. Throws Error naming the file and why.
std::string ReadFile(const std::filesystem::path& path, size_t max_bytes = SIZE_MAX);

}  // namespace srl::host

#endif  // SRL_HOST_CHECKPOINT_H_
