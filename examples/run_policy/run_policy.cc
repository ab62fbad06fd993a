// Runs a policy exported by `safe-rl-bench export` outside the framework: reads raw
// observations from standard input (whitespace-separated, obs_size numbers each) and
// prints each one's deterministic action on a line, as hexadecimal floats so that the
// values are exact. Needs srl/policy.h and a C++20 compiler, nothing else:
//   g++ -std=c++20 -O2 -I PREFIX/include run_policy.cc -o run_policy
//   ./run_policy policy.json < observations.txt
#include <cstdio>
#include <exception>
#include <vector>

#include "srl/policy.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: run_policy POLICY.json < OBSERVATIONS\n");
    return 2;
  }
  try {
    const srl::exported::Policy policy = srl::exported::Load(argv[1]);
    std::vector<double> obs(static_cast<size_t>(policy.obs_size)), action(static_cast<size_t>(policy.action_dim()));
    while (true) {
      for (size_t i = 0; i < obs.size(); ++i) {
        if (std::scanf("%lf", &obs[i]) != 1) {
          if (i == 0) return 0;  // the end of the input
          std::fprintf(stderr, "error: an observation has %zu of %zu values\n", i, obs.size());
          return 1;
        }
      }
      policy.Act(obs.data(), action.data());
      for (size_t d = 0; d < action.size(); ++d) std::printf(d ? " %a" : "%a", action[d]);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
