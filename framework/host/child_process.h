// A piece of work run in a forked child process, so that whatever it does (crash, exit,
// hang) the caller learns how it ended instead of sharing its fate.
#ifndef SRL_HOST_CHILD_PROCESS_H_
#define SRL_HOST_CHILD_PROCESS_H_

#include <chrono>
#include <functional>
#include <string>

namespace srl::host {

// How a child ended and what it wrote to its report pipe.
struct ChildOutcome {
  std::string report;      // the bytes `work` wrote to its report descriptor
  bool timed_out = false;  // it was killed (SIGKILL) after the timeout
  int wait_status = 0;     // as waitpid gives it
  // "crashed with SIGSEGV (segmentation fault)", "exited with status 3", "did not finish
  // within 20 s"; "" for a child that exited with status 0.
  std::string Failure() const;
};

// Forks; the child runs `work(report_fd)` and exits with status 0 (without running exit
// handlers or flushing its copy of the parent's buffers). The parent reads the report until
// the child closes it, at most `timeout`, then reaps the child. Throws Error when the child
// cannot be started.
ChildOutcome RunInChild(const std::function<void(int report_fd)>& work, std::chrono::milliseconds timeout);

}  // namespace srl::host

#endif  // SRL_HOST_CHILD_PROCESS_H_
