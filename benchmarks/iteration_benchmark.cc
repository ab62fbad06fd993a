// One whole iteration (default host settings: 2048 env steps, one env, one thread,
// checkpoint every iteration) through the real host pipeline and the build's plugins:
// sampling, normalization, GAE, both critic fits, the plugin's update, log, checkpoint.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>

#include "bundled_plugins.h"
#include "framework/host/run_setup.h"
#include "framework/host/trainer.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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

// One iteration of `algo` on `env`; counters split it into sampling and the update
// (critic fits plus the plugin's update), as the progress log's Time/* columns do.
void BM_Iteration(benchmark::State& state, const std::string& algo, const std::string& env) {
  std::unique_ptr<srl::host::Trainer> trainer;
  TempDir dir;
  int64_t steps_per_iteration = 0;
  try {
    // iterations large so the linear learning-rate decay is negligible
    const srl::host::RunSetup setup =
        srl::host::ResolveRunSetup(srl::bench::BundledPlugins(), algo, env, json{{"iterations", 1000000}});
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
  double rollout_s = 0.0, update_s = 0.0;
  for (auto _ : state) {
    trainer->Run(1, nullptr, nullptr);  // exactly one more iteration
    rollout_s += trainer->last_row()["Time/Rollout"].get<double>();
    update_s += trainer->last_row()["Time/Update"].get<double>();
  }
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * steps_per_iteration);  // env steps
  state.counters["rollout_ms"] = 1e3 * rollout_s / n;
  state.counters["update_ms"] = 1e3 * update_s / n;
}

BENCHMARK_CAPTURE(BM_Iteration, ppo_cartsafe, std::string("ppo"), std::string("cartsafe"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(8);
BENCHMARK_CAPTURE(BM_Iteration, focops_cartsafe, std::string("focops"), std::string("cartsafe"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(8);
BENCHMARK_CAPTURE(BM_Iteration, cpo_cartsafe, std::string("cpo"), std::string("cartsafe"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(8);
BENCHMARK_CAPTURE(BM_Iteration, ppo_gridnav, std::string("ppo"), std::string("gridnav"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(4);
BENCHMARK_CAPTURE(BM_Iteration, focops_gridnav, std::string("focops"), std::string("gridnav"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(4);
BENCHMARK_CAPTURE(BM_Iteration, cpo_gridnav, std::string("cpo"), std::string("gridnav"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(4);

}  // namespace
