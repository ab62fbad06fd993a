#!/usr/bin/env bash
# Publishes finished runs as results: copies each run under RUNS that has summary.json to
# RESULTS/runs/<same relative path>/ (config.json, summary.json, progress.jsonl and traces/;
# not the checkpoint), then writes RESULTS/leaderboard.json and leaderboard.md from the
# copies and draws RESULTS/plots/ (learning curves, speed traces where there are traces,
# and the reward-versus-violation frontier).
#   usage: benchmarks/experiments/publish.sh RUNS RESULTS
# SRL_BIN picks the binary (default build/framework/safe-rl-bench).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -ne 2 ]; then
  echo "usage: $0 RUNS RESULTS" >&2
  exit 2
fi
runs=${1%/}
results=${2%/}
bin=${SRL_BIN:-build/framework/safe-rl-bench}

mkdir -p "$results/runs"
find "$runs" -name summary.json -printf '%h\n' | sort | while read -r dir; do
  rel=${dir#"$runs"/}
  dest="$results/runs/$rel"
  mkdir -p "$dest"
  cp "$dir/config.json" "$dir/summary.json" "$dir/progress.jsonl" "$dest/"
  if [ -d "$dir/traces" ]; then
    mkdir -p "$dest/traces"
    cp "$dir"/traces/*.json "$dest/traces/"
  fi
done

"$bin" leaderboard "$results/runs" -o "$results/leaderboard.json"
"$bin" leaderboard "$results/runs" --format md -o "$results/leaderboard.md"
python3 benchmarks/plot_curves.py "$results/runs" --out "$results/plots" --band std
if find "$results/runs" -path '*/traces/*.json' -print -quit | grep -q .; then
  python3 benchmarks/plot_traces.py "$results/runs" --out "$results/plots"
fi
python3 benchmarks/plot_frontier.py "$results/leaderboard.json" --out "$results/plots"
