// Standard output's write errors, kept as they happen: a command's output is checked when the
// command ends, and by then errno tells of other calls, not of the write that failed.
#ifndef SRL_APP_STANDARD_OUTPUT_H_
#define SRL_APP_STANDARD_OUTPUT_H_

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>

namespace srl::app {

// The errno of standard output's first failed flush; 0 while none failed.
inline int g_standard_output_errno = 0;

// fflush(out); when that fails on standard output, keeps the reason for StandardOutputFailure.
inline void FlushOutput(std::FILE* out) {
  if (std::fflush(out) != 0 && out == stdout && g_standard_output_errno == 0) g_standard_output_errno = errno;
}

// Flushes standard output (std::cout writes into its buffer, being synced with stdio):
// nothing when all that was written to either arrived, else why not: the
// errno of the first failed FlushOutput, or else errno now (a write inside printf failed,
// and what it held was dropped; errno tells of it unless a later call failed).
inline std::optional<std::string> StandardOutputFailure() {
  FlushOutput(stdout);
  if (!std::ferror(stdout) && std::cout.good()) return std::nullopt;
  return std::strerror(g_standard_output_errno != 0 ? g_standard_output_errno : errno);
}

}  // namespace srl::app

#endif  // SRL_APP_STANDARD_OUTPUT_H_
