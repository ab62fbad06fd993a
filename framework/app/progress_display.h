// The one-line-per-iteration progress display: aligned columns with ETA on a terminal,
// plain key=value lines otherwise (logs, CI).
#ifndef SRL_APP_PROGRESS_DISPLAY_H_
#define SRL_APP_PROGRESS_DISPLAY_H_

#include <cstdio>

#include "framework/host/trainer.h"

namespace srl::app {

class ProgressDisplay {
 public:
  // `out` is usually stdout; `terminal` chooses the format.
  ProgressDisplay(std::FILE* out, bool terminal) : out_(out), terminal_(terminal) {}

  void Show(const host::IterationReport& r);

 private:
  std::FILE* out_;
  bool terminal_;
  bool header_shown_ = false;
};

// "1h02m", "3m05s", "42s".
std::string FormatDuration(double seconds);

}  // namespace srl::app

#endif  // SRL_APP_PROGRESS_DISPLAY_H_
