// What the commands need of the shell: quoting a word so that sh reads it back unchanged,
// finding a program on PATH, and running a command line for its output and exit status.
#ifndef SRL_APP_SHELL_H_
#define SRL_APP_SHELL_H_

#include <string>
#include <vector>

namespace srl::app {

// `word` as sh reads it back: unchanged when it holds only characters sh takes literally,
// else in single quotes (a ' as '\'').
std::string ShellQuoted(const std::string& word);

// The words quoted and joined by spaces: one command line.
std::string ShellCommandLine(const std::vector<std::string>& words);

// The path of program `name` on PATH; "" when there is none.
std::string FindOnPath(const std::string& name);

struct ShellResult {
  int status = -1;  // the exit code; -1 when the command could not run or was killed
  std::string out, err;
};

// Runs `words` as one command (no shell syntax is interpreted in them) with standard input
// from /dev/null and returns its exit code and both outputs.
ShellResult RunCapturing(const std::vector<std::string>& words);

}  // namespace srl::app

#endif  // SRL_APP_SHELL_H_
