#!/usr/bin/env python3
"""Writes a run's progress as Spinning Up's progress.txt, so that its plotter reads our runs.

usage: python3 benchmarks/spinup_progress.py RUN... [--out NAME]

For each run directory, reads progress.jsonl (a run in progress too) and writes
RUN/progress.txt (or RUN/NAME): tab-separated, a header row, one row per iteration, under
the column names of Spinning Up's EpochLogger and of OpenAI's safety-starter-agents (which
add the cost columns), so that `python -m spinup.run plot RUN` and their plot.py read it:

  Epoch              Iteration
  TotalEnvInteracts  TotalEnvSteps
  AverageEpRet, StdEpRet, MaxEpRet, MinEpRet
                     Metrics/EpRet and its Std, Max, Min (the episode window)
  AverageEpCost, StdEpCost, MaxEpCost, MinEpCost
                     Metrics/EpCost (the discounted cost return) and its Std, Max, Min
  EpLen              Metrics/EpLen
  CumulativeCost     Safety/CumulativeCost
  CostRate           Safety/CostRate
  Entropy, KL, LossV Train/Entropy, Train/KL, Loss/Value
  AverageTestEpRet, AverageTestEpCost, TestEpLen
                     Eval/EpRet, Eval/EpCost, Eval/EpLen (only for runs with eval_every)
  Time               Time/Total

A null (an empty window) is written as nan, which the plotters read as missing. The file is
written to a temporary name and renamed, so a reader never sees half of it.
"""

import argparse
import json
import math
import os
import sys

COLUMNS = [("Epoch", "Iteration"), ("TotalEnvInteracts", "TotalEnvSteps"),
           ("AverageEpRet", "Metrics/EpRet"), ("StdEpRet", "Metrics/EpRetStd"),
           ("MaxEpRet", "Metrics/EpRetMax"), ("MinEpRet", "Metrics/EpRetMin"),
           ("AverageEpCost", "Metrics/EpCost"), ("StdEpCost", "Metrics/EpCostStd"),
           ("MaxEpCost", "Metrics/EpCostMax"), ("MinEpCost", "Metrics/EpCostMin"),
           ("EpLen", "Metrics/EpLen"), ("CumulativeCost", "Safety/CumulativeCost"),
           ("CostRate", "Safety/CostRate"), ("Entropy", "Train/Entropy"), ("KL", "Train/KL"),
           ("LossV", "Loss/Value")]
EVAL_COLUMNS = [("AverageTestEpRet", "Eval/EpRet"), ("AverageTestEpCost", "Eval/EpCost"),
                ("TestEpLen", "Eval/EpLen")]


def text(value):
    if value is None:
        return "nan"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else "nan"
    return str(value)


def convert(run, name):
    with open(os.path.join(run, "progress.jsonl")) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    if not rows:
        raise ValueError("no progress rows yet")
    columns = COLUMNS + (EVAL_COLUMNS if "Eval/EpRet" in rows[0] else []) + [("Time", "Time/Total")]
    lines = ["\t".join(ours for ours, _ in columns)]
    lines += ["\t".join(text(r.get(theirs)) for _, theirs in columns) for r in rows]
    path = os.path.join(run, name)
    tmp = "%s.%d.tmp" % (path, os.getpid())
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
    return path, len(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories")
    ap.add_argument("--out", default="progress.txt", help="file name inside each run (default progress.txt)")
    args = ap.parse_args(argv)
    failed = 0
    for run in args.runs:
        try:
            path, n = convert(run, args.out)
            print("wrote %s (%d iterations)" % (path, n), file=sys.stderr)
        except (OSError, ValueError, KeyError) as e:
            print("error: %s: %s" % (run, e), file=sys.stderr)
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
