#include "checkpoint.h"

#include <cerrno>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "error.h"
#include "framework/core/hash.h"

namespace srl::host {
namespace {

constexpr std::string_view kMagic = "SRLCKPT2";

}  // namespace

const char* ByteReader::Take(size_t n) {
  if (n > bytes_.size() - pos_) throw Error("checkpoint is truncated or malformed");
  const char* p = bytes_.data() + pos_;
  pos_ += n;
  return p;
}

std::string SealCheckpoint(const std::string& payload) {
  ByteWriter w;
  const uint64_t checksum = Fnv1a64(payload);
  std::string out(kMagic);
  w.Put<uint64_t>(payload.size());
  out += w.bytes();
  out += payload;
  out.append(reinterpret_cast<const char*>(&checksum), sizeof(checksum));
  return out;
}

std::string UnsealCheckpoint(const std::string& sealed, const std::string& file) {
  const size_t header = kMagic.size() + sizeof(uint64_t);
  if (sealed.size() < header + sizeof(uint64_t) || sealed.compare(0, kMagic.size() - 1, kMagic, 0, kMagic.size() - 1) != 0) {
    throw Error("'" + file + "' is not a safe-rl-bench checkpoint");
  }
  if (sealed.compare(0, kMagic.size(), kMagic) != 0) {
    // format 1 held double-precision networks
    throw Error("checkpoint '" + file + "' has format " + sealed.substr(0, kMagic.size()) + "; this build reads " +
                std::string(kMagic) + " (resume it with the build that wrote it)");
  }
  uint64_t size, checksum;
  std::memcpy(&size, sealed.data() + kMagic.size(), sizeof(size));
  if (sealed.size() != header + size + sizeof(uint64_t)) throw Error("checkpoint '" + file + "' is incomplete");
  std::memcpy(&checksum, sealed.data() + header + size, sizeof(checksum));
  std::string payload = sealed.substr(header, size);
  if (Fnv1a64(payload) != checksum) throw Error("checkpoint '" + file + "' is corrupt (checksum mismatch)");
  return payload;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw Error("cannot write '" + tmp.string() + "': " + std::strerror(e));
    }
    written += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace srl::host
