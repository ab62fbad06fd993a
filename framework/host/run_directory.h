// The run directory: where a run's files live, how it is created (refusing to overwrite)
// and how a finished or resumable one is recognized.
#ifndef SRL_HOST_RUN_DIRECTORY_H_
#define SRL_HOST_RUN_DIRECTORY_H_

#include <cstdint>
#include <filesystem>
#include <string>

namespace srl::host {

struct RunPaths {
  std::filesystem::path root;
  std::filesystem::path config() const { return root / "config.json"; }
  std::filesystem::path summary() const { return root / "summary.json"; }
  std::filesystem::path checkpoint_dir() const { return root / "checkpoint"; }
  std::filesystem::path checkpoint() const { return checkpoint_dir() / "state.bin"; }
  std::filesystem::path error() const { return root / "error.json"; }
  std::filesystem::path traces_dir() const { return root / "traces"; }
  // traces/iteration-0010.json
  std::filesystem::path trace(int64_t iteration) const;
};

// runs/<env>/<algo>/seed-<seed> under `base`.
std::filesystem::path DefaultRunDirectory(const std::filesystem::path& base, const std::string& env,
                                          const std::string& algo, uint64_t seed);

// Fails with a clear message unless `root` does not exist and can be created.
void CheckCreatable(const std::filesystem::path& root);

// Creates the directory tree; throws Error naming the path on failure.
void CreateRunDirectory(const RunPaths& paths);

// Fails unless `root` holds a config and a checkpoint to resume from.
void CheckResumable(const RunPaths& paths);

// An exclusive advisory lock on a run directory, held while a process writes into it, so
// that two processes never train into the same run.
class RunLock {
 public:
  // Throws Error if another process holds the lock.
  explicit RunLock(const RunPaths& paths);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace srl::host

#endif  // SRL_HOST_RUN_DIRECTORY_H_
