#include "library_probe.h"

#include <dlfcn.h>
#include <signal.h>
#include <unistd.h>

#include "child_process.h"
#include "error.h"

namespace srl::host {

void ProbeLibraryLoad(const std::filesystem::path& path, const char* entry_symbol, std::chrono::milliseconds timeout) {
  const ChildOutcome outcome = RunInChild(
      [&](int report_fd) {
        // the parent reports a crash here; the child's own report (fatal_signal.h) would blame the host
        for (const int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(signal, SIG_DFL);
        if (void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
          if (void* entry = ::dlsym(handle, entry_symbol)) reinterpret_cast<const void* (*)()>(entry)();
        }
        const char done = 'k';
        (void)!::write(report_fd, &done, 1);
      },
      timeout);
  if (outcome.report == "k") return;
  const std::string failure = outcome.timed_out
                                  ? "did not finish loading within " + std::to_string(timeout.count() / 1000) + " s"
                                  : outcome.Failure() + " while loading";
  throw Error("plugin '" + path.string() + "' " + failure + " (in its load-time code); it was left out");
}

}  // namespace srl::host
