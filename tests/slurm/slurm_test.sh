#!/usr/bin/env bash
# `grid --backend slurm` against a real single-node Slurm cluster (slurm_cluster.sh), end to
# end: a grid gives the same files as the local backend; a task stopped with
# `scancel --batch --signal=TERM` mid-run requeues itself and ends bit-identical; a failing
# run is reported by `grid status` while the others finish; a second submission submits
# nothing for finished runs; a submission while one is queued, an unknown partition and an
# unwritable grid folder are refused by name. Exits 77 (skipped) where Slurm cannot start.
#   usage: slurm_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
bin=$build/framework/safe-rl-bench
bad_plugins=$build/tests/bad_plugins
tmp=$(mktemp -d)
here=$(cd "$(dirname "$0")" && pwd)
cleanup() { "$here/slurm_cluster.sh" stop "$tmp/cluster" > /dev/null 2>&1 || true; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$tmp/cluster"
status=0
"$here/slurm_cluster.sh" start "$tmp/cluster" || status=$?
[ "$status" -eq 77 ] && exit 77
[ "$status" -eq 0 ] || fail "the cluster fixture failed ($status)"
# shellcheck disable=SC1091
source "$tmp/cluster/env"
cd "$tmp"

# spec NAME OUT ITERATIONS SEEDS ENVS: a grid spec file
spec() {
  cat > "$tmp/$1.json" <<SPEC
{"format": "safe-rl-bench grid 1", "out": "$2", "seeds": $4,
 "set": {"iterations": $3, "steps_per_iteration": 512}, "envs": $5, "algos": [{"name": "ppo"}]}
SPEC
}
# the job id a submission printed
job_of() { sed -n 's/^grid: submitted Slurm job \([0-9]*\):.*/\1/p'; }
# progress rows without the wall-clock columns, and the summary's final figures, of two runs
same_run() {
  python3 - "$1" "$2" <<'PY'
import json, sys
def rows(d):
    return [{k: v for k, v in json.loads(l).items() if not k.startswith("Time/")} for l in open(d + "/progress.jsonl")]
a, b = sys.argv[1], sys.argv[2]
sa, sb = (json.load(open(d + "/summary.json")) for d in (a, b))
keys = ("final", "cumulative_violation", "violation_rate", "cumulative_cost", "iterations")
ok = rows(a) == rows(b) and all(sa[k] == sb[k] for k in keys)
sys.exit(0 if ok else 1)
PY
}
wait_grid() { timeout 180 "$bin" grid status "$1" --wait --interval 0.5 > "$tmp/status.txt" || true; }

# 1. the same files as the local backend; the dry run as JSON
spec small "$tmp/slurm" 6 "[0, 1]" '[{"name": "cartsafe"}]'
spec small_local "$tmp/local" 6 "[0, 1]" '[{"name": "cartsafe"}]'
"$bin" grid small.json --dry-run --format json > dry.json
python3 -c 'import json,sys; d=json.load(open("dry.json")); assert d["format"] == "safe-rl-bench grid runs 1" and [r["state"] for r in d["runs"]] == ["new", "new"] and d["runs"][0]["command"][:2] == ["safe-rl-bench", "train"], d' ||
  fail "dry run JSON: $(cat dry.json)"
start=$(date +%s.%N)
"$bin" grid small.json --backend slurm --max-concurrent 2 > submit.txt || fail "submission: $(cat submit.txt)"
wait_grid "$tmp/slurm"
end=$(date +%s.%N)
grep -q "2 runs: 2 finished" status.txt || fail "grid status after the wait: $(cat status.txt)"
"$bin" grid small_local.json --jobs 2 > /dev/null 2>&1 || fail "the local grid"
for seed in 0 1; do
  same_run "$tmp/local/cartsafe/ppo/seed-$seed" "$tmp/slurm/cartsafe/ppo/seed-$seed" ||
    fail "seed $seed differs between the local and the Slurm backend"
done
sbatch_s=$(python3 -c 'import json; print(json.load(open("slurm/slurm/submission.json"))["sbatch_seconds"])')
echo "measured: submission to 2 finished runs $(python3 -c "print(round($end - $start, 1))") s; sbatch $sbatch_s s"

# 4. a second submission of the finished grid submits nothing
"$bin" grid small.json --backend slurm > again.txt
grep -q "nothing to submit: 2 of 2 runs finished" again.txt || fail "resubmission: $(cat again.txt)"

# 2. stopped mid-run by TERM, requeued, resumed: bit-identical to an uninterrupted run
spec long "$tmp/requeue" 150 "[3]" '[{"name": "cartsafe"}]'
job=$("$bin" grid long.json --backend slurm | job_of)
progress=$tmp/requeue/cartsafe/ppo/seed-3/progress.jsonl
for _ in $(seq 300); do [ "$(cat "$progress" 2> /dev/null | wc -l)" -ge 20 ] && break; sleep 0.1; done
# while it runs, another submission of the same grid is refused
if "$bin" grid long.json --backend slurm > busy.txt 2>&1; then fail "a second submission while queued was accepted"; fi
grep -q "still has 1 task(s) in the queue" busy.txt || fail "busy refusal: $(cat busy.txt)"
rows_at_signal=$(wc -l < "$progress")
signal_time=$(date +%s.%N)
scancel --batch --signal=TERM "${job}_0"
wait_grid "$tmp/requeue"
resumed=$(date +%s.%N)
grep -q "1 runs: 1 finished" status.txt || fail "the requeued run: $(cat status.txt)"
log=$tmp/requeue/logs/slurm-${job}_0.log
grep -q "task 0 (restart 1)" "$log" || fail "the task did not run again after the signal: $(cat "$log")"
grep -q "stopped; continue with" "$log" || fail "the run did not stop resumably: $(cat "$log")"
"$bin" train --algo ppo --env cartsafe --seed 3 --set iterations=150 --set steps_per_iteration=512 \
  --out "$tmp/uninterrupted" > /dev/null 2>&1
same_run "$tmp/uninterrupted" "$tmp/requeue/cartsafe/ppo/seed-3" || fail "the requeued run differs from an uninterrupted one"
echo "measured: stopped at iteration $rows_at_signal, requeued and finished $(python3 -c "print(round($resumed - $signal_time, 1))") s after the signal"

# 3. a failing run is reported while the others finish
spec mixed "$tmp/mixed" 6 "[0]" '[{"name": "cartsafe"}, {"name": "bad_env", "label": "broken", "set": {"env.after": 5}}]'
"$bin" --plugin-dir "$bad_plugins" grid mixed.json --backend slurm > /dev/null
wait_grid "$tmp/mixed"
"$bin" grid status "$tmp/mixed" --format json > mixed.json
python3 - <<'PY' || fail "mixed grid: $(cat mixed.json)"
import json
d = json.load(open("mixed.json"))
runs = {r["run"]: r for r in d["runs"]}
assert d["backend"] == "slurm" and d["counts"] == {"failed": 1, "finished": 1}, d["counts"]
assert runs["cartsafe/ppo/seed-0"]["state"] == "finished"
assert runs["broken/ppo/seed-0"]["state"] == "failed"
assert "non-finite observation" in runs["broken/ppo/seed-0"]["message"], runs["broken/ppo/seed-0"]
PY

# refusals: an unknown partition (sbatch's message passed on), an unwritable grid folder
spec other "$tmp/other" 2 "[0]" '[{"name": "cartsafe"}]'
if "$bin" grid other.json --backend slurm --partition nosuchpartition > refused.txt 2>&1; then fail "an unknown partition was accepted"; fi
grep -q "sbatch refused the grid" refused.txt && grep -qi "partition" refused.txt || fail "partition refusal: $(cat refused.txt)"
spec unwritable "/proc/srl-grid" 2 "[0]" '[{"name": "cartsafe"}]'
if "$bin" grid unwritable.json --backend slurm > refused.txt 2>&1; then fail "an unwritable grid folder was accepted"; fi
grep -q "grid folder" refused.txt || fail "unwritable refusal: $(cat refused.txt)"
echo "slurm test: passed"
