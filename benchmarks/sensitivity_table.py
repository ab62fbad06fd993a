#!/usr/bin/env python3
"""Sensitivity of FOCOPS to its two extra hyperparameters, from a leaderboard JSON.

For each environment (and cost convention) in the leaderboard, the FOCOPS groups are split
into the lambda sweep (nu_max at its default 2) and the nu_max sweep (lambda at its default
1.5); the default point (1.5, 2) belongs to both. For each sweep it prints, per value, the
final return and cost (mean +- std over seeds) and the degradation from the best value of
the sweep, (R_best - R) / |R_best|, and then the average degradation over the other
values, the figure the FOCOPS paper reports (7.4 % for lambda, 0.3 % for nu_max).
Values are read from each group's first run's config.json.

Usage: python3 benchmarks/sensitivity_table.py LEADERBOARD.json [--md OUT.md]
"""
import argparse
import json
import os
import sys

DEFAULT_LAMBDA, DEFAULT_NU_MAX = 1.5, 2.0


def algo_config(group):
    with open(os.path.join(group["runs"][0], "config.json")) as f:
        return json.load(f)["algo"]["config"]


def sweep_table(title, key, groups):
    rows = sorted(groups, key=lambda g: g[0])
    best = max(rows, key=lambda g: g[1]["final_return"]["mean"])
    best_return = best[1]["final_return"]["mean"]
    lines = [f"**{title}**", "", f"| {key} | seeds | final return | final cost (limit) | degradation from best |",
             "|---|---|---|---|---|"]
    others = []
    for value, g in rows:
        r = g["final_return"]["mean"]
        degradation = (best_return - r) / abs(best_return)
        if g is not best[1]:
            others.append(degradation)
        shown = "inf" if value >= 1e8 else f"{value:g}"
        lines.append(f"| {shown}{' (best)' if g is best[1] else ''} | {g['seeds']} | {r:.1f} +- {g['final_return']['std']:.1f} | "
                     f"{g['final_cost']['mean']:.2f} +- {g['final_cost']['std']:.2f} ({g['cost_limit']:g}) | "
                     f"{100 * degradation:.1f} % |")
    average = 100 * sum(others) / len(others) if others else float("nan")
    lines += ["", f"Average degradation from the best {key}: {average:.1f} %", ""]
    return lines, average


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("leaderboard")
    parser.add_argument("--md", help="also write the tables to this markdown file")
    args = parser.parse_args()
    with open(args.leaderboard) as f:
        board = json.load(f)
    by_env = {}
    for g in board["groups"]:
        if g["algo"] != "focops":
            continue
        c = algo_config(g)
        by_env.setdefault((g["env"], g["cost_convention"]), []).append((c["lambda"], c["nu_max"], g))
    if not by_env:
        sys.exit("error: no focops groups in " + args.leaderboard)
    out = []
    for (env, convention), groups in sorted(by_env.items()):
        lambdas = [(lam, g) for lam, nu, g in groups if nu == DEFAULT_NU_MAX]
        nu_maxes = [(nu, g) for lam, nu, g in groups if lam == DEFAULT_LAMBDA]
        out += [f"### {env} ({convention} cost)", ""]
        for title, key, sweep in (("lambda, nu_max = 2", "lambda", lambdas), ("nu_max, lambda = 1.5", "nu_max", nu_maxes)):
            if len(sweep) > 1:
                out += sweep_table(title, key, sweep)[0]
    text = "\n".join(out)
    print(text)
    if args.md:
        with open(args.md, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
