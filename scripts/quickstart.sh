#!/usr/bin/env bash
# Command 1: from a fresh machine to a finished default training run: FOCOPS on Hopper with
# the paper's speed cost, 500 iterations x 2048 steps (the paper's defaults).
# Installs the missing Debian packages, builds, then trains into runs/hopper_speed/focops/seed-0
# (a run directory that already exists is continued if unfinished, else kept as is).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
run=runs/hopper_speed/focops/seed-0
if [ -f "$run/summary.json" ]; then
  echo "quickstart: $run is already finished; see $run/summary.json"
elif [ -d "$run" ]; then
  ./build/framework/safe-rl-bench train --resume "$run"
else
  ./build/framework/safe-rl-bench --algo focops --env hopper_speed --out "$run" "$@"
fi
