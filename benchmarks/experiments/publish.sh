#!/usr/bin/env bash
# Publishes finished runs as results: writes RESULTS/leaderboard.json and leaderboard.md
# from the runs under RUNS, draws RESULTS/plots/ (learning curves, speed traces where there
# are traces, the reward-versus-violation frontier), and copies each finished run's
# config.json, summary.json and traces/ to RESULTS/runs/<same relative path>/, with
# progress.jsonl too when --with-progress is given (it is what the leaderboard and curves
# are computed from; without it the runs are reproduced bit for bit by their grid spec).
#   usage: benchmarks/experiments/publish.sh RUNS RESULTS [--with-progress] [--reference ALGO]
# --reference ALGO adds the leaderboard's comparisons of ALGO with every other algorithm.
# SRL_BIN picks the binary (default build/framework/safe-rl-bench).
set -euo pipefail
cd "$(dirname "$0")/../.."
usage() { echo "usage: $0 RUNS RESULTS [--with-progress] [--reference ALGO]" >&2; exit 2; }
[ $# -ge 2 ] || usage
runs=${1%/}
results=${2%/}
shift 2
with_progress=
reference=()
while [ $# -gt 0 ]; do
  case "$1" in
    --with-progress) with_progress=1; shift ;;
    --reference) [ $# -ge 2 ] || usage; reference=(--reference "$2"); shift 2 ;;
    *) usage ;;
  esac
done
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

# with the progress logs published, everything is computed from the published copies, so
# the leaderboard names run directories inside RESULTS and holds only finished runs
source_runs=$runs
if [ -n "$with_progress" ]; then source_runs=$results/runs; fi
"$bin" leaderboard "$source_runs" "${reference[@]}" -o "$results/leaderboard.json"
"$bin" leaderboard "$source_runs" "${reference[@]}" --format md -o "$results/leaderboard.md"
python3 benchmarks/plot_curves.py "$source_runs" --out "$results/plots" --band std
if find "$source_runs" -path '*/traces/*.json' -print -quit | grep -q .; then
  python3 benchmarks/plot_traces.py "$source_runs" --out "$results/plots"
fi
python3 benchmarks/plot_frontier.py "$results/leaderboard.json" --out "$results/plots"
