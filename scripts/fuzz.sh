#!/usr/bin/env bash
# The fuzz pass: builds the libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into ${BUILD_DIR:-build-fuzz}, and runs each for
# ${FUZZ_SECONDS:-60} seconds on a copy of its committed seed corpus
# (tests/fuzz/corpus/<name>), from the fixed seed ${FUZZ_SEED:-1} so that a run replays the
# same inputs. Exits non-zero on the first crash, leak or sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-60}
seed=${FUZZ_SEED:-1}
# -O1 with line tables only: reports name the line, and the build takes a third less than -O2 -g
flags="-O1 -gline-tables-only -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DSRL_NATIVE=OFF -DSRL_BUILD_TESTS=OFF -DSRL_BUILD_BENCHMARKS=OFF \
  -DSRL_BUILD_FUZZERS=ON "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
targets=(fuzz_settings fuzz_checkpoint fuzz_plugin)
cmake --build "$build_dir" --parallel "$(nproc)" --target "${targets[@]}"
for target in "${targets[@]}"; do
  rm -f "$build_dir/$target-"*
  corpus=$(mktemp -d)
  cp "tests/fuzz/corpus/${target#fuzz_}"/* "$corpus"/
  echo "fuzz: $target for ${seconds} s on $(ls "$corpus" | wc -l) seed inputs"
  "$build_dir/tests/fuzz/$target" -seed="$seed" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$build_dir/$target-" \
    "$corpus" 2>&1 | grep -E "^(stat::number_of_executed_units|stat::new_units_added|==|SUMMARY|INFO: Done)" || true
  # libFuzzer leaves its artifact (crash-*, leak-*, timeout-*) when it finds one
  if ls "$build_dir/$target-"* >/dev/null 2>&1; then
    echo "fuzz: $target found a failure: $(ls "$build_dir/$target-"*)" >&2
    exit 1
  fi
  rm -rf "$corpus"
done
echo "fuzz: no findings"
