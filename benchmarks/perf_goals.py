#!/usr/bin/env python3
"""The performance goals, measured for one or more builds back to back.

For each build given as LABEL=BUILD_DIR, in the order given, on the same machine:

- CartSafe and GridNav, FOCOPS, 100 iterations x 2048 steps, one thread: CPU seconds
  (user + system of the run) and wall seconds, against the reference PyTorch FOCOPS code's
  CPU seconds for the same runs (constants below). GridNav runs with the host's defaults
  (normalized observations, a dense first layer) and with `normalize_obs=false` (where a
  build has the embedding lookup, its first layer is one).
- What a checkpoint after every iteration costs on CartSafe: the same run with
  `checkpoint_every` beyond the run, and the time the checkpoint's file calls take (strace -T).
- The default job, `safe-rl-bench --algo focops --env hopper_speed` (500 iterations), with
  one thread, with two (the same results: one instance, the second thread for the critics),
  and, where the build has `normalizer_update`, with two threads sampling two instances
  (`threads=2 num_envs=2 normalizer_update=per_batch`), against bare mj_step
  physics for the same env steps on one thread (srl_raw_physics, measured before and after
  each build's runs), with the final return and cost of each.

Writes one JSON record (default results/perf.json); `--table FILE` prints a record's
markdown tables instead of measuring.

Usage: python3 benchmarks/perf_goals.py before=/path/to/old/build after=build [--iterations 500] [--out FILE]
       python3 benchmarks/perf_goals.py --table results/perf.json
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

from bench_common import machine, raw_physics, write_json

# The reference PyTorch FOCOPS code (the review's), CPU seconds for 100 iterations x 2048
# steps on one thread, measured side by side with this project on this machine.
REFERENCE_CPU_S = {"cartsafe": 228.0, "gridnav": 625.0}
REFERENCE_SOURCE = ("reference PyTorch FOCOPS code, one thread, CPU time, 100 iterations x 2048 steps, measured "
                    "side by side on this machine: CartSafe ~228 s, GridNav ~625 s")
GOALS = {"discrete_speedup_over_reference": 60.0, "default_job_ratio_one_thread": 1.25,
         "two_core_sampling_ratio_to_one_thread_floor": 0.8}


def timed(command, cwd=None):
    """Runs `command`; returns (wall s, CPU s of the child: user + system)."""
    before = os.times()
    start = time.monotonic()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=cwd)
    wall = time.monotonic() - start
    after = os.times()
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def has_host_key(binary, key):
    out = subprocess.run([binary, "describe", "host"], check=True, capture_output=True, text=True).stdout
    return re.search(rf"^\s+{key}\s", out, re.MULTILINE) is not None


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def checkpoint_calls(binary, run_dir, args):
    """Seconds inside the file calls that write checkpoints (strace -T), by call."""
    log = run_dir + ".strace"
    subprocess.run(["strace", "-f", "-T", "-o", log, "-e", "trace=openat,write,fsync,close,rename", binary] + args +
                   ["--out", run_dir], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    fds, totals = {}, {}
    pattern = re.compile(r"^\d+\s+(\w+)\((.*)\)\s+=\s+(-?\d+).*<([\d.]+)>$")
    with open(log) as f:
        for line in f:
            m = pattern.match(line.strip())
            if not m:
                continue
            call, arg, result, seconds = m.group(1), m.group(2), int(m.group(3)), float(m.group(4))
            if call == "openat":
                path = arg.split('"')[1]
                if "checkpoint" in path and result >= 0:
                    fds[result] = path
                continue
            if call == "rename":
                if "checkpoint" in arg:
                    totals[call] = totals.get(call, 0.0) + seconds
                continue
            fd = int(arg.split(",")[0])
            if fd in fds:
                key = "fsync (folder)" if call == "fsync" and fds[fd].endswith("checkpoint") else call
                totals[key] = totals.get(key, 0.0) + seconds
                if call == "close":
                    del fds[fd]
    os.remove(log)
    return totals


def measure_build(label, build, iterations, scratch):
    binary = os.path.join(build, "framework", "safe-rl-bench")
    physics = os.path.join(build, "benchmarks", "srl_raw_physics")
    for tool in (binary, physics):
        if not os.access(tool, os.X_OK):
            sys.exit(f"error: {tool} is missing; build first")
    out = {"build": build, "commit": subprocess.run([binary, "--version"], capture_output=True,
                                                    text=True).stdout.strip()}
    short = ["train", "--algo", "focops", "--iterations", "100", "--set", "threads=1"]

    def run(name, args):
        run_dir = os.path.join(scratch, f"{label}-{name}")
        wall, cpu = timed([binary] + args + ["--out", run_dir])
        return run_dir, {"wall_s": wall, "cpu_s": cpu}

    discrete = {}
    for name, env, extra in (("cartsafe", "cartsafe", []), ("gridnav", "gridnav", []),
                             ("gridnav_unnormalized", "gridnav", ["--set", "normalize_obs=false"])):
        _, figures = run(name, short + ["--env", env] + extra)
        reference = REFERENCE_CPU_S[env]
        figures["reference_cpu_s"] = reference
        figures["speedup_over_reference_cpu"] = reference / figures["cpu_s"]
        discrete[name] = figures
    out["discrete_100_iterations"] = discrete

    _, rare = run("cartsafe-rare-checkpoints", short + ["--env", "cartsafe", "--set", "checkpoint_every=1000"])
    every = discrete["cartsafe"]
    calls = (checkpoint_calls(binary, os.path.join(scratch, f"{label}-cartsafe-strace"),
                              short + ["--env", "cartsafe"]) if shutil.which("strace") else {})
    out["cartsafe_checkpoint_cost"] = {
        "checkpoint_every_1": every, "checkpoint_every_1000": rare,
        "wall_s_difference": every["wall_s"] - rare["wall_s"], "cpu_s_difference": every["cpu_s"] - rare["cpu_s"],
        "file_call_seconds_under_strace": calls}

    env_steps = iterations * 2048
    default = ["train", "--algo", "focops", "--env", "hopper_speed", "--iterations", str(iterations)]
    floors = [raw_physics(physics, "hopper", env_steps)]
    jobs = {}
    configurations = [("threads=1", ["--set", "threads=1"]), ("threads=2", ["--set", "threads=2"])]
    if has_host_key(binary, "normalizer_update"):
        configurations.append(("threads=2,num_envs=2,per_batch",
                               ["--set", "threads=2", "--set", "num_envs=2", "--set", "normalizer_update=per_batch"]))
    for name, extra in configurations:
        run_dir, figures = run("hopper-" + name.replace(",", "-").replace("=", ""), default + extra)
        s = summary(run_dir)
        figures.update({"rollout_s": s["rollout_time_s"], "update_s": s["update_time_s"],
                        "final_return": s["final"]["Metrics/EpRet"], "final_cost": s["final"]["Metrics/EpCost"]})
        jobs[name] = figures
    floors.append(raw_physics(physics, "hopper", env_steps))
    floor_s = sum(f["physics_s"] for f in floors) / len(floors)
    for figures in jobs.values():
        figures["one_thread_physics_floor_s"] = floor_s
        figures["ratio_to_one_thread_floor"] = figures["wall_s"] / floor_s
    out["default_job"] = {"command": "safe-rl-bench " + " ".join(default[1:]), "env_steps": env_steps,
                          "raw_physics_before_after": floors, "runs": jobs}
    return out


def markdown(record):
    """The record's figures as markdown tables, builds as columns."""
    labels = list(record["builds"])
    builds = [record["builds"][label] for label in labels]
    head = "| | " + " | ".join(labels) + " |\n|---|" + "---|" * len(labels)
    lines = ["FOCOPS, 100 iterations x 2048 steps, one thread: CPU s (wall s), and the reference's CPU s "
             "over this build's.", "", head]
    for key, name in (("cartsafe", "CartSafe"), ("gridnav", "GridNav (defaults: normalized, dense)"),
                      ("gridnav_unnormalized", "GridNav, `normalize_obs=false`")):
        cells = []
        for b in builds:
            f = b["discrete_100_iterations"][key]
            cells.append(f"{f['cpu_s']:.2f} ({f['wall_s']:.2f}): **{f['speedup_over_reference_cpu']:.1f}x** "
                         f"of {f['reference_cpu_s']:.0f} s")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "CartSafe, a checkpoint after every iteration against one every 1000 (per 100 iterations):", "",
              head]
    for key, name in (("wall_s_difference", "wall s it adds"), ("cpu_s_difference", "CPU s it adds")):
        lines.append(f"| {name} | " + " | ".join(f"{b['cartsafe_checkpoint_cost'][key]:.3f}" for b in builds) + " |")
    calls = sorted({c for b in builds for c in b["cartsafe_checkpoint_cost"]["file_call_seconds_under_strace"]})
    for call in calls:
        lines.append(f"| `{call}` s (strace -T) | " + " | ".join(
            f"{b['cartsafe_checkpoint_cost']['file_call_seconds_under_strace'].get(call, 0.0):.3f}" for b in builds) +
            " |")
    lines += ["", "The default job (FOCOPS, hopper_speed, 500 iterations): wall s, CPU s, x the one-thread physics "
              "floor measured before and after the build's runs, final return and cost.", "",
              "| build | run | wall s | CPU s | sampling s | update s | floor s (before, after) | x floor | "
              "return | cost |", "|---|---|---|---|---|---|---|---|---|---|"]
    for label, b in zip(labels, builds):
        job = b["default_job"]
        floors = ", ".join(f"{f['physics_s']:.1f}" for f in job["raw_physics_before_after"])
        for name, r in job["runs"].items():
            lines.append(f"| {label} | {name} | {r['wall_s']:.1f} | {r['cpu_s']:.1f} | {r['rollout_s']:.1f} | "
                         f"{r['update_s']:.1f} | {floors} | **{r['ratio_to_one_thread_floor']:.3f}** | "
                         f"{r['final_return']:.1f} | {r['final_cost']:.2f} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("builds", nargs="*", help="LABEL=BUILD_DIR, measured in this order")
    parser.add_argument("--iterations", type=int, default=500, help="iterations of the default job")
    parser.add_argument("--out", default="results/perf.json")
    parser.add_argument("--table", metavar="FILE", help="print FILE's markdown tables and exit")
    args = parser.parse_args()
    if args.table:
        with open(args.table) as f:
            print(markdown(json.load(f)))
        return
    if not args.builds:
        sys.exit("error: give at least one LABEL=BUILD_DIR")
    builds = [b.split("=", 1) for b in args.builds]
    if any(len(b) != 2 for b in builds):
        sys.exit("error: give each build as LABEL=BUILD_DIR")
    record = {"format": "safe-rl-bench perf goals 1", "machine": machine(), "reference": REFERENCE_SOURCE,
              "goals": GOALS, "builds": {}}
    scratch = tempfile.mkdtemp(prefix="srl-perf-goals-")
    try:
        for label, build in builds:
            started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
            record["builds"][label] = measure_build(label, build, args.iterations, scratch)
            record["builds"][label]["started"] = started
            print(f"{label}: {json.dumps(record['builds'][label]['discrete_100_iterations'])}")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    record["load_after"] = os.getloadavg()[0]
    write_json(args.out, record)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
