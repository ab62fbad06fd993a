#include "fatal_signal.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>

#include "plugin_call.h"

namespace srl::host {

constinit thread_local PluginCall t_current_plugin_call{};

namespace {

constexpr std::array<int, 5> kFatalSignals = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
constexpr size_t kAltStackSize = 64 << 10;

// A fixed-size text the handler composes without allocating; what does not fit is cut.
class FixedText {
 public:
  FixedText& operator<<(const char* s) {
    while (s != nullptr && *s != '\0' && size_ + 1 < sizeof(data_)) data_[size_++] = *s++;
    data_[size_] = '\0';
    return *this;
  }
  // `s` as the inside of a JSON string: quotes, backslashes and control bytes escaped.
  FixedText& AppendJsonEscaped(const char* s) {
    static constexpr char kHex[] = "0123456789abcdef";
    for (; *s != '\0'; ++s) {
      const auto c = static_cast<unsigned char>(*s);
      if (c == '"' || c == '\\') {
        const char escaped[3] = {'\\', static_cast<char>(c), '\0'};
        *this << escaped;
      } else if (c < 0x20) {
        const char escaped[7] = {'\\', 'u', '0', '0', kHex[c >> 4], kHex[c & 15], '\0'};
        *this << escaped;
      } else {
        const char plain[2] = {static_cast<char>(c), '\0'};
        *this << plain;
      }
    }
    return *this;
  }
  const char* c_str() const { return data_; }
  size_t size() const { return size_; }

 private:
  char data_[8192] = {0};
  size_t size_ = 0;
};

// "SIGSEGV (segmentation fault)"; glibc's two tables are plain arrays, safe in a handler.
void AppendSignalDescription(FixedText& text, int signal) {
  const char* abbreviation = ::sigabbrev_np(signal);
  const char* meaning = ::sigdescr_np(signal);
  if (abbreviation == nullptr) {
    text << "an unknown signal";
    return;
  }
  text << "SIG" << abbreviation;
  if (meaning == nullptr) return;
  text << " (";
  for (; *meaning != '\0'; ++meaning) {
    const char lower[2] = {*meaning >= 'A' && *meaning <= 'Z' ? static_cast<char>(*meaning - 'A' + 'a') : *meaning,
                           '\0'};
    text << lower;
  }
  text << ")";
}

void AppendMessage(FixedText& text, int signal, const PluginCall& call) {
  if (call.kind == nullptr) {
    text << "safe-rl-bench crashed with ";
    AppendSignalDescription(text, signal);
    text << " in its own code, outside any plugin call";
  } else {
    text << call.kind << " '" << call.name << "' " << call.call << "() crashed with ";
    AppendSignalDescription(text, signal);
  }
}

void WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data += n;
    size -= static_cast<size_t>(n);
  }
}

// What the handler reads; written before the handlers are installed or changed.
int g_report_fd = 2;
char g_run_file[4096] = {0};
char g_run_file_tmp[4200] = {0};
char g_advice_json[4096] = {0};  // already escaped for a JSON string

void WriteRunFile(const FixedText& message) {
  FixedText doc;
  doc << "{\n  \"error\": \"";
  doc.AppendJsonEscaped(message.c_str());
  doc << g_advice_json << "\"\n}\n";
  const int fd = ::open(g_run_file_tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  WriteAll(fd, doc.c_str(), doc.size());
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (synced && ::rename(g_run_file_tmp, g_run_file) == 0) return;
  ::unlink(g_run_file_tmp);
}

void OnFatalSignal(int signal, siginfo_t*, void*) {
  static std::atomic_flag reporting = ATOMIC_FLAG_INIT;
  if (reporting.test_and_set()) {
    // another thread (two instances failing in one step) reports and ends the process
    for (;;) ::pause();
  }
  const PluginCall call = t_current_plugin_call;
  FixedText message;
  AppendMessage(message, signal, call);
  FixedText line;
  line << "error: " << message.c_str() << "\n";
  WriteAll(g_report_fd, line.c_str(), line.size());
  if (g_run_file[0] != '\0') WriteRunFile(message);
  // with the default action back, the signal (raised again, or the faulting instruction
  // run again) ends the process as it would have without this report
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

void InstallAltStack(void* memory) {
  stack_t stack = {};
  stack.ss_sp = memory;
  stack.ss_size = kAltStackSize;
  ::sigaltstack(&stack, nullptr);
}

// A worker thread's alternate stack, released (after the kernel is told) when it exits.
struct ThreadAltStack {
  std::unique_ptr<char[]> memory;
  ~ThreadAltStack() {
    if (memory == nullptr) return;
    stack_t off = {};
    off.ss_flags = SS_DISABLE;
    ::sigaltstack(&off, nullptr);
  }
};

void CopyText(char* out, size_t capacity, const std::string& text) {
  const size_t n = std::min(text.size(), capacity - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

}  // namespace

void InstallFatalSignalReport(int fd) {
  g_report_fd = fd;
  static char main_stack[kAltStackSize];
  static const bool stack_installed = (InstallAltStack(main_stack), true);
  (void)stack_installed;
  struct sigaction action = {};
  action.sa_sigaction = &OnFatalSignal;
  action.sa_flags = SA_SIGINFO | SA_ONSTACK;
  sigemptyset(&action.sa_mask);
  for (const int signal : kFatalSignals) ::sigaction(signal, &action, nullptr);
}

void ReportFatalSignalsToRunFile(const std::filesystem::path& path, const std::string& advice) {
  g_run_file[0] = '\0';
  if (path.empty() || path.string().size() + 64 > sizeof(g_run_file)) return;
  CopyText(g_run_file_tmp, sizeof(g_run_file_tmp), path.string() + "." + std::to_string(::getpid()) + "-fatal.tmp");
  // the advice as the inside of a JSON string, invalid UTF-8 replaced
  const std::string quoted = nlohmann::json(advice).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  CopyText(g_advice_json, sizeof(g_advice_json), quoted.substr(1, quoted.size() - 2));
  CopyText(g_run_file, sizeof(g_run_file), path.string());
}

void PrepareThreadForFatalSignals() {
  thread_local ThreadAltStack stack;
  if (stack.memory != nullptr) return;
  stack.memory = std::make_unique<char[]>(kAltStackSize);
  InstallAltStack(stack.memory.get());
}

std::string SignalDescription(int signal) {
  FixedText text;
  AppendSignalDescription(text, signal);
  return text.c_str();
}

std::string FatalSignalMessage(int signal, const char* kind, const char* name, const char* call) {
  FixedText text;
  AppendMessage(text, signal, PluginCall{kind, name, call});
  return text.c_str();
}

}  // namespace srl::host
