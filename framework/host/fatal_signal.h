// A fatal signal (a segmentation fault, a bus error, an abort, an illegal instruction, a
// floating-point trap) reported in one line before the process ends with it: the plugin
// call it struck (plugin_call.h) and the signal, or that it struck the host's own code.
// Everything the handler does is async-signal-safe: the texts are prepared beforehand.
#ifndef SRL_HOST_FATAL_SIGNAL_H_
#define SRL_HOST_FATAL_SIGNAL_H_

#include <filesystem>
#include <string>

namespace srl::host {

// Installs the report for the whole process, written as "error: ..." to `fd`. The process
// still ends by the signal (its exit status says which). Call it again to change `fd`.
void InstallFatalSignalReport(int fd = 2);

// Also writes the report, with `advice` after it, as the error.json at `path` (the
// document WriteRunError writes, replaced atomically), so that a run killed by a plugin
// says why. An empty `path` stops it.
void ReportFatalSignalsToRunFile(const std::filesystem::path& path, const std::string& advice);

// Gives the calling thread an alternate signal stack, so that a stack overflow on it is
// reported too. The main thread gets one from InstallFatalSignalReport; a worker thread
// calls this once at its start.
void PrepareThreadForFatalSignals();

// The report for `signal` striking while `call` (kind nullptr: the host's own code) ran,
// e.g. "environment 'crashy' step() crashed with SIGSEGV (segmentation fault)". The
// handler writes the same text; this form is for tests and for a supervising process.
std::string FatalSignalMessage(int signal, const char* kind, const char* name, const char* call);

// "SIGABRT (aborted)": a signal's name and what it means.
std::string SignalDescription(int signal);

}  // namespace srl::host

#endif  // SRL_HOST_FATAL_SIGNAL_H_
