// safe-rl-bench: trains and compares safe RL algorithm plugins on environment plugins.
#include <malloc.h>

#include "cli.h"
#include "framework/host/fatal_signal.h"

int main(int argc, char** argv) {
  // The networks' batch buffers (up to obs_dim x steps_per_iteration floats) are freed and
  // allocated again on every pass. Under glibc's defaults a large one is a fresh mmap, or
  // heap memory trimmed back to the system, whose pages fault in again each time; keeping
  // freed memory for reuse costs at most the peak the run already had.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  // a crash in a plugin (or the host) says which call it struck before the process ends
  srl::host::InstallFatalSignalReport();
  return srl::app::RunCli(argc, argv);
}
