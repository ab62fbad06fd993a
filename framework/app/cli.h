// The safe-rl-bench command line: train (and its short form), list, describe, grid, tune, leaderboard.
#ifndef SRL_APP_CLI_H_
#define SRL_APP_CLI_H_

namespace srl::app {

// Runs the command line; returns the process exit code (0 ok, 1 error, 2 usage,
// 128 + signal when interrupted by SIGINT, SIGTERM or SIGHUP).
int RunCli(int argc, char** argv);

}  // namespace srl::app

#endif  // SRL_APP_CLI_H_
