#include "cli.h"

#include <unistd.h>
#include <algorithm>

#include <CLI/CLI.hpp>
#include <atomic>
#include <climits>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "check_command.h"
#include "eval_command.h"
#include "export_command.h"
#include "framework/experiment/leaderboard.h"
#include "framework/host/checkpoint.h"
#include "framework/host/config_schema.h"
#include "framework/host/env_instance.h"
#include "framework/host/error.h"
#include "framework/host/fatal_signal.h"
#include "framework/host/host_config.h"
#include "framework/host/json_file.h"
#include "framework/host/machine.h"
#include "framework/host/plugin_registry.h"
#include "framework/host/run_directory.h"
#include "framework/host/run_setup.h"
#include "framework/host/suggest.h"
#include "framework/host/trainer.h"
#include "grid_command.h"
#include "grid_status_command.h"
#include "progress_display.h"
#include "render_command.h"
#include "shell.h"
#include "standard_output.h"
#include "stop_signals.h"
#include "training_processes.h"
#include "tune_command.h"

#include "srl_commit.h"

namespace srl::app {
namespace {

using host::Error;
using nlohmann::json;

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};

void OnSignal(int signal) {
  g_signal.store(signal);
  g_interrupted.store(true);
  // a second signal ends the process at once
  for (const int stop : kStopSignals) std::signal(stop, SIG_DFL);
}

struct TrainArgs {
  std::string algo, env, config_file, out, resume;
  std::vector<std::string> sets;
  std::string seed, iterations;              // exact integers, range-checked by the host schema
  std::string stop_after, trace_iterations;  // checked by StopAfter and UserConfig
};

// One integer option, exactly (its range is checked where it is used).
json IntegerOption(const std::string& option, const std::string& text) {
  json value;
  if (!host::StrictJsonProblem(text, value).empty() || !value.is_number_integer()) {
    throw Error(option + " '" + host::Abbreviated(text) + "' is not an integer");
  }
  return value;
}

// A comma-separated list of integers, every item present ("1,,2" is refused).
json IntegerList(const std::string& option, const std::string& text) {
  json list = json::array();
  size_t start = 0;
  while (true) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    if (item.empty()) {
      throw Error(option + " '" + host::Abbreviated(text) + "': item " + std::to_string(list.size() + 1) + " is empty");
    }
    list.push_back(IntegerOption(option, item));
    if (end == text.size()) return list;
    start = end + 1;
  }
}

// --stop-after: -1 when not given.
int64_t StopAfter(const std::string& text) {
  if (text.empty()) return -1;
  const json n = IntegerOption("--stop-after", text);
  const bool positive =
      n.is_number_unsigned() ? n.get<uint64_t>() - 1 < static_cast<uint64_t>(INT64_MAX) : n.get<int64_t>() >= 1;
  if (!positive) {
    throw Error("--stop-after '" + host::Abbreviated(text) + "' must be a positive integer");
  }
  return n.get<int64_t>();
}

// The user's configuration: --config file, then --set, then --seed/--iterations.
// Puts each --set KEY=VALUE into `user` (VALUE read as JSON, else as a string).
void ApplySets(const std::vector<std::string>& sets, json& user) {
  for (const std::string& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set '" + host::Abbreviated(s) + "' is not key=value");
    const std::string key = s.substr(0, eq);
    try {
      if (const std::optional<size_t> bad = host::InvalidUtf8Offset(key)) {
        throw Error("the key is not valid UTF-8 (byte " + std::to_string(*bad) + ")");
      }
      host::ApplySetting(user, key, host::ParseSetValue(std::string_view(s).substr(eq + 1)));
    } catch (const Error& e) {
      throw Error("--set '" + host::Abbreviated(s) + "': " + e.what());
    }
  }
}

json UserConfig(const TrainArgs& a) {
  json user = json::object();
  if (!a.config_file.empty()) {
    user = host::ReadJsonFileStrictly(a.config_file, "--config");
    if (!user.is_object()) throw Error("--config '" + a.config_file + "' must hold a JSON object");
  }
  ApplySets(a.sets, user);
  // --seed and --iterations: exact integers, range-checked with the other host keys
  for (const auto& [option, key, text] :
       {std::tuple{"--seed", "seed", &a.seed}, std::tuple{"--iterations", "iterations", &a.iterations}}) {
    if (!text->empty()) user[key] = IntegerOption(option, *text);
  }
  if (!a.trace_iterations.empty()) user["trace_iterations"] = IntegerList("--trace-iterations", a.trace_iterations);
  return user;
}

int Train(const TrainArgs& a, const std::vector<std::string>& plugin_dirs, const host::PluginRegistry& registry) {
  const int64_t stop_after = StopAfter(a.stop_after);  // refused before anything is written
  std::unique_ptr<host::Trainer> trainer;
  host::RunPaths paths;
  if (!a.resume.empty()) {
    if (!a.algo.empty() || !a.env.empty() || !a.config_file.empty() || !a.out.empty() || !a.sets.empty() ||
        !a.seed.empty() || !a.iterations.empty() || !a.trace_iterations.empty()) {
      throw Error(
          "--resume continues a run exactly as its config.json says; drop --algo, --env, --config, "
          "--set, --seed, --iterations, --trace-iterations and --out");
    }
    paths.root = a.resume;
    host::CheckResumable(paths);
    if (std::filesystem::exists(paths.summary())) {
      std::fprintf(stderr, "run '%s' is already finished (it has summary.json); nothing to do\n", a.resume.c_str());
      return 0;
    }
    host::RunConfigFile recorded;
    try {
      recorded = host::ReadRunConfig(paths.config());
    } catch (const host::RunFileError& e) {
      throw Error("cannot resume '" + a.resume + "': " + e.what());
    }
    if (!recorded.build.is_null() && recorded.build != host::BuildDescription()) {
      std::fprintf(stderr,
                   "note: '%s' was started by another build (%s); the iterations from here on may round "
                   "differently from an uninterrupted run\n",
                   a.resume.c_str(), host::AbbreviatedJson(recorded.build).c_str());
    }
    trainer = std::make_unique<host::Trainer>(host::ResolveRecordedRunSetup(registry, recorded), paths);
    trainer->Resume();
  } else {
    if (a.algo.empty() || a.env.empty()) throw Error("train needs --algo and --env (or --resume DIR)");
    const host::RunSetup setup = host::ResolveRunSetup(registry, a.algo, a.env, UserConfig(a));
    paths.root = a.out.empty()
                     ? host::DefaultRunDirectory("runs", setup.env.component->name, setup.algo.component->name,
                                                 setup.host.at("seed").get<uint64_t>())
                     : std::filesystem::path(a.out);
    host::CheckCreatable(paths.root);
    trainer = std::make_unique<host::Trainer>(setup, paths);
    trainer->Start();
  }
  std::fprintf(stderr, "run directory: %s\n", paths.root.string().c_str());
  std::string resume = "safe-rl-bench train --resume '" + paths.root.string() + "'";
  for (const std::string& dir : plugin_dirs) resume += " --plugin-dir '" + dir + "'";
  // a plugin that crashes the process still leaves error.json saying where
  host::ReportFatalSignalsToRunFile(paths.error(), "; the run is resumable from its last checkpoint: " + resume);

  // SA_RESTART: a signal that comes while the progress is written to a pipe must not fail the write
  const ScopedStopSignals stop_signals(OnSignal, SA_RESTART);
  StopWithParentGrid();
  ProgressDisplay display(stdout, ::isatty(STDOUT_FILENO) != 0);
  host::Trainer::Outcome outcome;
  try {
    outcome = trainer->Run(
        stop_after, [&](const host::IterationReport& r) { display.Show(r); }, &g_interrupted);
  } catch (const std::exception& e) {
    // the run stays resumable from its last checkpoint; record why it stopped
    host::WriteRunError(paths.error(), e.what());
    throw;
  }
  if (outcome == host::Trainer::Outcome::kStopped) {
    std::fprintf(stderr, "stopped; continue with: %s\n", resume.c_str());
    // the shell convention: 128 + the signal's number
    return g_interrupted.load() ? 128 + g_signal.load() : 0;
  }
  std::fprintf(stderr, "finished: %s\n", paths.summary().string().c_str());
  return 0;
}

int Leaderboard(const std::vector<std::string>& roots, const std::string& out, const std::string& format,
                const experiment::LeaderboardOptions& options) {
  const std::vector<std::filesystem::path> dirs =
      experiment::FindRunDirectories(std::vector<std::filesystem::path>(roots.begin(), roots.end()));
  if (!out.empty()) {
    for (const std::filesystem::path& dir : dirs) host::RefuseRunFileAsOutput(out, dir, "-o");
  }
  const nlohmann::ordered_json board = experiment::BuildLeaderboard(dirs, options);
  for (const auto& e : board["excluded"]) {
    std::fprintf(stderr, "left out %s: %s\n", e["dir"].get<std::string>().c_str(),
                 e["reason"].get<std::string>().c_str());
  }
  const std::string text = format == "md" ? experiment::LeaderboardMarkdown(board) : board.dump(2) + "\n";
  if (out.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    host::WriteFileAtomically(out, text);
    std::fprintf(stderr, "wrote %s: %zu groups from %zu run directories\n", out.c_str(), board["groups"].size(),
                 dirs.size());
  }
  return 0;
}

int List(const host::PluginRegistry& registry) {
  if (registry.plugins().empty()) std::printf("no plugins found\n");
  for (const host::LoadedPlugin& p : registry.plugins()) {
    std::printf("%-11s %-16s %-8s ABI %u.%u  %s\n", p.info->kind == SRL_KIND_ALGORITHM ? "algorithm" : "environment",
                p.info->name, p.info->version, p.info->abi_major, p.info->abi_minor, p.path.string().c_str());
    for (uint32_t i = 0; i < p.info->num_components; ++i) {
      const srl_component& c = p.info->components[i];
      const std::string shared =
          !p.rivals.empty() ? "  [not used: another library claims the plugin name '" + std::string(p.info->name) + "']"
          : p.shared[i]     ? "  [also in another plugin: name it " + std::string(p.info->name) + ":" + c.name + "]"
                            : "";
      std::printf("    %-16s %s%s\n", c.name, c.description ? c.description : "", shared.c_str());
    }
  }
  for (const std::string& problem : registry.problems()) std::fprintf(stderr, "warning: %s\n", problem.c_str());
  return 0;
}

void PrintSchema(const json& schema) {
  for (const auto& [key, spec] : schema.items()) {
    std::string range;
    if (spec.contains("min") || spec.contains("max")) {
      range = "[" + (spec.contains("min") ? spec["min"].dump() : "") + ", " +
              (spec.contains("max") ? spec["max"].dump() : "") + "]";
    }
    if (spec.contains("choices")) range = spec["choices"].dump();
    std::printf("  %-22s %-13s %-12s %-16s %s\n", key.c_str(), spec["type"].get<std::string>().c_str(),
                spec["default"].dump().c_str(), range.c_str(), spec.value("doc", "").c_str());
  }
}

// An environment's spec under its default settings, in one line; or why there is none (an
// environment may need settings to be created at all).
std::string SpecLine(const host::ComponentRef& ref, const json& schema) {
  std::unique_ptr<host::EnvInstance> env;
  try {
    env = std::make_unique<host::EnvInstance>(ref, host::ResolveConfig(schema, json::object(), ref.component->name));
  } catch (const host::Error& e) {
    return std::string("spec with the defaults: none (") + e.what() + ")";
  }
  const srl_env_spec& s = env->spec();
  const std::string obs = host::OneHotObservations(s) ? "one-hot over " + std::to_string(s.obs_dim) + " states"
                                                      : std::to_string(s.obs_dim) + " values";
  const std::string actions = s.action_kind == SRL_SPACE_BOX ? "box of " + std::to_string(s.action_dim)
                                                             : "discrete, " + std::to_string(s.num_actions);
  char limits[96];
  std::snprintf(limits, sizeof limits, "cost limit %g at gamma_c %g", s.default_cost_limit, s.default_cost_gamma);
  return "spec with the defaults: observations " + obs + "; actions " + actions + "; time limit " +
         std::to_string(s.time_limit) + "; " + limits + "; cost '" + host::CostLabel(s) + "'";
}

int Describe(const std::string& name, bool as_json, const host::PluginRegistry& registry) {
  json schema;
  std::string title;
  if (name == "host") {
    schema = host::HostSchema();
    title = "host pipeline settings (plain keys: --set key=value)";
  } else {
    const host::ComponentRef ref = registry.FindAnyKind(name);
    const std::string scope = ref.plugin->info->kind == SRL_KIND_ALGORITHM ? "algo" : "env";
    schema = host::ParseSchema(ref.component->config_schema, name);
    title = std::string(scope == "algo" ? "algorithm" : "environment") + " '" + name + "' from " +
            ref.plugin->info->name + " " + ref.plugin->info->version + " (" + ref.plugin->path.string() +
            "): " + (ref.component->description ? ref.component->description : "") + "\nsettings: --set " + scope +
            ".key=value";
    if (scope == "env") title += "\n" + SpecLine(ref, schema);
  }
  if (as_json) {
    std::printf("%s\n", schema.dump(2).c_str());
    return 0;
  }
  std::printf("%s\n", title.c_str());
  std::printf("  %-22s %-13s %-12s %-16s %s\n", "key", "type", "default", "range", "doc");
  PrintSchema(schema);
  return 0;
}

// "safe-rl-bench 1.2.0 (plugin ABI 1.2, commit 0123456789ab)".
std::string VersionText() {
  return std::string("safe-rl-bench ") + SRL_VERSION + " (plugin ABI " + std::to_string(SRL_ABI_VERSION_MAJOR) + "." +
         std::to_string(SRL_ABI_VERSION_MINOR) + ", commit " + SRL_HOST_COMMIT + ")";
}

constexpr const char* kCommands[] = {"train",  "list",   "describe",    "check", "eval",
                                     "render", "export", "leaderboard", "grid",  "tune"};

bool IsCommand(const std::string& word) {
  return std::find(std::begin(kCommands), std::end(kCommands), word) != std::end(kCommands);
}

// The first word that is neither an option nor the folder of --plugin-dir: the command
// the user meant; empty when there is none.
std::string FirstWord(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--plugin-dir") {
      ++i;
    } else if (args[i].rfind('-', 0) != 0) {
      return args[i];
    }
  }
  return "";
}

// Refuses an option given an empty value (`--out ''`), which would otherwise read as absent.
const CLI::Validator kNonEmpty([](const std::string& value) { return value.empty() ? "the value is empty" : ""; }, "",
                               "non-empty");

void RefuseEmptyValues(CLI::App& command) {
  for (CLI::Option* option : command.get_options()) {
    if (option->get_type_size() != 0) option->check(kNonEmpty);
  }
}

// Why an argument is refused before parsing: one that no path, name or number can be as long
// as (PATH_MAX bytes: the system refuses a path that long), which a message quoting it whole
// would bury; "" when none is. A --set value is JSON, checked and quoted by its own rules.
std::string OverlongArgument(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const bool setting = args[i].rfind("--set=", 0) == 0 || (i > 0 && args[i - 1] == "--set");
    if (!setting && args[i].size() >= PATH_MAX) {
      return "argument " + std::to_string(i + 1) + " '" + host::Abbreviated(args[i]) +
             "' is longer than any path or name can be (" + std::to_string(PATH_MAX) + " bytes)";
    }
  }
  return "";
}

// `safe-rl-bench --algo A --env E ...` is short for `safe-rl-bench train ...`.
std::vector<std::string> WithImplicitTrain(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& s : args) {
    if (IsCommand(s)) return args;
  }
  for (const std::string& s : args) {
    if (s.rfind("--algo", 0) == 0 || s.rfind("--env", 0) == 0 || s.rfind("--resume", 0) == 0) {
      args.insert(args.begin(), "train");
      return args;
    }
  }
  return args;
}

struct DescribeArgs {
  std::string name;
  bool json = false;
};

struct GridArgs {
  GridRequest request;
  GridStatusRequest status;
  std::filesystem::path cancel_out;
  std::string status_format = "text";
};

struct LeaderboardArgs {
  std::vector<std::string> roots;
  std::string out, format = "json";
  experiment::LeaderboardOptions options;
};

struct TuneArgs {
  std::string spec;
  int jobs = 1;
};

struct CheckArgs {
  std::string plugin;
  std::vector<std::string> sets;
};

struct EvalArgs {
  EvalRequest request;
  std::string seed;  // exact, checked by IntegerOption
  std::vector<std::string> sets;
};

struct ExportArgs {
  std::string run, checkpoint = "latest", out;
};

struct RenderArgs {
  RenderRequest request;
  std::vector<std::string> sets;
};

// Every command's arguments, as the parser fills them.
struct Arguments {
  std::vector<std::string> plugin_dirs;
  TrainArgs train;
  DescribeArgs describe;
  GridArgs grid;
  LeaderboardArgs leaderboard;
  TuneArgs tune;
  CheckArgs check;
  EvalArgs eval;
  ExportArgs export_;
  RenderArgs render;
};

void AddTrainCommand(CLI::App& app, TrainArgs& t) {
  CLI::App* train = app.add_subcommand("train", "train an algorithm on an environment and write a run directory");
  train->add_option("--algo", t.algo, "algorithm name (see `list`)");
  train->add_option("--env", t.env, "environment name (see `list`)");
  train->add_option("--seed", t.seed, "run seed (host key seed)");
  train->add_option("--iterations", t.iterations, "number of iterations K (host key iterations)");
  train->add_option("--trace-iterations", t.trace_iterations,
                    "iterations whose per-timestep metrics go to traces/ (e.g. 10,50,100)");
  train->add_option("--set", t.sets, "key=value: host key, algo.key or env.key (repeatable)");
  train->add_option("--config", t.config_file, "JSON file: host keys, \"algo\": {...}, \"env\": {...}");
  train->add_option("--out", t.out, "run directory (default runs/<env>/<algo>/seed-<seed>)");
  train->add_option("--resume", t.resume, "continue the run in this directory from its last checkpoint");
  train->add_option("--stop-after", t.stop_after, "stop (resumably) after this many iterations of this call");
  RefuseEmptyValues(*train);
}

void AddPluginCommands(CLI::App& app, DescribeArgs& d, CheckArgs& c) {
  app.add_subcommand("list", "list the plugins found, their versions and files");
  CLI::App* check = app.add_subcommand("check", "run the conformance checks on one plugin library");
  check->add_option("plugin", c.plugin, "the plugin's shared library")->required();
  check->add_option("--set", c.sets, "key=value: a setting of every component instead of its default (repeatable)");
  RefuseEmptyValues(*check);
  CLI::App* describe = app.add_subcommand("describe", "show the configuration schema of a plugin or of the host");
  describe->add_option("name", d.name, "algorithm, environment, or 'host'")->required();
  describe->add_flag("--json", d.json, "print the schema as JSON");
}

void AddPolicyCommands(CLI::App& app, EvalArgs& e, ExportArgs& x, RenderArgs& v) {
  CLI::App* eval = app.add_subcommand("eval", "run full episodes of a run's trained policy; write RUN/eval/NAME.json");
  eval->add_option("run", e.request.run, "the run directory")->required();
  eval->add_option("--episodes", e.request.episodes, "episodes to run (default 10)")->check(CLI::Range(1, 1000000));
  eval->add_option("--mode", e.request.mode, "mean (deterministic, default) or sample")
      ->check(CLI::IsMember({"mean", "sample"}));
  eval->add_option("--seed", e.seed, "seed of the episodes (default: the run's seed)");
  eval->add_option("--checkpoint", e.request.checkpoint, "latest (default) or an iteration the run kept");
  eval->add_option("--set", e.sets, "env.key=value: evaluate under another environment setting (repeatable)");
  eval->add_option("--name", e.request.name, "file name in RUN/eval/ (default CHECKPOINT-MODE)");
  RefuseEmptyValues(*eval);

  CLI::App* render = app.add_subcommand("render", "record a video of a run's trained policy (MuJoCo family, ffmpeg)");
  render->add_option("run", v.request.run, "the run directory")->required();
  render->add_option("--out", v.request.out, "the MP4 file to write; per-step figures go to STEM.steps.csv beside it")
      ->required();
  render->add_option("--episodes", v.request.episodes, "deterministic episodes to record (default 1)")
      ->check(CLI::Range(1, 1000));
  render->add_option("--width", v.request.width, "frame width in pixels, even (default 640)")
      ->check(CLI::Range(16, 4096));
  render->add_option("--height", v.request.height, "frame height in pixels, even (default 480)")
      ->check(CLI::Range(16, 4096));
  render->add_option("--fps", v.request.fps, "frames per second of the video (default 30)")->check(CLI::Range(1, 1000));
  render->add_option("--camera", v.request.camera, "a camera of the environment (default: its tracking view)");
  render->add_option("--checkpoint", v.request.checkpoint, "latest (default) or an iteration the run kept");
  render->add_option("--set", v.sets, "env.key=value: record under another environment setting (repeatable)");
  RefuseEmptyValues(*render);

  CLI::App* exp = app.add_subcommand("export", "write a run's trained policy as policy.json (see srl/policy.h)");
  exp->add_option("run", x.run, "the run directory")->required();
  exp->add_option("--out", x.out, "the policy file to write")->required();
  exp->add_option("--checkpoint", x.checkpoint, "latest (default) or an iteration the run kept");
  RefuseEmptyValues(*exp);
}

// The settings of a command's --set that may only name env.KEY ones, as an object of env keys.
json EnvOverrides(const char* command, const std::vector<std::string>& sets) {
  json user = json::object();
  ApplySets(sets, user);
  for (const auto& [key, value] : user.items()) {
    if (key != "env")
      throw Error(std::string(command) + " --set takes env.KEY settings only ('" + host::Abbreviated(key) +
                  "' is not one)");
  }
  return user.contains("env") ? user["env"] : json::object();
}

// The eval request of the parsed arguments: --seed exact, --set only env.KEY settings.
EvalRequest MakeEvalRequest(const EvalArgs& e, const std::string& command_line) {
  EvalRequest r = e.request;
  r.command_line = command_line;
  if (!e.seed.empty()) {
    const json seed = IntegerOption("--seed", e.seed);
    if (!seed.is_number_unsigned()) throw Error("--seed '" + host::Abbreviated(e.seed) + "' must not be negative");
    r.seed = seed.get<uint64_t>();
  }
  r.env_overrides = EnvOverrides("eval", e.sets);
  return r;
}

// The command line as one shell-quoted string, for the files that record it.
std::string QuotedCommandLine(int argc, char** argv) {
  return ShellCommandLine(std::vector<std::string>(argv, argv + argc));
}

void AddExperimentCommands(CLI::App& app, GridArgs& g, LeaderboardArgs& l, TuneArgs& t) {
  CLI::App* grid = app.add_subcommand("grid", "run an experiment grid (JSON spec) as training processes or on Slurm");
  grid->add_option("spec", g.request.spec, "grid spec file (format \"safe-rl-bench grid 1\")");
  grid->add_option("--jobs", g.request.jobs, "local backend: training processes at a time")->check(CLI::Range(1, 256));
  grid->add_flag("--dry-run", g.request.dry_run, "list the runs and what would happen to each, start nothing");
  grid->add_option("--format", g.request.format, "of --dry-run: text or json")->check(CLI::IsMember({"text", "json"}));
  grid->add_option("--backend", g.request.backend, "local (default): processes here; slurm: one job array")
      ->check(CLI::IsMember({"local", "slurm"}));
  SlurmOptions& slurm = g.request.slurm;
  grid->add_option("--partition", slurm.partition, "slurm: the partition (default: the cluster's)");
  grid->add_option("--time", slurm.time, "slurm: each task's time limit, as sbatch --time takes it");
  grid->add_option("--cpus-per-run", slurm.cpus_per_run, "slurm: CPUs of each task (default 1)")
      ->check(CLI::Range(1, 1024));
  grid->add_option("--max-concurrent", slurm.max_concurrent, "slurm: tasks running at a time (--array=...%M)")
      ->check(CLI::Range(1, 100000));
  grid->add_option("--signal-seconds", slurm.signal_seconds,
                   "slurm: the stop signal this long before the time limit (default 120)")
      ->check(CLI::Range(1, 86400));
  grid->add_option("--sbatch-arg", slurm.sbatch_args, "slurm: an argument passed to sbatch as it is (repeatable)")
      ->allow_extra_args(false);
  CLI::App* status = grid->add_subcommand("status", "where each run of a grid stands (run directories, the scheduler)");
  status->add_option("out", g.status.out, "the grid folder (the spec's \"out\")")->required();
  status->add_flag("--wait", g.status.wait, "block until no run is running or pending; exit 0 if all finished");
  status->add_option("--format", g.status_format, "text or json")->check(CLI::IsMember({"text", "json"}));
  status->add_option("--interval", g.status.interval_seconds, "seconds between looks while waiting (default 5)")
      ->check(CLI::Range(0.1, 3600.0));
  CLI::App* cancel = grid->add_subcommand("cancel", "stop a grid submitted to Slurm: its runs stop resumably");
  cancel->add_option("out", g.cancel_out, "the grid folder (the spec's \"out\")")->required();

  CLI::App* leaderboard =
      app.add_subcommand("leaderboard", "aggregate finished runs into leaderboard JSON or a markdown table");
  leaderboard->add_option("runs", l.roots, "run directories, or folders searched for them")->required();
  leaderboard->add_option("-o,--output", l.out, "write here (atomically) instead of standard output");
  leaderboard->add_option("--format", l.format, "json or md")->check(CLI::IsMember({"json", "md"}));
  leaderboard->add_option("--reference", l.options.reference,
                          "compare this algorithm with every other one on the same task (gain, P(improvement))");
  leaderboard->add_option("--window", l.options.window, "final figures: mean over each seed's last W iterations")
      ->check(CLI::Range(1, 1000000));
  RefuseEmptyValues(*leaderboard);

  CLI::App* tune = app.add_subcommand("tune", "derivative-free hyperparameter search (NLopt) over ordinary runs");
  tune->add_option("spec", t.spec, "tune spec file (format \"safe-rl-bench tune 1\")")->required();
  tune->add_option("--jobs", t.jobs, "training processes at a time (the seeds of a point)")->check(CLI::Range(1, 256));
}

// Runs the command the parser chose; throws Error for a refused one.
int RunCommand(const CLI::App& app, const Arguments& a, const std::string& command_line) {
  // grid status and leaderboard read run files only: they load no plugin, so no plugin can break them
  if (app.got_subcommand("grid") && app.get_subcommand("grid")->got_subcommand("status")) {
    GridStatusRequest status = a.grid.status;
    status.json = a.grid.status_format == "json";
    return RunGridStatus(status);
  }
  if (app.got_subcommand("grid") && app.get_subcommand("grid")->got_subcommand("cancel")) {
    return CancelSlurmGrid(a.grid.cancel_out);
  }
  if (app.got_subcommand("leaderboard")) {
    return Leaderboard(a.leaderboard.roots, a.leaderboard.out, a.leaderboard.format, a.leaderboard.options);
  }
  // check loads the one library it is given and nothing from the search path
  if (app.got_subcommand("check")) {
    json config = json::object();
    ApplySets(a.check.sets, config);
    return RunCheck(a.check.plugin, config);
  }
  for (const std::string& dir : a.plugin_dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error("--plugin-dir '" + dir + "' is not a folder");
  }
  host::PluginRegistry registry;
  registry.LoadDirectories(
      host::PluginRegistry::SearchPath(std::vector<std::filesystem::path>(a.plugin_dirs.begin(), a.plugin_dirs.end())));
  if (app.got_subcommand("list")) return List(registry);
  // a library that crashed while loading is worth a word wherever it happens (list says
  // every refusal)
  for (const std::string& fault : registry.load_faults()) std::fprintf(stderr, "warning: %s\n", fault.c_str());
  if (app.got_subcommand("describe")) return Describe(a.describe.name, a.describe.json, registry);
  if (app.got_subcommand("train")) return Train(a.train, a.plugin_dirs, registry);
  if (app.got_subcommand("eval")) return RunEval(MakeEvalRequest(a.eval, command_line), registry);
  if (app.got_subcommand("export")) return RunExport(a.export_.run, a.export_.checkpoint, a.export_.out, registry);
  if (app.got_subcommand("render")) {
    RenderRequest request = a.render.request;
    request.env_overrides = EnvOverrides("render", a.render.sets);
    return RunRender(request, registry);
  }
  if (app.got_subcommand("grid")) {
    if (a.grid.request.spec.empty()) {  // a usage error, as a missing required argument is
      std::fprintf(stderr,
                   "error: grid needs a SPEC file (or: grid status OUT, grid cancel OUT); see safe-rl-bench grid "
                   "--help\n");
      return 2;
    }
    return RunGrid(a.grid.request, a.plugin_dirs, registry);
  }
  return RunTune(a.tune.spec, a.tune.jobs, a.plugin_dirs, registry);
}

// `code`, unless what the command printed could not be written (a full disk, a closed
// pipe): then an error and 1, so that a lost table or JSON never exits as a success.
int CheckedOutput(int code) {
  const std::optional<std::string> failure = StandardOutputFailure();
  if (!failure) return code;
  std::fprintf(stderr, "error: cannot write the standard output: %s\n", failure->c_str());
  return 1;
}

}  // namespace

int RunCli(int argc, char** argv) {
  CLI::App app{"safe-rl-bench: safe reinforcement learning algorithms compared under one pipeline"};
  app.require_subcommand(1);
  app.fallthrough();
  Arguments a;
  app.add_option("--plugin-dir", a.plugin_dirs, "extra folder to search for plugins (repeatable)");
  app.set_version_flag("--version", VersionText());
  AddTrainCommand(app, a.train);
  AddPluginCommands(app, a.describe, a.check);
  AddPolicyCommands(app, a.eval, a.export_, a.render);
  AddExperimentCommands(app, a.grid, a.leaderboard, a.tune);

  if (const std::string overlong = OverlongArgument(std::vector<std::string>(argv + 1, argv + argc));
      !overlong.empty()) {
    std::fprintf(stderr, "error: %s\n", overlong.c_str());
    return 2;
  }
  std::vector<std::string> args = WithImplicitTrain(argc, argv);
  const std::string word = FirstWord(args);
  if (!word.empty() && !IsCommand(word)) {
    std::string commands;
    for (const char* c : kCommands) commands += (commands.empty() ? "" : ", ") + std::string(c);
    std::fprintf(stderr, "error: unknown command '%s' (commands: %s; see --help)\n", word.c_str(), commands.c_str());
    return 2;
  }
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return CheckedOutput(app.exit(e) == 0 ? 0 : 2);
  }
  try {
    return CheckedOutput(RunCommand(app, a, QuotedCommandLine(argc, argv)));
  } catch (const std::exception& e) {  // srl::host::Error and any other
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace srl::app
