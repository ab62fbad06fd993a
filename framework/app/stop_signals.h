// A scoped handler for the two signals that ask a command to stop (SIGINT, SIGTERM), shared
// by the grid's process loop and the tuner.
#ifndef SRL_APP_STOP_SIGNALS_H_
#define SRL_APP_STOP_SIGNALS_H_

#include <csignal>

namespace srl::app {

// Installs `handler` for SIGINT and SIGTERM for its lifetime, without SA_RESTART (which
// std::signal sets), so that a blocking call such as waitpid returns EINTR and the signal is
// acted on at once; the previous handlers are back when it is destroyed.
class ScopedStopSignals {
 public:
  explicit ScopedStopSignals(void (*handler)(int)) {
    struct sigaction action = {};
    action.sa_handler = handler;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~ScopedStopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  ScopedStopSignals(const ScopedStopSignals&) = delete;
  ScopedStopSignals& operator=(const ScopedStopSignals&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

}  // namespace srl::app

#endif  // SRL_APP_STOP_SIGNALS_H_
