// Hyperparameter searches: a JSON spec ("safe-rl-bench tune 1") naming one algorithm, one
// environment, seeds, fixed overrides and bounded parameters. Each point the search evaluates
// is rounded to 6 significant digits and trained as ordinary runs in
//   <out>/<key>=<value>_<key>=<value>.../seed-<s>
// so a repeated or interrupted search finds its finished points on disk.
#ifndef SRL_EXPERIMENT_TUNE_SPEC_H_
#define SRL_EXPERIMENT_TUNE_SPEC_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grid_spec.h"

namespace srl::experiment {

struct TuneParameter {
  std::string key;  // a --set key, e.g. algo.lambda
  double min, max, init;
};

struct TuneSpec {
  std::string algo, env;
  std::vector<uint64_t> seeds;
  nlohmann::json set = nlohmann::json::object();  // fixed --set overrides
  std::vector<TuneParameter> parameters;          // in key order
  std::string method;                             // "cobyla" or "bobyqa"
  int max_evaluations = 20;
  double max_seconds = 0;  // wall-clock budget of the search (0: none)
  double penalty = 10.0;   // bobyqa: return lost per unit of final cost above the limit
  std::filesystem::path out;
};

// Parses a spec; throws Error naming the problem. Relative `out` is taken from `base`.
TuneSpec ParseTuneSpec(const nlohmann::json& spec, const std::filesystem::path& base);

// `x` rounded to 6 significant digits, as the search evaluates it.
double RoundForTuning(double x);

// The runs that evaluate the (already rounded) point `values`, one per seed.
std::vector<GridRun> TunePointRuns(const TuneSpec& spec, const std::vector<double>& values);

}  // namespace srl::experiment

#endif  // SRL_EXPERIMENT_TUNE_SPEC_H_
