#include "run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "error.h"

namespace srl::host {

std::filesystem::path RunPaths::trace(int64_t iteration) const {
  char name[32];
  std::snprintf(name, sizeof name, "iteration-%04lld.json", static_cast<long long>(iteration));
  return traces_dir() / name;
}

std::filesystem::path DefaultRunDirectory(const std::filesystem::path& base, const std::string& env,
                                          const std::string& algo, uint64_t seed) {
  return base / env / algo / ("seed-" + std::to_string(seed));
}

void CheckCreatable(const std::filesystem::path& root) {
  std::error_code ec;
  if (std::filesystem::exists(root, ec)) {
    throw Error("output directory '" + root.string() +
                "' already exists; pass --resume " + root.string() + " to continue it, or choose another --out");
  }
  // the nearest existing ancestor must be a writable directory
  std::filesystem::path ancestor = std::filesystem::absolute(root, ec).parent_path();
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  if (ancestor.empty() || !std::filesystem::is_directory(ancestor, ec)) {
    throw Error("cannot create output directory '" + root.string() + "': no existing parent directory");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw Error("cannot create output directory '" + root.string() + "': '" + ancestor.string() +
                "' is not writable");
  }
}

void CreateRunDirectory(const RunPaths& paths) {
  CheckCreatable(paths.root);
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::absolute(paths.root, ec).parent_path();
  std::filesystem::create_directories(parent, ec);
  // create_directory reports an existing leaf: of two processes racing, one loses here
  if (ec || !std::filesystem::create_directory(paths.root, ec) ||
      !std::filesystem::create_directory(paths.checkpoint_dir(), ec)) {
    throw Error("cannot create output directory '" + paths.root.string() + "': " +
                (ec ? ec.message() : std::string("it already exists")));
  }
}

RunLock::RunLock(const RunPaths& paths) {
  const std::filesystem::path file = paths.root / ".lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot open '" + file.string() + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw Error("run directory '" + paths.root.string() + "' is in use by another safe-rl-bench process");
  }
}

RunLock::~RunLock() { ::close(fd_); }

void CheckResumable(const RunPaths& paths) {
  std::error_code ec;
  if (!std::filesystem::is_directory(paths.root, ec)) {
    throw Error("cannot resume '" + paths.root.string() + "': no such run directory");
  }
  if (!std::filesystem::exists(paths.config(), ec)) {
    throw Error("cannot resume '" + paths.root.string() + "': it has no config.json");
  }
  if (!std::filesystem::exists(paths.checkpoint(), ec)) {
    throw Error("cannot resume '" + paths.root.string() + "': it has no complete checkpoint (" +
                paths.checkpoint().string() + " is missing)");
  }
}

}  // namespace srl::host
