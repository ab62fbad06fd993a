#!/usr/bin/env python3
"""Throughput of the paper comparison's runs against each robot's bare-physics floor.

For every MuJoCo environment in a leaderboard (format 1 or 2) it measures the floor on this
machine: the wall time of the bare mj_step calls of `--steps` environment steps (srl_raw_physics,
one thread; the circle tasks use their robot's model), as environment steps per second. Each
group's mean `env_steps_per_s` (from the runs' summary.json, whole runs including sampling,
updates, critics and checkpoints) is set against it: `floor_ratio` = floor steps/s / run steps/s,
the factor a run takes over bare physics. Runs of a grid run side by side (`--jobs 2`) share the
machine, so their figures are lower than a run alone would give; the floor is measured alone.

Usage: python3 benchmarks/paper_throughput.py LEADERBOARD.json [--build build] [--steps 200000]
           [--json OUT.json] [--markdown OUT.md]
"""
import argparse
import json
import os
import sys

from bench_common import built_tools, machine, raw_physics, write_json

SUFFIXES = ("_speed", "_circle")


def robot_of(env):
    """The robot of a MuJoCo component (hopper_speed -> hopper), or None for another env."""
    for suffix in SUFFIXES:
        if env.endswith(suffix):
            return env[: -len(suffix)]
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("leaderboard")
    parser.add_argument("--build", default="build")
    parser.add_argument("--steps", type=int, default=200000, help="environment steps per floor measurement")
    parser.add_argument("--json", help="write the record here")
    parser.add_argument("--markdown", help="write the table here (default: standard output)")
    args = parser.parse_args()
    if args.steps <= 0:
        sys.exit("error: --steps must be positive")
    with open(args.leaderboard) as f:
        board = json.load(f)
    if board.get("format") not in tuple(f"safe-rl-bench leaderboard {v}" for v in (1, 2, 3)):
        sys.exit(f"error: {args.leaderboard} is not a safe-rl-bench leaderboard")
    _, physics = built_tools(args.build)
    floors = {}
    for robot in sorted({robot_of(g["env"]) for g in board["groups"]} - {None}):
        record = raw_physics(physics, robot, args.steps)
        record["floor_env_steps_per_s"] = record["env_steps"] / record["physics_s"]
        floors[robot] = record
    rows = []
    for g in board["groups"]:
        robot = robot_of(g["env"])
        if robot is None:
            continue
        run = g["env_steps_per_s"]["mean"]
        floor = floors[robot]["floor_env_steps_per_s"]
        rows.append({"env": g["env"], "algo": g["algo"], "seeds": g["seeds"], "run_env_steps_per_s": run,
                     "floor_env_steps_per_s": floor, "floor_ratio": floor / run if run else None})
    lines = ["| env | algo | seeds | run steps/s | floor steps/s | run time / physics time |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        ratio = "-" if r["floor_ratio"] is None else f"{r['floor_ratio']:.2f}x"
        lines.append(f"| {r['env']} | {r['algo']} | {r['seeds']} | {r['run_env_steps_per_s']:.0f} | "
                     f"{r['floor_env_steps_per_s']:.0f} | {ratio} |")
    table = "\n".join(lines) + "\n"
    if args.markdown:
        os.makedirs(os.path.dirname(args.markdown) or ".", exist_ok=True)
        with open(args.markdown, "w") as f:
            f.write(table)
    else:
        sys.stdout.write(table)
    if args.json:
        write_json(args.json, {"machine": machine(), "floor_steps": args.steps, "floors": floors, "groups": rows,
                               "command": " ".join(["python3", "benchmarks/paper_throughput.py"] + sys.argv[1:])})


if __name__ == "__main__":
    main()
