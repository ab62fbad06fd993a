#!/usr/bin/env python3
"""Training-window figures of finished runs against a deterministic evaluation of their final policy.

usage: python3 benchmarks/eval_table.py RUNS... [--episodes N] [--bin PATH] [--copy-to DIR --base BASE]
                                        [--out FILE.md]

RUNS are run directories or folders searched for them (a run directory holds config.json
and summary.json: unfinished runs are left out). For each run it calls
`safe-rl-bench eval RUN --episodes N` (default 10; mode mean: the Gaussian's mean, full
episodes to termination or the time limit, the run's frozen observation statistics),
which writes RUN/eval/latest-mean.json, unless that file exists already for the same
episode count. It then prints a markdown table per environment and cost limit, one row per
algorithm, means over seeds:

  train return, train cost   the training window's final figures: the mean of
                             Metrics/EpRet and Metrics/EpCost over the last 10 iterations
                             (the leaderboard's default window), sampled actions
  eval return, eval cost     the evaluation's mean return and mean discounted cost return
  eval - train               the gain of acting deterministically, in return
  within limit               seeds whose mean evaluation cost is at most the limit

--copy-to DIR copies each eval file to DIR/<the run's path relative to --base>/eval/, so
that the evaluations can be committed beside published runs.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

sys.dont_write_bytecode = True
WINDOW = 10


def find_runs(roots):
    runs = []
    for root in roots:
        for d, _, files in os.walk(root):
            if "config.json" in files and "summary.json" in files:
                runs.append(d)
    return sorted(set(runs))


def evaluate(binary, run, episodes):
    path = os.path.join(run, "eval", "latest-mean.json")
    if os.path.exists(path):
        with open(path) as f:
            doc = json.load(f)
        if len(doc["episodes"]) == episodes:
            return doc
    subprocess.run([binary, "eval", run, "--episodes", str(episodes)], check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        return json.load(f)


def window_means(run):
    with open(os.path.join(run, "progress.jsonl")) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    tail = rows[-WINDOW:]
    return (statistics.fmean(r["Metrics/EpRet"] for r in tail), statistics.fmean(r["Metrics/EpCost"] for r in tail))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--bin", default="build/framework/safe-rl-bench")
    parser.add_argument("--copy-to")
    parser.add_argument("--base", default=".")
    parser.add_argument("--out")
    args = parser.parse_args()

    groups = {}
    for run in find_runs(args.runs):
        with open(os.path.join(run, "config.json")) as f:
            config = json.load(f)
        doc = evaluate(args.bin, run, args.episodes)
        train_ret, train_cost = window_means(run)
        key = (config["env"]["name"], config["resolved"]["cost_limit"])
        groups.setdefault(key, {}).setdefault(config["algo"]["name"], []).append(
            (train_ret, train_cost, doc["return"]["mean"], doc["cost_return"]["mean"], doc["within_limit"]))
        if args.copy_to:
            dst = os.path.join(args.copy_to, os.path.relpath(run, args.base), "eval")
            os.makedirs(dst, exist_ok=True)
            shutil.copy(os.path.join(run, "eval", "latest-mean.json"), dst)

    lines = []
    for (env, limit), algos in sorted(groups.items()):
        lines += ["", f"### {env}, limit {limit:g} ({args.episodes} deterministic episodes per seed)", "",
                  "| Algorithm | Seeds | Train return | Eval return | Eval - train | Train cost | Eval cost "
                  "| Eval within limit |", "|---|---|---|---|---|---|---|---|"]
        for algo, rows in sorted(algos.items()):
            col = list(zip(*rows))
            tr, tc, er, ec = (statistics.fmean(c) for c in col[:4])
            lines.append(f"| {algo} | {len(rows)} | {tr:.1f} | {er:.1f} | {er - tr:+.1f} | {tc:.1f} | {ec:.1f} "
                         f"| {sum(col[4])} of {len(rows)} |")
    text = "\n".join(lines).lstrip("\n") + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
