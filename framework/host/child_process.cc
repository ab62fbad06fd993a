#include "child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "error.h"
#include "fatal_signal.h"

namespace srl::host {
namespace {

// Reads `fd` until end of file or `deadline`; false when the deadline came first.
bool ReadUntilClosed(int fd, std::chrono::steady_clock::time_point deadline, std::string& out) {
  char buffer[4096];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    pollfd request{fd, POLLIN, 0};
    const int ready = ::poll(&request, 1, static_cast<int>(std::clamp<int64_t>(left, 0, 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return false;
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.append(buffer, static_cast<size_t>(n));
  }
}

}  // namespace

std::string ChildOutcome::Failure() const {
  if (timed_out) return "did not finish in time and was stopped";
  if (WIFSIGNALED(wait_status)) return "crashed with " + SignalDescription(WTERMSIG(wait_status));
  if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) != 0) {
    return "ended the process with exit status " + std::to_string(WEXITSTATUS(wait_status));
  }
  return "";
}

ChildOutcome RunInChild(const std::function<void(int report_fd)>& work, std::chrono::milliseconds timeout) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(std::string("cannot start a child process: pipe: ") + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(std::string("cannot start a child process: fork: ") + std::strerror(e));
  }
  if (child == 0) {
    ::close(fds[0]);
    work(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildOutcome outcome;
  outcome.timed_out = !ReadUntilClosed(fds[0], std::chrono::steady_clock::now() + timeout, outcome.report);
  ::close(fds[0]);
  if (outcome.timed_out) ::kill(child, SIGKILL);
  while (::waitpid(child, &outcome.wait_status, 0) < 0 && errno == EINTR) {
  }
  return outcome;
}

}  // namespace srl::host
