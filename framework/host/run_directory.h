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
  std::filesystem::path progress() const { return root / "progress.jsonl"; }
  std::filesystem::path progress_csv() const { return root / "progress.csv"; }
  std::filesystem::path checkpoint_dir() const { return root / "checkpoint"; }
  std::filesystem::path checkpoint() const { return checkpoint_dir() / "state.bin"; }
  std::filesystem::path error() const { return root / "error.json"; }
  std::filesystem::path traces_dir() const { return root / "traces"; }
  std::filesystem::path eval_dir() const { return root / "eval"; }
  std::filesystem::path lock() const { return root / ".lock"; }
  // traces/iteration-0010.json
  std::filesystem::path trace(int64_t iteration) const;
  // checkpoint/iteration-0100.bin: the checkpoint kept after that iteration (keep_checkpoints)
  std::filesystem::path kept_checkpoint(int64_t iteration) const;
};

// runs/<env>/<algo>/seed-<seed> under `base`.
std::filesystem::path DefaultRunDirectory(const std::filesystem::path& base, const std::string& env,
                                          const std::string& algo, uint64_t seed);

// What keeps `path` from being a folder when something is there: "a file of that name
// exists", a symbolic link that loops or leads nowhere, ...; "" when nothing or a folder
// (through any symbolic links) is there.
std::string NonFolderAt(const std::filesystem::path& path);

// Fails with a clear message unless `root` does not exist and can be created.
void CheckCreatable(const std::filesystem::path& root);

// Throws Error when `out`, a file a command that reads run `root` would write (named by
// `option`, e.g. "--out"), is, through symbolic links and "..", the run directory itself or
// one of its files (config.json, checkpoint/..., see RunPaths): reading a run never
// overwrites it.
void RefuseRunFileAsOutput(const std::filesystem::path& out, const std::filesystem::path& root,
                           const std::string& option);

// Creates folder `dir` and its parents as needed; throws Error naming `what` (e.g. "grid
// folder"), the folder and the reason.
void CreateFolder(const std::filesystem::path& dir, const std::string& what);

// A run directory being started. It is created under a hidden temporary name beside its
// final path (".NAME.starting-XXXXXX", with its checkpoint/ folder), filled by the caller,
// then moved into place in one rename by Publish, so that a run directory either does not
// exist or holds a complete first checkpoint: a start killed at any point can be started
// again. Until published, the destructor removes the staging directory; one left by a
// killed process is hidden, never taken for a run, and removed by the next start of the
// same run (a staging directory whose lock a live process holds is left alone).
class StagedRunDirectory {
 public:
  // Throws Error unless `final_paths.root` is creatable and the staging directory could be made.
  explicit StagedRunDirectory(const RunPaths& final_paths);
  ~StagedRunDirectory();
  StagedRunDirectory(const StagedRunDirectory&) = delete;
  StagedRunDirectory& operator=(const StagedRunDirectory&) = delete;

  // Where to write the run's first files.
  const RunPaths& staging() const { return staging_; }
  // Renames the staging directory to the final path (never over an existing one) and syncs
  // the parent folder; throws Error naming the problem.
  void Publish();

 private:
  RunPaths final_, staging_;
  bool published_ = false;
};

// fsyncs a directory, so that renames and creations inside it are durable; throws Error.
void SyncDirectory(const std::filesystem::path& dir);

// fdatasyncs a file, so that what was written to it is durable; throws Error.
void SyncFile(const std::filesystem::path& file);

// Fails unless `root` holds a config and a checkpoint to resume from.
void CheckResumable(const RunPaths& paths);

// An exclusive advisory lock (flock on DIR/.lock) on a run directory, held while a process
// writes into it, so that two processes never train into the same run; grid and tune hold
// one on their output folder likewise.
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
