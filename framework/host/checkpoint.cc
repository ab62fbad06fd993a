#include "checkpoint.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstring>

#include "error.h"
#include "run_directory.h"
#include "srl/sdk/hash.h"

namespace srl::host {
namespace {

// format 4 keeps each window episode's metric sums
constexpr std::string_view kMagic = "SRLCKPT4";

// The file a write to `path` replaces: `path` itself, or the file a symbolic link there
// points to. Anything else that exists there (a folder, a device, a FIFO, a socket) is
// refused rather than renamed over.
std::filesystem::path WriteTarget(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path target = path;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec))) {
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, ec);
    if (!ec) target = resolved;
  }
  const std::filesystem::file_status status = std::filesystem::status(target, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw Error("cannot write '" + path.string() + "': it exists and is not a regular file");
  }
  return target;
}

// Closes the file it holds when it goes.
struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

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
  if (sealed.size() < header + sizeof(uint64_t) ||
      sealed.compare(0, kMagic.size() - 1, kMagic, 0, kMagic.size() - 1) != 0) {
    throw Error("'" + file + "' is not a safe-rl-bench checkpoint");
  }
  if (sealed.compare(0, kMagic.size(), kMagic) != 0) {
    // format 1 held double-precision networks, format 2 no binding to its run, format 3
    // no metric sums
    throw Error("checkpoint '" + file + "' has format " + Printable(sealed.substr(0, kMagic.size())) +
                "; this build reads " + std::string(kMagic) + " (resume it with the build that wrote it)");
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
  const std::filesystem::path target = WriteTarget(path);
  // a temporary name of this writer's own: two processes writing one file never share it
  static std::atomic<uint64_t> counter{0};
  const std::filesystem::path tmp =
      target.string() + "." + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
  const auto fail = [&](const char* step, int error) {
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + path.string() + "' (" + step + " of '" + tmp.filename().string() +
                "'): " + std::strerror(error));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", errno);
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      fail("write", e);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail("fsync", e);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(tmp.c_str(), target.c_str()) != 0) fail("rename", errno);
  // the rename itself is durable once the folder is synced
  SyncDirectory(target.has_parent_path() ? target.parent_path() : std::filesystem::path("."));
}

std::string ReadFile(const std::filesystem::path& path, size_t max_bytes) {
  const auto fail = [&](const std::string& why) { return Error("cannot read '" + path.string() + "': " + why); };
  // without blocking: a FIFO would wait for a writer
  const FileDescriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) throw fail(std::strerror(errno));
  struct stat st;
  if (::fstat(file.fd, &st) != 0) throw fail(std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw fail("it is a folder");
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISFIFO(st.st_mode)   ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "of an unknown kind";
    throw fail(std::string("it is ") + kind + ", not a regular file");
  }
  const auto too_large = [&] {
    return Error("'" + path.string() + "' is larger than " + std::to_string(max_bytes >> 20) +
                 " MiB; it is not a file this program wrote");
  };
  if (static_cast<uint64_t>(st.st_size) > max_bytes) throw too_large();
  std::string bytes;
  bytes.reserve(static_cast<size_t>(st.st_size));
  // to the end, which a file growing meanwhile moves: still within the bound
  char chunk[1 << 16];
  while (true) {
    const ssize_t n = ::read(file.fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw fail(std::strerror(errno));
    if (n == 0) return bytes;
    if (static_cast<size_t>(n) > max_bytes - bytes.size()) throw too_large();
    bytes.append(chunk, static_cast<size_t>(n));
  }
}

}  // namespace srl::host
