#!/usr/bin/env bash
# The sanitizer pass: builds ${BUILD_DIR:-build-asan} with AddressSanitizer and
# UndefinedBehaviorSanitizer (float-cast-overflow included, every report fatal) and runs
# the fast tests under them; the learning regressions and the crash sweep (a kill at every
# file call of a run: the file protocol, not memory safety; minutes under the sanitizers)
# are left to the normal pass.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build-asan}
# -O1 without debug info: the compile time of the pass matters more than its line numbers
flags="-O1 -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# the test executables' own code at -O0: the code under test is in the libraries, at -O1
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=None -DSRL_NATIVE=OFF -DSRL_BUILD_BENCHMARKS=OFF \
  -DSRL_TEST_COMPILE_OPTIONS=-O0 -DSRL_BUILD_SLOW_TESTS=OFF \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined"
cmake --build "$build_dir" --parallel "$(nproc)"
# plugins are loaded into the sanitized binaries, so the runtime must not flag the
# loader's own libraries; leaks of the never-unloaded plugin libraries are intended
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# the install test builds and packages rather than runs host code, and the Slurm test drives a
# scheduler: the normal pass has both. The conformance check of the navigation plugin (18
# tasks of MuJoCo stepping, about two minutes here) is left to the normal pass too: its
# code runs under the sanitizers in tests/envs/navigation_*_test. The README figures' check
# is Python over committed files, no host code: the normal pass runs it. So are the checks
# of the algorithm plugins whose update is built from SDK pieces that the other plugins'
# checks and the algorithm tests already run here (a check is about 15 s of CPU under the
# sanitizers, and CI has 30 minutes); their own loss and controller code is tested here in
# tests/algorithms
ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)" --timeout 900 \
  -E 'Learn|Learning|Crash|Install|Slurm|PassesEveryCheck/srl_(navigation|cup|crpo|penalty|pid_lagrangian|rcpo|unconstrained)|ReadmeFigures'
