#!/usr/bin/env bash
# Random kill -9 torture (not part of CI; minutes): trains one CartSafe run uninterrupted,
# then trains RUNS more of the same run, each killed with SIGKILL after a random delay
# (0 to MAX_DELAY_MS ms) and started again or resumed until it finishes, and checks that
# every finished run has the uninterrupted run's progress rows and summary (wall-clock
# fields removed). Prints the number of kills, restarts and resumes.
# Usage: scripts/kill_torture.sh [BUILD_DIR]   (env: RUNS=10 MAX_DELAY_MS=800 SEED=1)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-build}/framework/safe-rl-bench
runs=${RUNS:-10}
max_delay_ms=${MAX_DELAY_MS:-800}
RANDOM=${SEED:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
train=(train --algo ppo --env cartsafe --seed 3 --iterations 40 --set steps_per_iteration=512)
"$cli" "${train[@]}" --out "$work/whole" >/dev/null 2>&1

# progress rows and summary without the keys that hold wall-clock time
strip() {
  python3 - "$1" <<'PY'
import json, sys
run = sys.argv[1]
rows = [{k: v for k, v in json.loads(l).items() if not k.startswith("Time/")} for l in open(run + "/progress.jsonl")]
summary = json.load(open(run + "/summary.json"))
for k in ("wall_time_s", "env_steps_per_s", "rollout_time_s", "update_time_s"):
    summary.pop(k, None)
print(json.dumps([rows, summary], sort_keys=True))
PY
}
expected=$(strip "$work/whole")

kills=0 restarts=0 resumes=0
for ((r = 0; r < runs; ++r)); do
  run="$work/run-$r"
  while [[ ! -f "$run/summary.json" ]]; do
    if [[ -d "$run" ]]; then
      command=("$cli" train --resume "$run"); resumes=$((resumes + 1))
    else
      command=("$cli" "${train[@]}" --out "$run"); restarts=$((restarts + 1))
    fi
    "${command[@]}" >/dev/null 2>&1 &
    pid=$!
    delay_ms=$((RANDOM % max_delay_ms))
    sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
    if kill -KILL "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
    wait "$pid" 2>/dev/null || true
  done
  if [[ "$(strip "$run")" != "$expected" ]]; then
    echo "run $r differs from the uninterrupted run" >&2
    exit 1
  fi
done
echo "kill torture: $runs runs, $kills kills, $restarts starts, $resumes resumes; all bit-identical to the uninterrupted run"
