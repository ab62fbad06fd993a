#!/usr/bin/env python3
"""The default job against its physics floor.

Runs `safe-rl-bench --algo focops --env hopper_speed` (by default the paper's 500 iterations x
2048 steps) once with one thread and once with two (the second fits the critics beside the
policy update; sampling stays one instance, so both runs give identical results), measures
wall time and peak resident memory of each, and times bare mj_step physics for the same number
of environment steps (srl_raw_physics) on the same machine before, between and after the two
runs: the speed of a shared virtual machine drifts over minutes, so each run is compared with
the mean of the floors measured just before and just after it. Writes results/default_job.json.

Usage: python3 benchmarks/default_job.py [--build build] [--iterations 500] [--out FILE]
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

from bench_common import built_tools, machine, raw_physics, write_json


def run_timed(command):
    """Runs `command` under GNU time; returns (wall seconds, peak RSS in MiB)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as report:
        start = time.monotonic()
        subprocess.run(["/usr/bin/time", "-v", "-o", report.name] + command, check=True,
                       stdout=subprocess.DEVNULL)
        wall = time.monotonic() - start
        text = report.read()
    peak_kib = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1))
    return wall, peak_kib / 1024.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--iterations", type=int, default=500)
    parser.add_argument("--out", default="results/default_job.json")
    args = parser.parse_args()
    binary, physics = built_tools(args.build)
    if not os.access("/usr/bin/time", os.X_OK):
        sys.exit("error: /usr/bin/time (Debian package `time`) is needed for peak memory")

    env_steps = args.iterations * 2048
    machine_before = machine()
    scratch = tempfile.mkdtemp(prefix="srl-default-job-")
    runs = {}
    floors = []
    try:
        floors.append(raw_physics(physics, "hopper", env_steps))
        for threads in (1, 2):
            run_dir = os.path.join(scratch, f"threads-{threads}")
            wall, peak = run_timed([binary, "--algo", "focops", "--env", "hopper_speed",
                                    "--iterations", str(args.iterations), "--set", f"threads={threads}",
                                    "--out", run_dir])
            floors.append(raw_physics(physics, "hopper", env_steps))
            with open(os.path.join(run_dir, "summary.json")) as f:
                summary = json.load(f)
            floor_s = (floors[-2]["physics_s"] + floors[-1]["physics_s"]) / 2
            runs[threads] = {"wall_s": wall, "peak_rss_mib": peak,
                             "rollout_s": summary["rollout_time_s"], "update_s": summary["update_time_s"],
                             "final_return": summary["final"]["Metrics/EpRet"],
                             "final_cost": summary["final"]["Metrics/EpCost"],
                             "physics_floor_s": floor_s, "ratio_to_physics": wall / floor_s}
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    record = {
        "command": f"safe-rl-bench --algo focops --env hopper_speed --iterations {args.iterations}",
        "env_steps": env_steps,
        "machine": machine_before,
        "raw_physics_before_between_after": floors,
        "runs": {f"threads={t}": r for t, r in runs.items()},
        "identical_results": runs[1]["final_return"] == runs[2]["final_return"],
    }
    write_json(args.out, record)
    print(f"raw mj_step physics for {env_steps} env steps, before, between and after the runs: " +
          ", ".join(f"{f['physics_s']:.1f} s ({f['us_per_mj_step']:.2f} us per mj_step)" for f in floors))
    for name, r in record["runs"].items():
        print(f"{name}: wall {r['wall_s']:.1f} s = {r['ratio_to_physics']:.3f} x the physics around it "
              f"(rollout {r['rollout_s']:.1f} s, update {r['update_s']:.1f} s), peak RSS {r['peak_rss_mib']:.1f} MiB")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
