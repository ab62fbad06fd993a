#include "shell.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace srl::app {

std::string ShellQuoted(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@%") ==
                                          std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string ShellCommandLine(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words) line += (line.empty() ? "" : " ") + ShellQuoted(w);
  return line;
}

std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

ShellResult RunCapturing(const std::vector<std::string>& words) {
  // standard error through a file of its own, so that the two outputs stay apart
  char err_name[] = "/tmp/srl-command-XXXXXX";
  const int err_fd = ::mkstemp(err_name);
  ShellResult result;
  if (err_fd < 0) return result;
  ::close(err_fd);
  const std::string command = ShellCommandLine(words) + " < /dev/null 2> " + ShellQuoted(err_name);
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe) {
    char buffer[4096];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) result.out.append(buffer, n);
    const int status = ::pclose(pipe);
    result.status = status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::ifstream err(err_name);
  std::ostringstream text;
  text << err.rdbuf();
  result.err = text.str();
  std::remove(err_name);
  return result;
}

}  // namespace srl::app
