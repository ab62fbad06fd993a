// Loads a plugin library in a child process before the host loads it, so that a library
// whose load-time code (a constructor, the entry point) crashes, ends the process or
// hangs is refused by name instead of taking every command that scans its folder down.
#ifndef SRL_HOST_LIBRARY_PROBE_H_
#define SRL_HOST_LIBRARY_PROBE_H_

#include <chrono>
#include <filesystem>
#include <string>

namespace srl::host {

// Throws Error when a child that loads `path` (binding every symbol) and calls its entry
// point `entry_symbol`, if it has one, does not come back within `timeout`: it was killed
// by a signal, exited, or took too long (then it is killed). A library the loader
// refuses passes: the host's own load reports why.
void ProbeLibraryLoad(const std::filesystem::path& path, const char* entry_symbol,
                      std::chrono::milliseconds timeout = std::chrono::seconds(20));

}  // namespace srl::host

#endif  // SRL_HOST_LIBRARY_PROBE_H_
