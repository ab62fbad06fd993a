// One training step of a 64-64 tanh MLP at batch 64: forward, backward into a zeroed
// gradient, and an Adam step, in double and float. Input sizes are those of CartSafe (4),
// a Hopper-like task (11) and GridNav 25x25 (625); outputs 2 (policy) or 1 (critic). The
// one-hot rows feed GridNav-like one-hot inputs to the dense product and to the embedding
// lookup (Mlp's one_hot_input).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "framework/core/adam.h"
#include "framework/core/aligned_vector.h"
#include "framework/core/mlp.h"
#include "srl/sdk/rng.h"

namespace {

constexpr int kBatch = 64;

enum class Input { kDense, kOneHotAsDense, kOneHotLookup };

template <typename T, Input kInput = Input::kDense>
void BM_MlpTrainStep(benchmark::State& state) {
  const int in = static_cast<int>(state.range(0));
  const int out = static_cast<int>(state.range(1));
  using Matrix = typename srl::Mlp<T>::Matrix;
  srl::Mlp<T> net({in, 64, 64, out}, kInput == Input::kOneHotLookup);
  srl::Rng rng(1);
  srl::AlignedVector<T> params(net.num_params()), grad(net.num_params());
  net.Initialize(rng, T(0.1), params.data());
  srl::Adam<T> adam(net.num_params());
  Matrix x(in, kBatch), dout(out, kBatch);
  if constexpr (kInput == Input::kDense) {
    for (int64_t i = 0; i < x.size(); ++i) x.data()[i] = static_cast<T>(rng.Normal());
  } else {
    x.setZero();
    for (int j = 0; j < kBatch; ++j) x(static_cast<Eigen::Index>(rng.Below(static_cast<uint64_t>(in))), j) = T(1);
  }
  if constexpr (kInput == Input::kOneHotLookup) {  // the lookup takes each column's state index
    Matrix index(1, kBatch);
    for (int j = 0; j < kBatch; ++j) {
      Eigen::Index k = 0;
      x.col(j).maxCoeff(&k);
      index(0, j) = static_cast<T>(k);
    }
    x = index;
  }
  for (int64_t i = 0; i < dout.size(); ++i) dout.data()[i] = static_cast<T>(rng.Normal() / kBatch);
  typename srl::Mlp<T>::Workspace ws;

  for (auto _ : state) {
    const Matrix& y = net.Forward(params.data(), x, ws);
    benchmark::DoNotOptimize(y.data());
    std::fill(grad.begin(), grad.end(), T(0));
    net.Backward(params.data(), dout, ws, grad.data());
    adam.Step(params.data(), grad.data(), 3e-4);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);  // samples
  state.counters["params"] = static_cast<double>(net.num_params());
}

void Shapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"in", "out"});
  for (int in : {4, 11, 625}) {
    for (int out : {2, 1}) b->Args({in, out});
  }
}

void OneHotShapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"in", "out"});
  for (int out : {4, 1}) b->Args({625, out});
}

BENCHMARK(BM_MlpTrainStep<double>)->Apply(Shapes);
BENCHMARK(BM_MlpTrainStep<float>)->Apply(Shapes);
BENCHMARK(BM_MlpTrainStep<float, Input::kOneHotAsDense>)->Apply(OneHotShapes);
BENCHMARK(BM_MlpTrainStep<float, Input::kOneHotLookup>)->Apply(OneHotShapes);

}  // namespace
