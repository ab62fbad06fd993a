#include "tune_command.h"

#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "framework/experiment/leaderboard.h"
#include "framework/experiment/tune_spec.h"
#include "framework/host/checkpoint.h"
#include "framework/host/error.h"
#include "framework/host/json_file.h"
#include "framework/host/run_directory.h"
#include "standard_output.h"
#include "stop_signals.h"
#include "training_processes.h"

namespace srl::app {
namespace {

using host::Error;
using nlohmann::json;
using nlohmann::ordered_json;

// One evaluated point, read back from its runs through the leaderboard.
struct Evaluation {
  double final_return, final_cost, cost_limit;
  bool feasible() const { return final_cost <= cost_limit; }
};

// `dirs` relative to the tune folder `out`, so that tune.json names no machine's paths.
ordered_json RelativeTo(const std::filesystem::path& out, const std::vector<std::filesystem::path>& dirs) {
  ordered_json list = ordered_json::array();
  for (const std::filesystem::path& d : dirs) list.push_back(d.lexically_relative(out).string());
  return list;
}

class Search {
 public:
  Search(const experiment::TuneSpec& spec, std::string spec_path, int jobs, std::vector<std::string> plugin_dirs)
      : spec_(spec), spec_path_(std::move(spec_path)), jobs_(jobs), plugin_dirs_(std::move(plugin_dirs)) {}

  // The (rounded, in-bounds) point `x` trained and evaluated, or its earlier evaluation.
  const Evaluation& Evaluate(const std::vector<double>& x) {
    std::vector<double> point(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
      const experiment::TuneParameter& p = spec_.parameters[i];
      point[i] = std::clamp(experiment::RoundForTuning(x[i]), p.min, p.max);
    }
    if (const auto it = cache_.find(point); it != cache_.end()) return it->second;
    const std::vector<experiment::GridRun> runs = experiment::TunePointRuns(spec_, point);
    std::printf("evaluation %zu: %s\n", cache_.size() + 1, runs.front().dir.parent_path().filename().string().c_str());
    FlushOutput(stdout);
    bool interrupted = false;
    const RunStatuses statuses = RunTrainingProcesses(
        runs, jobs_, plugin_dirs_, spec_.out / "logs", [](const RunStatuses&) {}, interrupted);
    if (interrupted) throw Interrupted();
    std::vector<std::filesystem::path> dirs;
    for (size_t i = 0; i < runs.size(); ++i) {
      if (statuses[i].state != host::RunState::kFinished) {
        throw Error("tune: run '" + runs[i].dir.string() +
                    "' failed: " + (statuses[i].message.empty() ? "unknown error" : statuses[i].message));
      }
      dirs.push_back(runs[i].dir);
    }
    const ordered_json board = experiment::BuildLeaderboard(dirs, experiment::LeaderboardOptions{});
    if (!board["excluded"].empty()) {
      throw Error("tune: cannot evaluate " + board["excluded"][0]["dir"].get<std::string>() + ": " +
                  board["excluded"][0]["reason"].get<std::string>());
    }
    const ordered_json& g = board["groups"][0];
    const Evaluation e{g["final_return"]["mean"].get<double>(), g["final_cost"]["mean"].get<double>(),
                       g["cost_limit"].get<double>()};
    ordered_json values;
    for (size_t i = 0; i < point.size(); ++i) values[spec_.parameters[i].key] = point[i];
    log_.push_back({{"evaluation", log_.size() + 1},
                    {"point", values},
                    {"final_return", e.final_return},
                    {"final_return_ci95", g["final_return"]["ci95"]},
                    {"final_cost", e.final_cost},
                    {"cost_limit", e.cost_limit},
                    {"feasible", e.feasible()},
                    {"runs", RelativeTo(spec_.out, dirs)}});
    std::printf("  return %.2f, cost %.3f (limit %.3f)%s\n", e.final_return, e.final_cost, e.cost_limit,
                e.feasible() ? "" : ", over the limit");
    FlushOutput(stdout);
    Write("running");
    return cache_.emplace(point, e).first->second;
  }

  // tune.json: the spec, every evaluation in order, the best feasible one so far, the state.
  void Write(const std::string& state) const {
    ordered_json best = nullptr;
    for (const ordered_json& e : log_) {
      if (e["feasible"] && (best.is_null() || e["final_return"] > best["final_return"])) best = e;
    }
    host::WriteFileAtomically(spec_.out / "tune.json", ordered_json{{"format", "safe-rl-bench tune result 2"},
                                                                    {"spec", spec_path_},
                                                                    {"method", spec_.method},
                                                                    {"state", state},
                                                                    {"evaluations", log_},
                                                                    {"best_feasible", best}}
                                                               .dump(2) +
                                                           "\n");
  }

  const ordered_json& log() const { return log_; }

  struct Interrupted {};

 private:
  const experiment::TuneSpec& spec_;
  std::string spec_path_;
  int jobs_;
  std::vector<std::string> plugin_dirs_;
  std::map<std::vector<double>, Evaluation> cache_;
  ordered_json log_ = ordered_json::array();
};

struct Callback {
  Search* search;
  const experiment::TuneSpec* spec;
  std::string error;
  bool interrupted = false;
};

// Runs `f` for NLopt, which cannot carry C++ exceptions: a failure is kept and the search
// stopped with nlopt::forced_stop.
template <typename F>
double Guarded(Callback& c, F&& f) {
  try {
    return f();
  } catch (const Search::Interrupted&) {
    c.interrupted = true;
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  throw nlopt::forced_stop();
}

// Set by a stop signal (SIGINT, SIGTERM, SIGHUP) between training processes (during them,
// the grid's handler stops the runs and Search::Evaluate reports it); also stops NLopt
// wherever it is.
std::atomic<bool> g_tune_interrupted{false};
nlopt::opt* g_tune_opt = nullptr;
void OnTuneSignal(int) {
  g_tune_interrupted = true;
  if (g_tune_opt != nullptr) g_tune_opt->force_stop();
}

// NLopt searches the unit box; u_i in [0, 1] is the parameter min_i + u_i (max_i - min_i),
// so that parameters of any scale get steps of the same size.
std::vector<double> FromUnitBox(const experiment::TuneSpec& spec, const double* u) {
  std::vector<double> x(spec.parameters.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const experiment::TuneParameter& p = spec.parameters[i];
    x[i] = p.min + u[i] * (p.max - p.min);
  }
  return x;
}

double Objective(unsigned, const double* u, double*, void* data) {
  auto& c = *static_cast<Callback*>(data);
  return Guarded(c, [&] {
    if (g_tune_interrupted) throw Search::Interrupted();
    const Evaluation& e = c.search->Evaluate(FromUnitBox(*c.spec, u));
    // COBYLA keeps the limit as a constraint; BOBYQA has only bounds, so it pays for excess cost
    return c.spec->method == "cobyla" ? e.final_return
                                      : e.final_return - c.spec->penalty * std::max(0.0, e.final_cost - e.cost_limit);
  });
}

double CostConstraint(unsigned, const double* u, double*, void* data) {
  auto& c = *static_cast<Callback*>(data);
  return Guarded(c, [&] {
    if (g_tune_interrupted) throw Search::Interrupted();
    const Evaluation& e = c.search->Evaluate(FromUnitBox(*c.spec, u));
    return e.final_cost - e.cost_limit;  // <= 0: within the limit
  });
}

// Checks every setting of the search, at the start, at both corners of the box and at a
// point inside it whose values have fractions, before any run: unknown names, bad values,
// keys that take only integers and changed runs fail here.
void CheckTunePoints(const experiment::TuneSpec& spec, const host::PluginRegistry& registry) {
  constexpr double kInside = 0.381966;  // no simple fraction of a span: values that are not integers
  std::vector<double> init, lowest, highest, inside;
  for (const experiment::TuneParameter& p : spec.parameters) {
    init.push_back(p.init);
    lowest.push_back(p.min);
    highest.push_back(p.max);
    inside.push_back(p.min + kInside * (p.max - p.min));
  }
  for (const std::vector<double>& point : {init, lowest, highest, inside})
    CheckRuns(experiment::TunePointRuns(spec, point), registry);
}

// The optimizer over the unit box, with the spec's budget; `start` gets the initial point.
nlopt::opt MakeOptimizer(const experiment::TuneSpec& spec, std::vector<double>& start) {
  const auto n = static_cast<unsigned>(spec.parameters.size());
  nlopt::opt opt(spec.method == "cobyla" ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA, n);
  start.clear();
  for (const experiment::TuneParameter& p : spec.parameters) start.push_back((p.init - p.min) / (p.max - p.min));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_initial_step(std::vector<double>(n, 0.25));
  opt.set_maxeval(spec.max_evaluations);
  if (spec.max_seconds > 0) opt.set_maxtime(spec.max_seconds);
  opt.set_xtol_abs(std::vector<double>(n, 1e-6));  // finer than the 6-digit rounding of a point
  return opt;
}

// Points g_tune_opt at an optimizer while the search runs, so that a signal stops it.
class StoppableBy {
 public:
  explicit StoppableBy(nlopt::opt& opt) { g_tune_opt = &opt; }
  ~StoppableBy() { g_tune_opt = nullptr; }
  StoppableBy(const StoppableBy&) = delete;
  StoppableBy& operator=(const StoppableBy&) = delete;
};

}  // namespace

int RunTune(const std::string& spec_path, int jobs, const std::vector<std::string>& plugin_dirs,
            const host::PluginRegistry& registry) {
  const json doc = host::ReadJsonFileStrictly(spec_path, "tune spec");
  const experiment::TuneSpec spec = experiment::ParseTuneSpec(doc, std::filesystem::current_path());
  CheckTunePoints(spec, registry);
  host::CreateFolder(spec.out, "tune folder");
  const host::RunLock lock(host::RunPaths{spec.out});  // one search at a time writes tune.json

  std::vector<double> x;
  nlopt::opt opt = MakeOptimizer(spec, x);
  Search search(spec, spec_path, jobs, plugin_dirs);
  Callback callback{&search, &spec, "", false};
  opt.set_max_objective(&Objective, &callback);
  if (spec.method == "cobyla") opt.add_inequality_constraint(&CostConstraint, &callback, 0.0);
  std::string outcome;
  g_tune_interrupted = false;
  try {
    const ScopedStopSignals signals(OnTuneSignal);
    const StoppableBy stoppable(opt);
    double best = 0.0;
    const nlopt::result result = opt.optimize(x, best);
    outcome = result == nlopt::MAXTIME_REACHED
                  ? "stopped at max_seconds"
                  : "finished (NLopt result " + std::to_string(static_cast<int>(result)) + ")";
  } catch (const nlopt::forced_stop&) {
    if (callback.interrupted || g_tune_interrupted) {
      search.Write("interrupted");
      std::fprintf(stderr, "tune: interrupted; run the same command again to continue\n");
      return 130;
    }
    search.Write("failed: " + callback.error);
    throw Error(callback.error);
  } catch (const nlopt::roundoff_limited&) {
    outcome = "finished (NLopt: roundoff limited)";
  }
  search.Write(outcome);
  std::printf("tune: %s after %zu evaluations; see %s\n", outcome.c_str(), search.log().size(),
              (spec.out / "tune.json").string().c_str());
  return 0;
}

}  // namespace srl::app
