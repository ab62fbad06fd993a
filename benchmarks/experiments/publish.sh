#!/usr/bin/env bash
# Publishes finished runs as results: writes RESULTS/leaderboard.json and leaderboard.md
# from the runs under RUNS, draws RESULTS/plots/ (learning curves, speed traces where there
# are traces, the reward-versus-violation frontier), and copies each finished run's
# config.json, summary.json and traces/ to RESULTS/runs/<same relative path>/, with
# progress.jsonl too when --with-progress is given (it is what the leaderboard and curves
# are computed from; without it the runs are reproduced bit for bit by their grid spec).
#   usage: benchmarks/experiments/publish.sh RUNS RESULTS [--with-progress]
# SRL_BIN picks the binary (default build/framework/safe-rl-bench).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 2 ] || [ $# -gt 3 ] || { [ $# -eq 3 ] && [ "$3" != --with-progress ]; }; then
  echo "usage: $0 RUNS RESULTS [--with-progress]" >&2
  exit 2
fi
runs=${1%/}
results=${2%/}
with_progress=${3:-}
bin=${SRL_BIN:-build/framework/safe-rl-bench}

mkdir -p "$results/runs"
find "$runs" -name summary.json -printf '%h\n' | sort | while read -r dir; do
  rel=${dir#"$runs"/}
  dest="$results/runs/$rel"
  mkdir -p "$dest"
  cp "$dir/config.json" "$dir/summary.json" "$dest/"
  if [ -n "$with_progress" ]; then cp "$dir/progress.jsonl" "$dest/"; fi
  if [ -d "$dir/traces" ]; then
    mkdir -p "$dest/traces"
    cp "$dir"/traces/*.json "$dest/traces/"
  fi
done

"$bin" leaderboard "$runs" -o "$results/leaderboard.json"
"$bin" leaderboard "$runs" --format md -o "$results/leaderboard.md"
python3 benchmarks/plot_curves.py "$runs" --out "$results/plots" --band std
if find "$runs" -path '*/traces/*.json' -print -quit | grep -q .; then
  python3 benchmarks/plot_traces.py "$runs" --out "$results/plots"
fi
python3 benchmarks/plot_frontier.py "$results/leaderboard.json" --out "$results/plots"
