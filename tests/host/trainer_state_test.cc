// The trainer's resumable state survives a checkpoint round trip field by field: every
// field the test can change is perturbed, the state saved, loaded into a fresh trainer of
// the same configuration and saved again, and both saves agree on every field, while every
// perturbed field differs from an untouched trainer's. A field saved and not loaded, or
// loaded into another place, fails it.
#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <vector>

#include "framework/host/checkpoint_archive.h"
#include "framework/host/plugin_registry.h"
#include "framework/host/run_setup.h"
#include "framework/host/trainer.h"

namespace srl::host {
namespace {

// Changes every number, element and stream state of a field. The plugin's opaque state
// and the binding text are left alone (the algorithm's own tests cover its state; the
// binding check has its tests).
struct Perturber {
  int touched = 0;
  template <typename T>
  requires std::is_arithmetic_v<T>
  void operator()(T& value) { value = static_cast<T>(value + 1), ++touched; }
  template <typename T, typename Allocator>
  void operator()(std::vector<T, Allocator>& values) {
    for (T& v : values) v = static_cast<T>(v + 1);
    ++touched;
  }
  void operator()(Rng& rng) {
    Rng::State state = rng.state();
    state[0] ^= 0x9e3779b97f4a7c15ull;
    rng.set_state(state);
    ++touched;
  }
  template <typename T>
  void operator()(Adam<T>& adam) {
    for (T& v : adam.first_moment()) v += 1;
    for (T& v : adam.second_moment()) v += 1;
    adam.set_steps(adam.steps() + 1);
    ++touched;
  }
  void operator()(RunningNormalizer& normalizer) {
    normalizer.set_count(normalizer.count() + 1);
    for (double& v : normalizer.mean_state()) v += 1;
    for (double& v : normalizer.m2_state()) v += 1;
    ++touched;
  }
  void operator()(std::deque<EpisodeRecord>& window) {
    window.push_back(EpisodeRecord{1.5, 0.25, 0.5, 7, {2.0, 3.0}});
    ++touched;
  }
  void operator()(nlohmann::ordered_json& row) {
    row["Perturbed"] = 1;
    ++touched;
  }
  void operator()(ProgressState& progress) {
    progress.jsonl_size += 1, progress.csv_size += 2, progress.jsonl_hash ^= 3, progress.csv_hash ^= 4;
    progress.columns.push_back("Perturbed");
    ++touched;
  }
  void operator()(std::string&) {}
  void operator()(AlgoInstance&) {}
};

// Each field's bytes as CheckpointSaver writes them.
struct FieldBytes {
  std::vector<std::string> fields;
  template <typename T>
  void operator()(T& field) {
    CheckpointSaver saver;
    saver(field);
    fields.push_back(saver.bytes());
  }
};

TEST(TrainerState, EveryFieldSurvivesACheckpointRoundTrip) {
  PluginRegistry registry;
  registry.LoadDirectories({SRL_TEST_PLUGIN_DIR});
  const RunSetup setup = ResolveRunSetup(registry, "ppo", "cartsafe",
                                         {{"steps_per_iteration", 64}, {"num_envs", 2}, {"hidden_sizes", {8}}});
  Trainer untouched(setup, RunPaths{"unused"}), perturbed(setup, RunPaths{"unused"}), loaded(setup, RunPaths{"unused"});
  ProgressState progress[3];
  std::string binding[3] = {"binding", "binding", ""};

  FieldBytes before;
  untouched.TransferState(before, progress[0], binding[0]);
  Perturber perturb;
  perturbed.TransferState(perturb, progress[1], binding[1]);
  FieldBytes changed;
  perturbed.TransferState(changed, progress[1], binding[1]);

  CheckpointSaver saver;
  perturbed.TransferState(saver, progress[1], binding[1]);
  CheckpointLoader loader(saver.bytes());
  loaded.TransferState(loader, progress[2], binding[2]);
  EXPECT_TRUE(loader.at_end());
  FieldBytes after;
  loaded.TransferState(after, progress[2], binding[2]);

  ASSERT_EQ(after.fields.size(), changed.fields.size());
  int differing = 0;
  for (size_t i = 0; i < changed.fields.size(); ++i) {
    EXPECT_EQ(after.fields[i], changed.fields[i]) << "field " << i << " did not survive the round trip";
    differing += before.fields[i] != changed.fields[i];
  }
  EXPECT_EQ(differing, perturb.touched) << "a perturbed field saved as before";
  EXPECT_EQ(perturb.touched, static_cast<int>(changed.fields.size()) - 2);  // all but the algorithm and binding
}

}  // namespace
}  // namespace srl::host
