#!/usr/bin/env bash
# Builds (if needed) and runs the Google Benchmark suite from the repository root.
# Usage: benchmarks/run_benchmarks.sh [BUILD_DIR]   (default: build, an existing CMake build)
# Extra benchmark flags can be passed through SRL_BENCH_ARGS, e.g.
#   SRL_BENCH_ARGS=--benchmark_filter=Mlp benchmarks/run_benchmarks.sh
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${1:-build}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  echo "error: '$build' is not a configured CMake build directory" >&2
  exit 1
fi

# one job: the benchmark machine may be shared
cmake --build "$build" --target srl_benchmarks -j1

mkdir -p results
# shellcheck disable=SC2086
"$build/benchmarks/srl_benchmarks" \
  --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true \
  --benchmark_out=results/benchmarks.json \
  --benchmark_out_format=json \
  ${SRL_BENCH_ARGS:-}
