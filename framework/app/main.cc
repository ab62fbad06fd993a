// safe-rl-bench: trains and compares safe RL algorithm plugins on environment plugins.
#include "cli.h"

int main(int argc, char** argv) { return srl::app::RunCli(argc, argv); }
