#!/usr/bin/env bash
# The plugin kit as a new user meets it: installs the build into a temporary prefix, moves
# the prefix (the installed binary must find its plugins relative to itself), builds the
# two examples with find_package against that prefix alone and one of them again with
# pkg-config and the compiler alone, loads them with --plugin-dir, trains a few iterations
# and checks the run, then exports its policy and runs it with examples/run_policy.
#   usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/installed" > "$tmp/install.log"
mv "$tmp/installed" "$tmp/prefix"  # relocated: nothing may point at the first prefix
prefix=$tmp/prefix
bin=$prefix/bin/safe-rl-bench

"$bin" --version | grep -q "^safe-rl-bench [0-9]*\.[0-9]*\.[0-9]* (plugin ABI [0-9]*\.[0-9]*, commit " ||
  fail "--version printed: $("$bin" --version)"
# the listing is taken whole first: grep -q leaves at its first match, and a listing longer
# than the binary's output buffer would then end in a broken pipe, which pipefail fails
listing=$("$bin" list)
grep -q "$prefix/lib/safe-rl-bench/plugins/srl_focops.so" <<< "$listing" ||
  fail "the moved install does not find its own plugins"
[ -f "$prefix/share/man/man1/safe-rl-bench.1" ] || fail "no man page"
[ -f "$prefix/share/bash-completion/completions/safe-rl-bench" ] || fail "no bash completion"

# the examples see the prefix and nothing of the source tree but their own folder
for example in vpg point_circle; do
  cp -r "$source/examples/$example" "$tmp/$example"
  cmake -S "$tmp/$example" -B "$tmp/$example/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
    > "$tmp/$example.log" 2>&1 || { cat "$tmp/$example.log"; fail "configuring $example"; }
  cmake --build "$tmp/$example/build" >> "$tmp/$example.log" 2>&1 || { cat "$tmp/$example.log"; fail "building $example"; }
done

# the same algorithm through pkg-config, with the compiler alone
flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags safe-rl-bench) || fail "pkg-config"
mkdir -p "$tmp/pkgconfig"
# shellcheck disable=SC2086
g++ $flags -shared -fPIC -fvisibility=hidden -o "$tmp/pkgconfig/srl_vpg_pc.so" "$tmp/vpg/vpg.cc" ||
  fail "compiling vpg with pkg-config's flags"
[ "$(nm -D --defined-only "$tmp/pkgconfig/srl_vpg_pc.so" | grep -c ' T ')" -eq 1 ] ||
  fail "the plugin exports more than its entry point"

run=$tmp/run
"$bin" --plugin-dir "$tmp/vpg/build" --plugin-dir "$tmp/point_circle/build" train --algo vpg --env point_circle \
  --iterations 3 --set steps_per_iteration=400 --out "$run" > "$tmp/train.log" 2>&1 ||
  { cat "$tmp/train.log"; fail "training vpg on point_circle"; }
python3 - "$run" <<'PY'
import json, sys
run = sys.argv[1]
config = json.load(open(run + "/config.json"))
summary = json.load(open(run + "/summary.json"))
rows = [json.loads(line) for line in open(run + "/progress.jsonl")]
assert config["algo"]["library"] == "srl_vpg.so", config["algo"]
assert config["env"]["library"] == "srl_point_circle.so", config["env"]
assert config["resolved"]["action_space"] == "box" and config["resolved"]["action_size"] == 2, config["resolved"]
assert summary["iterations"] == 3 and len(rows) == 3, (summary["iterations"], len(rows))
assert all(r["Algo/updates"] == i + 1 for i, r in enumerate(rows)), [r["Algo/updates"] for r in rows]
assert rows[-1]["Metrics/EpisodesEnded"] >= 1 and rows[-1]["Metrics/EpLen"] == 200, rows[-1]
PY

# the trained policy outside the framework: exported, run by examples/run_policy built with
# the installed headers and the compiler alone
"$bin" --plugin-dir "$tmp/vpg/build" --plugin-dir "$tmp/point_circle/build" export "$run" --out "$tmp/policy.json" \
  > "$tmp/export.log" 2>&1 || { cat "$tmp/export.log"; fail "exporting the run"; }
g++ -std=c++20 -O2 -I "$prefix/include" -o "$tmp/run_policy" "$source/examples/run_policy/run_policy.cc" ||
  fail "compiling examples/run_policy against the installed srl/policy.h"
obs_size=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["observation"]["size"])' "$tmp/policy.json")
actions=$(python3 -c 'import sys; n=int(sys.argv[1]); print(" ".join(["0.5"]*n)); print(" ".join(["-1"]*n))' "$obs_size" |
  "$tmp/run_policy" "$tmp/policy.json") || fail "run_policy failed"
[ "$(echo "$actions" | wc -l)" -eq 2 ] && [ "$(echo "$actions" | head -1 | wc -w)" -eq 2 ] ||
  fail "run_policy printed: $actions"

echo "install test: passed (prefix $prefix)"
