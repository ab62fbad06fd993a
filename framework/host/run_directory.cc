#include "run_directory.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_NOREPLACE
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "error.h"

namespace srl::host {

namespace {

// "iteration-0010" and the extension
std::string IterationFileName(int64_t iteration, const char* extension) {
  char name[48];
  std::snprintf(name, sizeof name, "iteration-%04lld%s", static_cast<long long>(iteration), extension);
  return name;
}

// `path` made absolute, through its symbolic links and "..", as far as they can be followed.
std::filesystem::path Resolved(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal() : resolved;
}

// `root` without trailing separators: "runs/a/" names the folder "runs/a".
std::filesystem::path WithoutTrailingSeparators(std::filesystem::path root) {
  while (!root.has_filename() && root.has_relative_path()) root = root.parent_path();
  return root;
}

}  // namespace

std::filesystem::path RunPaths::trace(int64_t iteration) const {
  return traces_dir() / IterationFileName(iteration, ".json");
}

std::filesystem::path RunPaths::kept_checkpoint(int64_t iteration) const {
  return checkpoint_dir() / IterationFileName(iteration, ".bin");
}

std::filesystem::path DefaultRunDirectory(const std::filesystem::path& base, const std::string& env,
                                          const std::string& algo, uint64_t seed) {
  return base / env / algo / ("seed-" + std::to_string(seed));
}

std::string NonFolderAt(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status link = std::filesystem::symlink_status(path, ec);
  // a missing folder on the way is for the caller (nothing is there yet)
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
    return "it cannot be examined: " + ec.message();
  }
  if (!std::filesystem::exists(link)) return "";
  const std::filesystem::file_status target = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(target)) return "";
  if (!std::filesystem::is_symlink(link)) {
    return std::filesystem::is_regular_file(link) ? "a file of that name exists" : "it exists and is not a folder";
  }
  if (ec == std::errc::too_many_symbolic_link_levels) return "it is a symbolic link that loops";
  if (!std::filesystem::exists(target)) {
    return "it is a symbolic link to '" + std::filesystem::read_symlink(path, ec).string() + "', which does not exist";
  }
  return "it is a symbolic link to something that is not a folder";
}

void CheckCreatable(const std::filesystem::path& root) {
  std::error_code ec;
  if (const std::string obstacle = NonFolderAt(root); !obstacle.empty()) {
    throw Error("cannot create output directory '" + root.string() + "': " + obstacle);
  }
  if (std::filesystem::exists(root, ec)) {
    if (!std::filesystem::exists(RunPaths{root}.config(), ec)) {
      throw Error("output directory '" + root.string() + "' already exists and holds no run; choose another --out");
    }
    throw Error("output directory '" + root.string() + "' already exists; pass --resume " + root.string() +
                " to continue it, or choose another --out");
  }
  if (const std::filesystem::path name = WithoutTrailingSeparators(root).filename(); name == "." || name == "..") {
    throw Error("cannot create output directory '" + root.string() + "': a path ending in '" + name.string() +
                "' names no new folder");
  }
  // the nearest existing ancestor must be a writable directory
  std::filesystem::path ancestor = std::filesystem::absolute(root, ec).parent_path();
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  if (ancestor.empty() || !std::filesystem::is_directory(ancestor, ec)) {
    throw Error("cannot create output directory '" + root.string() + "': '" + ancestor.string() + "' is not a folder");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw Error("cannot create output directory '" + root.string() + "': '" + ancestor.string() + "' is not writable");
  }
}

void RefuseRunFileAsOutput(const std::filesystem::path& out, const std::filesystem::path& root,
                           const std::string& option) {
  const std::filesystem::path target = Resolved(out);
  const RunPaths run{Resolved(root)};
  const auto within = [&](const std::filesystem::path& folder) {
    const std::filesystem::path relative = target.lexically_relative(folder);
    return !relative.empty() && *relative.begin() != "..";
  };
  bool hit = target == run.root;
  for (const std::filesystem::path& file :
       {run.config(), run.summary(), run.progress(), run.progress_csv(), run.error(), run.lock()}) {
    hit = hit || target == file;
  }
  for (const std::filesystem::path& folder : {run.checkpoint_dir(), run.eval_dir(), run.traces_dir()}) {
    hit = hit || within(folder);
  }
  if (!hit) return;
  const std::string what = target == run.root ? "the run directory '" + root.string() + "' itself"
                                              : "'" + (root / target.lexically_relative(run.root)).string() +
                                                    "', a file of the run it reads";
  throw Error(option + " '" + out.string() + "' is " + what + "; write it elsewhere");
}

namespace {

// Removes the staging directories of `prefix` in `parent` that no process holds: those left
// by a start that was killed.
void RemoveAbandonedStagings(const std::filesystem::path& parent, const std::string& prefix) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    if (entry.path().filename().string().rfind(prefix, 0) != 0 || !entry.is_directory(ec)) continue;
    const int fd = ::open((entry.path() / ".lock").c_str(), O_RDWR | O_CLOEXEC);
    const bool held = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    if (fd >= 0) ::close(fd);
    if (!held) std::filesystem::remove_all(entry.path(), ec);
  }
}

// Opens `path` read-only with `flags` and syncs it with `sync`; `what` names it in errors.
void OpenAndSync(const std::filesystem::path& path, int flags, int (*sync)(int), const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) throw Error("cannot open " + what + " '" + path.string() + "' to sync it: " + std::strerror(errno));
  const int rc = sync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0) throw Error("cannot sync " + what + " '" + path.string() + "': " + std::strerror(e));
}

}  // namespace

void CreateFolder(const std::filesystem::path& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create " + what + " '" + dir.string() + "': " + ec.message());
}

StagedRunDirectory::StagedRunDirectory(const RunPaths& final_paths) : final_(final_paths) {
  CheckCreatable(final_.root);
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(WithoutTrailingSeparators(final_.root), ec);
  const std::filesystem::path parent = absolute.parent_path();
  std::filesystem::create_directories(parent, ec);
  if (ec) throw Error("cannot create output directory '" + final_.root.string() + "': " + ec.message());
  std::string prefix = absolute.filename().string();
  prefix.insert(prefix.begin(), '.');
  prefix.append(".starting-");
  RemoveAbandonedStagings(parent, prefix);
  std::string name = (parent / (prefix + "XXXXXX")).string();
  if (::mkdtemp(name.data()) == nullptr) {
    throw Error("cannot create output directory '" + final_.root.string() + "': " + std::strerror(errno));
  }
  staging_.root = name;
  if (!std::filesystem::create_directory(staging_.checkpoint_dir(), ec)) {
    const std::string reason = ec.message();
    std::filesystem::remove_all(staging_.root, ec);
    throw Error("cannot create '" + staging_.checkpoint_dir().string() + "': " + reason);
  }
}

StagedRunDirectory::~StagedRunDirectory() {
  if (published_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_.root, ec);
}

void StagedRunDirectory::Publish() {
  SyncDirectory(staging_.root);
  SyncDirectory(staging_.checkpoint_dir());
  // RENAME_NOREPLACE: of two processes starting one run, the second fails here
  if (::renameat2(AT_FDCWD, staging_.root.c_str(), AT_FDCWD, final_.root.c_str(), RENAME_NOREPLACE) != 0) {
    const int e = errno;
    throw Error("cannot create output directory '" + final_.root.string() +
                "': " + (e == EEXIST ? std::string("it already exists") : std::string(std::strerror(e))));
  }
  published_ = true;
  std::error_code ec;
  SyncDirectory(std::filesystem::absolute(final_.root, ec).parent_path());
}

void SyncDirectory(const std::filesystem::path& dir) { OpenAndSync(dir, O_DIRECTORY, ::fsync, "directory"); }

void SyncFile(const std::filesystem::path& file) { OpenAndSync(file, 0, ::fdatasync, "file"); }

RunLock::RunLock(const RunPaths& paths) {
  const std::filesystem::path file = paths.lock();
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot open '" + file.string() + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw Error("'" + paths.root.string() + "' is in use by another safe-rl-bench process");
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
