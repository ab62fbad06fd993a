#!/usr/bin/env python3
"""Performance record of the pipeline on the machine at hand.

For every algorithm on CartSafe, GridNav and Hopper (hopper_speed) it trains a short run
through the real binary (default 20 iterations x 2048 steps, one thread) and reads back, per
iteration after the first `--warmup` ones, the sampling time (Time/Rollout: environment steps,
policy inference, normalization) and the update time (Time/Update: advantages, both critics,
the algorithm's update). It reports medians: sampling env steps/s, update ms per iteration and
whole-iteration ms, and for Hopper the ratio of the whole iteration to bare mj_step physics for
the same number of steps (srl_raw_physics). Output: results/perf_algorithms.json (with the machine) and a
markdown table on standard output.

Usage: python3 benchmarks/perf_record.py [--build build] [--iterations 20] [--out results/perf_algorithms.json]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

from bench_common import built_tools, machine, raw_physics, write_json

ALGOS = ["ppo", "ppo_lagrangian", "focops", "cpo", "trpo_lagrangian", "pcpo"]
ENVS = ["cartsafe", "gridnav", "hopper_speed"]


def measure(binary, algo, env, iterations, warmup, scratch):
    run = os.path.join(scratch, f"{env}-{algo}")
    subprocess.run([binary, "train", "--algo", algo, "--env", env, "--iterations", str(iterations),
                    "--out", run], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(run, "progress.jsonl")) as f:
        rows = [json.loads(line) for line in f][warmup:]
    steps = rows[1]["TotalEnvSteps"] - rows[0]["TotalEnvSteps"]
    rollout = statistics.median(r["Time/Rollout"] for r in rows)
    update = statistics.median(r["Time/Update"] for r in rows)
    return {"algo": algo, "env": env, "steps_per_iteration": steps, "iterations_measured": len(rows),
            "sampling_env_steps_per_s": steps / rollout, "sampling_ms": 1e3 * rollout,
            "update_ms": 1e3 * update, "iteration_ms": 1e3 * (rollout + update)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--warmup", type=int, default=2)
    parser.add_argument("--out", default="results/perf_algorithms.json")
    args = parser.parse_args()
    binary, physics = built_tools(args.build)
    record = {"format": "safe-rl-bench perf 1", "machine": machine(), "threads": 1, "rows": []}
    scratch = tempfile.mkdtemp(prefix="srl-perf-")
    try:
        for env in ENVS:
            for algo in ALGOS:
                record["rows"].append(measure(binary, algo, env, args.iterations, args.warmup, scratch))
        floor = raw_physics(physics, "hopper", 204800)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    physics_ms = 1e3 * floor["physics_s"] / floor["env_steps"] * 2048
    record["hopper_raw_physics"] = dict(floor, ms_per_2048_steps=physics_ms)
    for row in record["rows"]:
        if row["env"] == "hopper_speed":
            row["ratio_to_raw_physics"] = row["iteration_ms"] / physics_ms
    write_json(args.out, record)
    print(f"Machine: {record['machine']['cpu']}, {record['machine']['logical_cores']} logical cores, "
          f"one thread; medians over {args.iterations - args.warmup} iterations of 2048 steps.\n")
    print("| env | algo | sampling env steps/s | sampling ms | update ms | iteration ms | / raw physics |")
    print("|---|---|---|---|---|---|---|")
    for r in record["rows"]:
        ratio = f"{r['ratio_to_raw_physics']:.2f}x" if "ratio_to_raw_physics" in r else ""
        print(f"| {r['env']} | {r['algo']} | {r['sampling_env_steps_per_s']:,.0f} | {r['sampling_ms']:.1f} | "
              f"{r['update_ms']:.1f} | {r['iteration_ms']:.1f} | {ratio} |")
    print(f"\nBare mj_step physics for 2048 Hopper steps: {physics_ms:.1f} ms "
          f"({floor['us_per_mj_step']:.2f} us per mj_step). Wrote {args.out}.")


if __name__ == "__main__":
    main()
