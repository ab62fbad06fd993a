#include "tune_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "framework/host/error.h"

namespace srl::experiment {

using host::Error;
namespace {

constexpr const char* kFormat = "safe-rl-bench tune 1";

std::string ValueText(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

double Number(const nlohmann::json& object, const char* key, const std::string& where) {
  if (!object.contains(key) || !object[key].is_number()) throw Error(where + " needs a number \"" + key + "\"");
  const double x = object[key].get<double>();
  if (!std::isfinite(x)) throw Error(where + ": \"" + key + "\" must be finite");
  return x;
}

constexpr double kMaxTuneBound = 1e9;

// The most training points a search may ask for.
constexpr int64_t kMaxEvaluations = 100000;

// True when `n` is an integer in [lo, hi], compared exactly whatever its JSON integer type.
bool IntegerIn(const nlohmann::json& n, int64_t lo, int64_t hi) {
  if (n.is_number_unsigned()) {
    return n.get<uint64_t>() <= static_cast<uint64_t>(hi) && static_cast<int64_t>(n.get<uint64_t>()) >= lo;
  }
  return n.is_number_integer() && n.get<int64_t>() >= lo && n.get<int64_t>() <= hi;
}

// The "parameters" of a tune spec: --set keys (none also fixed in `set`) with their
// search bounds and starting point.
std::vector<TuneParameter> ReadParameters(const nlohmann::json& spec, const nlohmann::json& set) {
  std::vector<TuneParameter> parameters;
  if (!spec.contains("parameters") || !spec["parameters"].is_object() || spec["parameters"].empty()) {
    throw Error("tune spec: \"parameters\" must map --set keys to {\"min\", \"max\", \"init\"}");
  }
  for (const auto& [key, bounds] : spec["parameters"].items()) {
    const std::string where = "tune spec: parameter \"" + host::Abbreviated(key) + "\"";
    if (!bounds.is_object()) throw Error(where + " must be an object {\"min\", \"max\", \"init\"}");
    for (const auto& [field, value] : bounds.items()) {
      if (field != "min" && field != "max" && field != "init")
        throw Error(where + " has unknown key \"" + host::Abbreviated(field) + "\"");
    }
    if (key == "seed") throw Error(where + ": seeds come from \"seeds\", they are not searched");
    if (set.contains(key)) throw Error(where + " is also fixed in \"set\"");
    TuneParameter p{key, Number(bounds, "min", where), Number(bounds, "max", where), Number(bounds, "init", where)};
    if (!(p.min < p.max) || p.init < p.min || p.init > p.max) {
      throw Error(where + " needs min < max and init within [min, max]");
    }
    // the search works in [0, 1] per parameter; beyond this, 6-digit points lose the span
    if (std::abs(p.min) > kMaxTuneBound || std::abs(p.max) > kMaxTuneBound) {
      throw Error(where + " has bounds [" + ValueText(p.min) + ", " + ValueText(p.max) +
                  "]; tune bounds must lie within +-1e9 (search a log-scaled key instead)");
    }
    if (RoundForTuning(p.min) == RoundForTuning(p.max)) {
      throw Error(where + " has bounds that are equal at 6 significant digits");
    }
    parameters.push_back(p);
  }
  return parameters;
}

}  // namespace

double RoundForTuning(double x) { return std::stod(ValueText(x)); }

TuneSpec ParseTuneSpec(const nlohmann::json& spec, const std::filesystem::path& base) {
  if (!spec.is_object()) throw Error("tune spec must be a JSON object");
  if (!spec.contains("format") || spec["format"] != kFormat)
    throw Error(std::string("tune spec: \"format\" must be \"") + kFormat + "\"");
  static const char* const kKnown[] = {"format", "description",     "out",         "algo",
                                       "env",    "seeds",           "set",         "parameters",
                                       "method", "max_evaluations", "max_seconds", "penalty"};
  for (const auto& [k, v] : spec.items()) {
    if (std::find(std::begin(kKnown), std::end(kKnown), k) == std::end(kKnown)) {
      throw Error("tune spec has unknown key \"" + host::Abbreviated(k) + "\"");
    }
  }
  TuneSpec t;
  for (const char* key : {"out", "algo", "env"}) {
    if (!spec.contains(key) || !spec[key].is_string() || spec[key].get<std::string>().empty())
      throw Error(std::string("tune spec needs a non-empty string \"") + key + "\"");
  }
  const std::filesystem::path out = spec["out"].get<std::string>();
  t.out = out.is_absolute() ? out : base / out;
  t.algo = spec["algo"].get<std::string>();
  t.env = spec["env"].get<std::string>();
  t.seeds = ReadSeeds(spec.value("seeds", nlohmann::json()), "tune spec", "tune spec: \"seeds\"");
  t.set = spec.value("set", nlohmann::json::object());
  if (!t.set.is_object()) throw Error("tune spec: \"set\" must be an object of --set keys");
  if (t.set.contains("seed")) throw Error("tune spec: \"seed\" comes from \"seeds\", not \"set\"");
  t.parameters = ReadParameters(spec, t.set);
  const nlohmann::json method = spec.value("method", nlohmann::json("cobyla"));
  if (method != "cobyla" && method != "bobyqa") throw Error("tune spec: \"method\" must be \"cobyla\" or \"bobyqa\"");
  t.method = method.get<std::string>();
  if (t.method == "bobyqa" && t.parameters.size() < 2) {
    throw Error("tune spec: bobyqa needs at least 2 parameters; use cobyla for one");
  }
  if (spec.contains("max_evaluations")) {
    if (!IntegerIn(spec["max_evaluations"], 1, kMaxEvaluations)) {
      throw Error("tune spec: \"max_evaluations\" must be an integer from 1 to " + std::to_string(kMaxEvaluations));
    }
    t.max_evaluations = spec["max_evaluations"].get<int>();
  }
  // each evaluation trains every seed: bounded as a grid's runs are
  const uint64_t runs = static_cast<uint64_t>(t.max_evaluations) * t.seeds.size();
  if (runs > static_cast<uint64_t>(kMaxGridRuns)) {
    throw Error("tune spec: " + std::to_string(t.max_evaluations) + " evaluations of " +
                std::to_string(t.seeds.size()) + " seeds make " + std::to_string(runs) +
                " runs; a search has at most " + std::to_string(kMaxGridRuns));
  }
  if (spec.contains("penalty")) {
    t.penalty = Number(spec, "penalty", "tune spec");
    if (t.penalty < 0)
      throw Error("tune spec: \"penalty\" must not be negative (it is subtracted per unit of excess cost)");
  }
  if (spec.contains("max_seconds")) {
    t.max_seconds = Number(spec, "max_seconds", "tune spec");
    if (!(t.max_seconds > 0)) throw Error("tune spec: \"max_seconds\" must be positive");
  }
  return t;
}

std::vector<GridRun> TunePointRuns(const TuneSpec& spec, const std::vector<double>& values) {
  std::string label;
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    label += (i ? "_" : "") + spec.parameters[i].key + "=" + ValueText(values[i]);
  }
  std::vector<GridRun> runs;
  for (uint64_t seed : spec.seeds) {
    GridRun run;
    run.algo = spec.algo;
    run.env = spec.env;
    run.seed = seed;
    for (const auto& [k, v] : spec.set.items()) run.sets.emplace_back(k, v);
    for (size_t i = 0; i < spec.parameters.size(); ++i) run.sets.emplace_back(spec.parameters[i].key, values[i]);
    run.name = label + "/seed-" + std::to_string(seed);
    run.dir = spec.out / label / ("seed-" + std::to_string(seed));
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace srl::experiment
