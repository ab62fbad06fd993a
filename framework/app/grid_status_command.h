// `safe-rl-bench grid status OUT`: where each run of a grid stands, read from the run
// directories themselves (finished, failed with its error.json message, stopped and
// resumable) and from whoever runs them: the local grid process, or for a grid submitted to
// Slurm the scheduler's queue (squeue). `--wait` blocks until nothing is left running or
// pending, for scripts.
#ifndef SRL_APP_GRID_STATUS_COMMAND_H_
#define SRL_APP_GRID_STATUS_COMMAND_H_

#include <filesystem>

namespace srl::app {

struct GridStatusRequest {
  std::filesystem::path out;  // the grid folder (the spec's "out")
  bool wait = false;
  bool json = false;
  double interval_seconds = 5.0;  // between two looks while waiting
};

// Prints the report; returns 0, or with `wait` 0 when every run finished and 1 otherwise.
// Throws Error when `out` holds no grid.
int RunGridStatus(const GridStatusRequest& request);

}  // namespace srl::app

#endif  // SRL_APP_GRID_STATUS_COMMAND_H_
