#!/usr/bin/env python3
"""Throughput of the paper comparison's runs against each robot's bare-physics floor.

For every MuJoCo environment in a leaderboard (format 1 to 4) it measures the floor on this
machine: the wall time of the bare mj_step calls of `--steps` environment steps (srl_raw_physics,
one thread; the circle tasks use their robot's model), as environment steps per second. Each
group's mean `env_steps_per_s` (from the runs' summary.json, whole runs including sampling,
updates, critics and checkpoints) is set against it: `floor_ratio` = floor steps/s / run steps/s,
the factor a run takes over bare physics. Runs of a grid run side by side (`--jobs 2`) share the
machine, so their figures are lower than a run alone would give; the floor is measured alone.
So each group is also probed alone: its first run's configuration trained afresh for
`--probe-iterations` iterations with nothing beside it, right after the robot's floor (the
probe's early iterations reset more often than a trained policy does, as the floor's random
controls do).

Usage: python3 benchmarks/paper_throughput.py LEADERBOARD.json [--build build] [--steps 200000]
           [--probe-iterations 10] [--json OUT.json] [--markdown OUT.md]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

from bench_common import built_tools, machine, raw_physics, write_json

SUFFIXES = ("_speed", "_circle")


def robot_of(env):
    """The robot of a MuJoCo component (hopper_speed -> hopper), or None for another env."""
    for suffix in SUFFIXES:
        if env.endswith(suffix):
            return env[: -len(suffix)]
    return None


def probe_config(run_dir, iterations):
    """The training configuration of the run in `run_dir` (its config.json's host, algo and env keys,
    unset ones left to their defaults) with `iterations` iterations and no trace."""
    with open(os.path.join(run_dir, "config.json")) as f:
        config = json.load(f)
    probe = {k: v for k, v in config["host"].items() if v is not None}
    probe.update(iterations=iterations, trace_iterations=[])
    for part in ("algo", "env"):
        probe[part] = {k: v for k, v in config[part]["config"].items() if v is not None}
    return config["algo"]["name"], config["env"]["name"], probe


def probe_steps_per_s(binary, run_dir, iterations, scratch):
    """Environment steps per second of `iterations` iterations of the run's configuration, alone."""
    algo, env, config = probe_config(run_dir, iterations)
    config_file = os.path.join(scratch, "probe.json")
    with open(config_file, "w") as f:
        json.dump(config, f)
    out = os.path.join(scratch, "run")
    shutil.rmtree(out, ignore_errors=True)
    done = subprocess.run([binary, "train", "--algo", algo, "--env", env, "--config", config_file, "--out", out],
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"error: the probe of {run_dir} failed:\n{done.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)["env_steps_per_s"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("leaderboard")
    parser.add_argument("--build", default="build")
    parser.add_argument("--steps", type=int, default=200000, help="environment steps per floor measurement")
    parser.add_argument("--probe-iterations", type=int, default=10,
                        help="iterations of each group's probe run alone (0: no probes)")
    parser.add_argument("--json", help="write the record here")
    parser.add_argument("--markdown", help="write the table here (default: standard output)")
    args = parser.parse_args()
    if args.steps <= 0:
        sys.exit("error: --steps must be positive")
    if args.probe_iterations < 0:
        sys.exit("error: --probe-iterations must not be negative")
    try:
        with open(args.leaderboard) as f:
            board = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"error: cannot read the leaderboard {args.leaderboard}: {e}")
    if board.get("format") not in tuple(f"safe-rl-bench leaderboard {v}" for v in (1, 2, 3, 4)):
        sys.exit(f"error: {args.leaderboard} is not a safe-rl-bench leaderboard")
    binary, physics = built_tools(args.build)
    machine_before = machine()
    groups = {}
    for g in board["groups"]:
        robot = robot_of(g["env"])
        if robot is not None:
            groups.setdefault(robot, []).append(g)
    floors = {}
    rows = []
    scratch = tempfile.mkdtemp(prefix="srl-paper-throughput-")
    try:
        for robot in sorted(groups):
            record = raw_physics(physics, robot, args.steps)
            record["floor_env_steps_per_s"] = record["env_steps"] / record["physics_s"]
            floors[robot] = record
            floor = record["floor_env_steps_per_s"]
            for g in groups[robot]:
                run = g["env_steps_per_s"]["mean"]
                row = {"env": g["env"], "algo": g["algo"], "setting": g["setting"], "seeds": g["seeds"],
                       "run_env_steps_per_s": run, "floor_env_steps_per_s": floor,
                       "floor_ratio": floor / run if run else None}
                if args.probe_iterations:
                    probe = probe_steps_per_s(binary, g["runs"][0], args.probe_iterations, scratch)
                    row.update(probe_env_steps_per_s=probe, probe_floor_ratio=floor / probe if probe else None)
                rows.append(row)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    ratio = lambda r: "-" if r is None else f"{r:.2f}x"
    columns = [("env", lambda r: r["env"]), ("algo", lambda r: r["algo"]), ("seeds", lambda r: str(r["seeds"])),
               ("floor steps/s", lambda r: f"{r['floor_env_steps_per_s']:.0f}")]
    if args.probe_iterations:
        columns += [("alone steps/s", lambda r: f"{r['probe_env_steps_per_s']:.0f}"),
                    ("alone / physics", lambda r: ratio(r["probe_floor_ratio"]))]
    columns += [("grid steps/s", lambda r: f"{r['run_env_steps_per_s']:.0f}"),
                ("grid / physics", lambda r: ratio(r["floor_ratio"]))]
    lines = ["| " + " | ".join(name for name, _ in columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(r) for _, cell in columns) + " |" for r in rows]
    table = "\n".join(lines) + "\n"
    if args.markdown:
        os.makedirs(os.path.dirname(args.markdown) or ".", exist_ok=True)
        with open(args.markdown, "w") as f:
            f.write(table)
    else:
        sys.stdout.write(table)
    if args.json:
        write_json(args.json, {"machine": machine_before, "floor_steps": args.steps,
                               "probe_iterations": args.probe_iterations, "floors": floors, "groups": rows,
                               "command": " ".join(["python3", "benchmarks/paper_throughput.py"] + sys.argv[1:])})


if __name__ == "__main__":
    main()
