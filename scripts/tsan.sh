#!/usr/bin/env bash
# The ThreadSanitizer pass over the tests that run two threads (sampling workers, and the
# critics fitted beside the update): builds ${BUILD_DIR:-build-tsan} with -fsanitize=thread
# and runs the pipeline tests that use two threads under it (about 2.5 minutes: only the
# pipeline test's targets are built).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build-tsan}
flags="-O1 -fsanitize=thread"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=None -DSRL_NATIVE=OFF -DSRL_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread" "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=thread"
cmake --build "$build_dir" --parallel "$(nproc)" --target pipeline_test
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
"$build_dir/tests/host/pipeline_test" --gtest_filter='*Thread*:*Hopper*:*PerBatch*'
