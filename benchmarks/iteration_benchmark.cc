// One whole PPO iteration (default host settings: 2048 env steps, one env, one thread,
// checkpoint every iteration) through the real host pipeline and the build's plugins:
// sampling, normalization, GAE, both critic fits, the plugin's update, log, checkpoint.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>

#include "framework/host/config_schema.h"
#include "framework/host/host_config.h"
#include "framework/host/plugin_registry.h"
#include "framework/host/trainer.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using srl::host::ParseSchema;
using srl::host::ResolveConfig;

const srl::host::PluginRegistry& Registry() {
  static const srl::host::PluginRegistry* registry = [] {
    auto* r = new srl::host::PluginRegistry;
    r->LoadDirectories({fs::path(SRL_BENCH_PLUGIN_DIR)});
    return r;
  }();
  return *registry;
}

// As the CLI resolves a run: the components by name, every config against its schema.
srl::host::RunSetup Resolve(const std::string& algo, const std::string& env, const json& host_user) {
  const srl::host::PluginRegistry& registry = Registry();
  srl::host::RunSetup setup;
  setup.algo = registry.Find(SRL_KIND_ALGORITHM, algo);
  setup.env = registry.Find(SRL_KIND_ENVIRONMENT, env);
  setup.host = ResolveConfig(srl::host::HostSchema(), host_user, "host");
  setup.algo_config = ResolveConfig(ParseSchema(setup.algo.component->config_schema, algo),
                                    json::object(), algo);
  setup.env_config = ResolveConfig(ParseSchema(setup.env.component->config_schema, env),
                                   json::object(), env);
  return setup;
}

// A fresh directory under the system temp folder, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "srl_bench_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void BM_PpoIteration(benchmark::State& state, const std::string& env) {
  std::unique_ptr<srl::host::Trainer> trainer;
  TempDir dir;
  int64_t steps_per_iteration = 0;
  try {
    // iterations large so the linear learning-rate decay is negligible
    const srl::host::RunSetup setup = Resolve("ppo", env, json{{"iterations", 1000000}});
    steps_per_iteration = setup.host.at("steps_per_iteration").get<int64_t>();
    srl::host::RunPaths paths;
    paths.root = dir.path() / "run";
    trainer = std::make_unique<srl::host::Trainer>(setup, paths);
    trainer->Start();
    trainer->Run(1, nullptr, nullptr);  // warm-up: first allocations, first checkpoint
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    trainer->Run(1, nullptr, nullptr);  // exactly one more iteration
  }
  state.SetItemsProcessed(state.iterations() * steps_per_iteration);  // env steps
  state.counters["steps_per_iteration"] = static_cast<double>(steps_per_iteration);
}

BENCHMARK_CAPTURE(BM_PpoIteration, cartsafe, std::string("cartsafe"))
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);
BENCHMARK_CAPTURE(BM_PpoIteration, gridnav, std::string("gridnav"))
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(4);

}  // namespace
