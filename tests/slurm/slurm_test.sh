#!/usr/bin/env bash
# `grid --backend slurm` against a real single-node Slurm cluster (slurm_cluster.sh), end to
# end: a grid gives the same files as the local backend; a task warned of its time limit
# mid-run (`scancel --batch --signal=USR1`, what --signal=B:USR1@S sends) requeues itself and
# ends bit-identical; a plain `scancel` stops a task for good and a batch shell killed outright
# leaves no training process behind, each run stopped resumably; `grid cancel` stops a
# running and a pending task and records them as stopped; a failing run is reported by
# `grid status` while the others finish; a second submission submits nothing for finished
# runs; a submission and a local grid while one is queued, an unknown partition and an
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

# spec NAME OUT ITERATIONS SEEDS ENVS [STEPS]: a grid spec file (STEPS per iteration, default 512)
spec() {
  cat > "$tmp/$1.json" <<SPEC
{"format": "safe-rl-bench grid 1", "out": "$2", "seeds": $4,
 "set": {"iterations": $3, "steps_per_iteration": ${6:-512}}, "envs": $5, "algos": [{"name": "ppo"}]}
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
# wait_rows RUN N: until run directory RUN has N progress rows (a task is mid-run)
wait_rows() {
  for _ in $(seq 300); do [ "$(cat "$1/progress.jsonl" 2> /dev/null | wc -l)" -ge "$2" ] && return; sleep 0.1; done
  fail "$1 did not reach $2 iterations"
}
# left_queue JOB: until every task of JOB has left the queue
left_queue() {
  for _ in $(seq 300); do [ -z "$(squeue -h -r -j "$1" 2> /dev/null)" ] && return; sleep 0.2; done
  fail "job $1 is still in the queue: $(squeue -h -r -j "$1")"
}
# lock_free RUN: whether no process holds run RUN's lock within 3 s (no training process left)
lock_free() {
  for _ in $(seq 30); do flock -n "$1/.lock" true && return 0; sleep 0.1; done
  return 1
}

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

# 2. warned of the time limit mid-run (USR1 to the batch shell), requeued, resumed:
# bit-identical to an uninterrupted run
spec long "$tmp/requeue" 150 "[3]" '[{"name": "cartsafe"}]'
job=$("$bin" grid long.json --backend slurm | job_of)
progress=$tmp/requeue/cartsafe/ppo/seed-3/progress.jsonl
wait_rows "$tmp/requeue/cartsafe/ppo/seed-3" 20
# while it runs, another submission of the same grid is refused
if "$bin" grid long.json --backend slurm > busy.txt 2>&1; then fail "a second submission while queued was accepted"; fi
grep -q "still has 1 task(s) in the queue" busy.txt && grep -q "grid cancel" busy.txt || fail "busy refusal: $(cat busy.txt)"
rows_at_signal=$(wc -l < "$progress")
signal_time=$(date +%s.%N)
scancel --batch --signal=USR1 "${job}_0"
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

# 5. a plain scancel stops a running task for good (no requeue), its run stopped cleanly and
# resumably; then a batch shell killed outright (scancel --batch --signal=KILL) stops its
# training process too; the run, resumed by a local grid, ends bit-identical
spec plain "$tmp/plain" 300 "[4]" '[{"name": "cartsafe"}]' 256
run=$tmp/plain/cartsafe/ppo/seed-4
job=$("$bin" grid plain.json --backend slurm | job_of)
wait_rows "$run" 5
scancel "$job"
wait_grid "$tmp/plain"
log=$tmp/plain/logs/slurm-${job}_0.log
grep -q "1 runs: 1 stopped" status.txt || fail "after a plain scancel: $(cat status.txt) $(cat "$log")"
grep -q "stopped; continue with" "$log" || fail "the cancelled run did not stop cleanly: $(cat "$log")"
if grep -q "restart 1" "$log"; then fail "the cancelled task was requeued: $(cat "$log")"; fi
lock_free "$run" || fail "a training process still runs after the scancel"
rows=$(wc -l < "$run/progress.jsonl")
job=$("$bin" grid plain.json --backend slurm | job_of)
wait_rows "$run" $((rows + 5))
scancel --batch --signal=KILL "${job}_0"
left_queue "$job"
lock_free "$run" || fail "the training process outlived its killed batch shell"
[ ! -f "$run/summary.json" ] || fail "the training process went on to the end after its batch shell was killed"
grep -q "stopped; continue with" "$tmp/plain/logs/slurm-${job}_0.log" ||
  fail "the run did not stop cleanly with its batch shell: $(cat "$tmp/plain/logs/slurm-${job}_0.log")"
"$bin" grid status "$tmp/plain" > status.txt
grep -q "1 runs: 1 stopped" status.txt || fail "after the batch shell was killed: $(cat status.txt)"
"$bin" grid plain.json > /dev/null || fail "the local grid did not finish the stopped run"
"$bin" train --algo ppo --env cartsafe --seed 4 --set iterations=300 --set steps_per_iteration=256 \
  --out "$tmp/uninterrupted-4" > /dev/null 2>&1
same_run "$tmp/uninterrupted-4" "$run" || fail "the cancelled and killed run differs from an uninterrupted one"

# 6. grid cancel: a local grid beside a queued submission is refused and writes nothing; the
# cancel stops the running task cleanly, removes the pending one, records both as stopped;
# the runs then finish locally
spec stop "$tmp/stop" 300 "[0, 1]" '[{"name": "cartsafe"}]' 256
job=$("$bin" grid stop.json --backend slurm --max-concurrent 1 | job_of)
run=$tmp/stop/cartsafe/ppo/seed-0
wait_rows "$run" 5
recorded=$(md5sum < "$tmp/stop/grid-status.json")
if "$bin" grid stop.json > local.txt 2>&1; then fail "a local grid beside a queued submission was accepted"; fi
grep -q "Slurm job $job of this grid still has 2 task(s) in the queue" local.txt && grep -q "grid cancel" local.txt ||
  fail "local grid refusal: $(cat local.txt)"
[ "$(md5sum < "$tmp/stop/grid-status.json")" = "$recorded" ] && [ ! -e "$tmp/stop/logs/cartsafe+ppo+seed-0.log" ] &&
  [ ! -e "$tmp/stop/cartsafe/ppo/seed-1" ] || fail "the refused local grid wrote files"
"$bin" grid cancel "$tmp/stop" > cancel.txt || fail "grid cancel: $(cat cancel.txt)"
grep -q "cancelled Slurm job $job: 1 running task(s) told to stop" cancel.txt && grep -q "1 pending task(s) removed" cancel.txt ||
  fail "grid cancel's report: $(cat cancel.txt)"
[ -z "$(squeue -h -r -j "$job" 2> /dev/null)" ] || fail "grid cancel returned with tasks in the queue"
lock_free "$run" || fail "a training process still runs after grid cancel"
log=$tmp/stop/logs/slurm-${job}_0.log
grep -q "stopped; continue with" "$log" || fail "the cancelled run did not stop cleanly: $(cat "$log")"
if grep -q "restart 1" "$log"; then fail "the cancelled task was requeued: $(cat "$log")"; fi
"$bin" grid status "$tmp/stop" --format json > stop-status.json
python3 - "$job" <<'PY' || fail "grid status after grid cancel: $(cat stop-status.json)"
import json, sys
d = json.load(open("stop-status.json"))
runs = {r["run"]: r for r in d["runs"]}
assert d["counts"] == {"not started": 1, "stopped": 1}, d["counts"]
assert runs["cartsafe/ppo/seed-0"]["message"].startswith("cancelled (grid cancel, Slurm job %s)" % sys.argv[1])
assert [r["state"] for r in json.load(open("stop/grid-status.json"))["runs"]] == ["stopped", "stopped"]
PY
"$bin" grid cancel "$tmp/stop" | grep -q "nothing to cancel" || fail "a second grid cancel"
if "$bin" grid cancel "$tmp/local" > refused.txt 2>&1; then fail "grid cancel of a local grid was accepted"; fi
grep -q "holds no Slurm submission" refused.txt || fail "grid cancel of a local grid: $(cat refused.txt)"
"$bin" grid stop.json --jobs 2 | grep -q "all 2 runs finished" || fail "the cancelled runs did not finish locally"

# refusals: an unknown partition (sbatch's message passed on), an unwritable grid folder
spec other "$tmp/other" 2 "[0]" '[{"name": "cartsafe"}]'
if "$bin" grid other.json --backend slurm --partition nosuchpartition > refused.txt 2>&1; then fail "an unknown partition was accepted"; fi
grep -q "sbatch refused the grid" refused.txt && grep -qi "partition" refused.txt || fail "partition refusal: $(cat refused.txt)"
spec unwritable "/proc/srl-grid" 2 "[0]" '[{"name": "cartsafe"}]'
if "$bin" grid unwritable.json --backend slurm > refused.txt 2>&1; then fail "an unwritable grid folder was accepted"; fi
grep -q "grid folder" refused.txt || fail "unwritable refusal: $(cat refused.txt)"
echo "slurm test: passed"
