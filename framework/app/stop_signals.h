// A scoped handler for the signals that ask a command to stop (SIGINT, SIGTERM, SIGHUP),
// shared by `train`, the grid's process loop and the tuner.
#ifndef SRL_APP_STOP_SIGNALS_H_
#define SRL_APP_STOP_SIGNALS_H_

#include <csignal>
#include <cstddef>
#include <iterator>

namespace srl::app {

// Ctrl-C, kill's default, and the hang-up of a closed terminal or ssh session.
inline constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Installs `handler` for the stop signals for its lifetime, with `flags` (by default none:
// not SA_RESTART, so that a blocking call such as waitpid returns EINTR and the signal is
// acted on at once); the previous handlers are back when it is destroyed.
class ScopedStopSignals {
 public:
  explicit ScopedStopSignals(void (*handler)(int), int flags = 0) {
    struct sigaction action = {};
    action.sa_handler = handler;
    action.sa_flags = flags;
    sigemptyset(&action.sa_mask);
    for (size_t i = 0; i < std::size(kStopSignals); ++i) sigaction(kStopSignals[i], &action, &old_[i]);
  }
  ~ScopedStopSignals() {
    for (size_t i = 0; i < std::size(kStopSignals); ++i) sigaction(kStopSignals[i], &old_[i], nullptr);
  }
  ScopedStopSignals(const ScopedStopSignals&) = delete;
  ScopedStopSignals& operator=(const ScopedStopSignals&) = delete;

 private:
  struct sigaction old_[std::size(kStopSignals)] = {};
};

}  // namespace srl::app

#endif  // SRL_APP_STOP_SIGNALS_H_
