// The two directions of a checkpoint over one list of fields. A type describes its
// resumable state once, as a function template that calls archive(field) for every field
// in order (Trainer::TransferState); CheckpointSaver writes and CheckpointLoader reads each
// field in that order. A field therefore cannot be saved and not loaded, or read back into
// another place.
#ifndef SRL_HOST_CHECKPOINT_ARCHIVE_H_
#define SRL_HOST_CHECKPOINT_ARCHIVE_H_

#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "algo_instance.h"
#include "checkpoint.h"
#include "error.h"
#include "framework/core/adam.h"
#include "framework/core/normalizer.h"
#include "json_file.h"
#include "progress_log.h"
#include "sampler.h"
#include "srl/sdk/rng.h"

namespace srl::host {

class CheckpointSaver {
 public:
  template <typename T>
  requires std::is_arithmetic_v<T>
  void operator()(T& value) { writer_.Put(value); }
  template <typename T, typename Allocator>
  void operator()(std::vector<T, Allocator>& values) {
    writer_.PutVector(values);
  }
  void operator()(Rng& rng) { writer_.Put(rng.state()); }
  template <typename T>
  void operator()(Adam<T>& adam) {
    writer_.PutVector(adam.first_moment());
    writer_.PutVector(adam.second_moment());
    writer_.Put<int64_t>(adam.steps());
  }
  void operator()(RunningNormalizer& normalizer) {
    writer_.Put<int64_t>(normalizer.count());
    writer_.PutVector(normalizer.mean_state());
    writer_.PutVector(normalizer.m2_state());
  }
  void operator()(std::deque<EpisodeRecord>& episodes) {
    writer_.Put<uint64_t>(episodes.size());
    for (EpisodeRecord& e : episodes) {
      (*this)(e.ret), (*this)(e.cost_return), (*this)(e.cost_sum), (*this)(e.length);
      writer_.PutVector(e.metric_sums);
    }
  }
  void operator()(nlohmann::ordered_json& document) { writer_.PutString(document.dump()); }
  void operator()(std::string& text) { writer_.PutString(text); }
  void operator()(AlgoInstance& algo) { writer_.PutString(algo.SaveState()); }
  void operator()(ProgressState& progress) {
    for (uint64_t v : {progress.jsonl_size, progress.csv_size, progress.jsonl_hash, progress.csv_hash}) writer_.Put(v);
    writer_.Put<uint64_t>(progress.columns.size());
    for (const std::string& c : progress.columns) writer_.PutString(c);
  }

  const std::string& bytes() const { return writer_.bytes(); }

 private:
  ByteWriter writer_;
};

// Reads into fields of the sizes the run's configuration gives them (networks, normalizer,
// random streams); a checkpoint whose sizes differ is refused with an Error.
class CheckpointLoader {
 public:
  explicit CheckpointLoader(std::string payload) : reader_(std::move(payload)) {}

  template <typename T>
  requires std::is_arithmetic_v<T>
  void operator()(T& value) { value = reader_.Get<T>(); }
  template <typename T, typename Allocator>
  void operator()(std::vector<T, Allocator>& values) {
    const std::vector<T> read = reader_.GetVector<T>();
    if (read.size() != values.size()) throw Error("checkpoint does not match this run's network sizes");
    values.assign(read.begin(), read.end());
  }
  void operator()(Rng& rng) { rng.set_state(reader_.Get<Rng::State>()); }
  template <typename T>
  void operator()(Adam<T>& adam) {
    (*this)(adam.first_moment());
    (*this)(adam.second_moment());
    adam.set_steps(reader_.Get<int64_t>());
  }
  void operator()(RunningNormalizer& normalizer) {
    normalizer.set_count(reader_.Get<int64_t>());
    (*this)(normalizer.mean_state());
    (*this)(normalizer.m2_state());
  }
  void operator()(std::deque<EpisodeRecord>& episodes) {
    episodes.clear();
    for (uint64_t n = reader_.Get<uint64_t>(); n > 0; --n) {
      EpisodeRecord& e = episodes.emplace_back();
      (*this)(e.ret), (*this)(e.cost_return), (*this)(e.cost_sum), (*this)(e.length);
      e.metric_sums = reader_.GetVector<double>();
    }
  }
  void operator()(nlohmann::ordered_json& document) {
    document = ParseJsonStrictly<nlohmann::ordered_json>(reader_.GetString(), "a checkpoint's document");
  }
  void operator()(std::string& text) { text = reader_.GetString(); }
  void operator()(AlgoInstance& algo) { algo.LoadState(reader_.GetString()); }
  void operator()(ProgressState& progress) {
    for (uint64_t* v : {&progress.jsonl_size, &progress.csv_size, &progress.jsonl_hash, &progress.csv_hash}) {
      *v = reader_.Get<uint64_t>();
    }
    progress.columns.clear();
    for (uint64_t n = reader_.Get<uint64_t>(); n > 0; --n) progress.columns.push_back(reader_.GetString());
  }

  bool at_end() const { return reader_.at_end(); }

 private:
  ByteReader reader_;
};

}  // namespace srl::host

#endif  // SRL_HOST_CHECKPOINT_ARCHIVE_H_
