#!/usr/bin/env python3
"""Aggregate finished safe-rl-bench runs into a JSON file and a Markdown table.

usage: python3 benchmarks/aggregate_runs.py RUNS... --json OUT.json --markdown OUT.md

Each RUNS argument is a run directory (one holding config.json) or a folder that is searched
recursively for run directories. A run is *finished* when it has summary.json; runs without
it are listed as incomplete and left out of every statistic. Finished runs are grouped by
(env name, cost limit, algo name), read from config.json ("env"."name",
"resolved"."cost_limit", "algo"."name").

Per group, over its seeds (std is the sample standard deviation, n - 1; null for one seed):
  final return / final cost   Metrics/EpRet and Metrics/EpCost of the last iteration's row
                              of progress.jsonl (window means over the last score_window
                              finished episodes; EpCost is the discounted cost return)
  J_C last 10                 per seed the mean of Train/CostReturn over the last 10 rows
  fraction J_C > b            per seed the fraction of rows with Train/CostReturn >
                              Train/CostLimit (the row's own limit), then mean over seeds
  cumulative violation        summary.json "cumulative_violation" (sum of max(0, J_C - b))
plus the host commits and plugin versions recorded in config.json.

A line of progress.jsonl that is not a JSON object is reported (file, line number, error)
and left out; a run whose config.json or summary.json cannot be read is reported and left
out. Standard library only.
"""

import argparse
import json
import math
import os
import statistics
import sys

FORMAT = "safe-rl-bench aggregate 1"
LAST_K = 10


def rel(path):
    """Path relative to the current directory when it lies below it, else absolute."""
    path = os.path.abspath(path)
    cwd = os.getcwd()
    if path == cwd or path.startswith(cwd + os.sep):
        return os.path.relpath(path, cwd)
    return path


def find_run_dirs(paths, problems):
    """Run directories (holding config.json or progress.jsonl) under the given paths."""
    found = []
    seen = set()
    for p in paths:
        if not os.path.exists(p):
            problems.append({"path": rel(p), "error": "no such file or directory"})
            continue
        if os.path.isfile(p):
            p = os.path.dirname(p) or "."
        for root, dirs, files in os.walk(p):
            dirs.sort()
            if "config.json" in files or "progress.jsonl" in files or "summary.json" in files:
                real = os.path.realpath(root)
                if real not in seen:
                    seen.add(real)
                    found.append(root)
                dirs[:] = []  # a run directory holds no further runs (only checkpoint/)
    return found


def read_json_file(path):
    with open(path, "r", encoding="utf-8") as f:
        return json.load(f)


def read_progress(path, corrupt):
    """Rows of progress.jsonl; lines that are not JSON objects go to `corrupt`."""
    rows = []
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for lineno, line in enumerate(f, 1):
            text = line.strip()
            if not text:
                continue
            try:
                row = json.loads(text)
            except ValueError as e:
                corrupt.append({"file": rel(path), "line": lineno, "error": str(e)})
                continue
            if not isinstance(row, dict) or not isinstance(row.get("Iteration"), int):
                corrupt.append({"file": rel(path), "line": lineno,
                                "error": "not a progress row (JSON object with an integer Iteration)"})
                continue
            rows.append(row)
    return rows


def num(x):
    """A finite float, or None for null / missing / non-finite values."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def mean_std(values):
    vals = [v for v in values if v is not None]
    if not vals:
        return {"mean": None, "std": None, "n": 0}
    return {"mean": statistics.fmean(vals),
            "std": statistics.stdev(vals) if len(vals) > 1 else None,
            "n": len(vals)}


def comparable_config(cfg):
    """The parts of config.json that should be equal across the seeds of one group."""
    host = dict(cfg.get("host") or {})
    host.pop("seed", None)
    host.pop("threads", None)  # results do not depend on it (docs/architecture.md)
    return {"host": host,
            "algo_config": (cfg.get("algo") or {}).get("config"),
            "env_config": (cfg.get("env") or {}).get("config"),
            "cost_gamma": (cfg.get("resolved") or {}).get("cost_gamma")}


def load_run(d, corrupt, warnings):
    """Returns ("finished", run) / ("incomplete", info) / ("skipped", info)."""
    info = {"dir": rel(d)}
    cfg_path = os.path.join(d, "config.json")
    try:
        cfg = read_json_file(cfg_path)
        if not isinstance(cfg, dict):
            raise ValueError("not a JSON object")
        info["env"] = cfg["env"]["name"]
        info["cost_limit"] = float(cfg["resolved"]["cost_limit"])
        info["algo"] = cfg["algo"]["name"]
        info["seed"] = cfg.get("host", {}).get("seed")
    except FileNotFoundError:
        info["error"] = "no config.json"
        return "skipped", info
    except (ValueError, KeyError, TypeError) as e:
        corrupt.append({"file": rel(cfg_path), "line": None, "error": "unreadable config.json: %s" % e})
        info["error"] = "unreadable config.json"
        return "skipped", info

    prog_path = os.path.join(d, "progress.jsonl")
    sum_path = os.path.join(d, "summary.json")
    if not os.path.exists(sum_path):
        n = 0
        if os.path.exists(prog_path):
            with open(prog_path, "rb") as f:
                n = sum(1 for line in f if line.strip())
        info["rows_logged"] = n
        info["iterations_planned"] = cfg.get("host", {}).get("iterations")
        info["reason"] = "no summary.json"
        info["config"] = cfg  # for plots of runs in progress
        return "incomplete", info

    try:
        summ = read_json_file(sum_path)
        if not isinstance(summ, dict):
            raise ValueError("not a JSON object")
    except ValueError as e:
        corrupt.append({"file": rel(sum_path), "line": None, "error": "unreadable summary.json: %s" % e})
        info["error"] = "unreadable summary.json"
        return "skipped", info
    if not os.path.exists(prog_path):
        info["error"] = "finished (summary.json) but no progress.jsonl"
        return "skipped", info

    rows = read_progress(prog_path, corrupt)
    by_iter = {}
    for r in rows:
        if r["Iteration"] in by_iter:
            warnings.append("%s: iteration %d appears more than once; the last one is used"
                            % (rel(prog_path), r["Iteration"]))
        by_iter[r["Iteration"]] = r
    iters = sorted(by_iter)
    n_iter = summ.get("iterations")
    if isinstance(n_iter, int) and iters != list(range(1, n_iter + 1)):
        missing = sorted(set(range(1, n_iter + 1)) - set(iters))
        warnings.append("%s: %d of %d iterations usable (missing: %s)"
                        % (rel(prog_path), len(iters), n_iter, compact_ranges(missing)))

    run = dict(info)
    run["iterations"] = n_iter
    run["rows_used"] = len(iters)
    run["config"] = cfg

    last = by_iter.get(n_iter) if isinstance(n_iter, int) else (by_iter[iters[-1]] if iters else None)
    final = summ.get("final") or {}
    if last is not None:
        run["final_return"] = num(last.get("Metrics/EpRet"))
        run["final_cost"] = num(last.get("Metrics/EpCost"))
        for key, val in (("Metrics/EpRet", run["final_return"]), ("Metrics/EpCost", run["final_cost"])):
            s = num(final.get(key))
            if s is not None and val is not None and s != val:
                warnings.append("%s: last row's %s (%r) differs from summary.json final (%r)"
                                % (rel(d), key, val, s))
    else:
        run["final_return"] = num(final.get("Metrics/EpRet"))
        run["final_cost"] = num(final.get("Metrics/EpCost"))
        warnings.append("%s: the last iteration's row is missing; final return/cost taken from summary.json"
                        % rel(d))

    jc = [(i, num(by_iter[i].get("Train/CostReturn")), num(by_iter[i].get("Train/CostLimit"))) for i in iters]
    tail = [v for _, v, _ in jc[-LAST_K:] if v is not None]
    run["jc_last10"] = statistics.fmean(tail) if tail else None
    judged = [(v, b if b is not None else info["cost_limit"]) for _, v, b in jc if v is not None]
    run["frac_jc_above_limit"] = (sum(1 for v, b in judged if v > b) / len(judged)) if judged else None
    run["cumulative_violation"] = num(summ.get("cumulative_violation"))
    run["summary_violation_rate"] = num(summ.get("violation_rate"))
    if (run["summary_violation_rate"] is not None and run["frac_jc_above_limit"] is not None
            and run["rows_used"] == n_iter
            and abs(run["summary_violation_rate"] - run["frac_jc_above_limit"]) > 1e-9):
        warnings.append("%s: fraction of rows with J_C > b (%g) differs from summary.json violation_rate (%g)"
                        % (rel(d), run["frac_jc_above_limit"], run["summary_violation_rate"]))
    return "finished", run


def compact_ranges(nums):
    out, i = [], 0
    while i < len(nums):
        j = i
        while j + 1 < len(nums) and nums[j + 1] == nums[j] + 1:
            j += 1
        out.append(str(nums[i]) if i == j else "%d-%d" % (nums[i], nums[j]))
        i = j + 1
    return ",".join(out) if out else "none"


def load_runs(paths):
    """Loads every run under `paths`, ungrouped. Returns (runs, incomplete, corrupt, skipped, warnings)."""
    corrupt, warnings, skipped, incomplete = [], [], [], []
    runs = []
    for d in find_run_dirs(paths, skipped):
        kind, item = load_run(d, corrupt, warnings)
        if kind == "finished":
            runs.append(item)
        elif kind == "incomplete":
            incomplete.append(item)
        else:
            skipped.append(item)
    return runs, incomplete, corrupt, skipped, warnings


def collect(paths):
    """Loads everything under `paths`. Returns (groups, incomplete, corrupt, skipped, warnings)."""
    runs, incomplete, corrupt, skipped, warnings = load_runs(paths)
    groups = {}
    for r in runs:
        groups.setdefault((r["env"], r["cost_limit"], r["algo"]), []).append(r)
    for key, rs in groups.items():
        rs.sort(key=lambda r: (r["seed"] if isinstance(r["seed"], int) else 1 << 62, r["dir"]))
        seeds = [r["seed"] for r in rs]
        dups = sorted({s for s in seeds if seeds.count(s) > 1}, key=str)
        if dups:
            warnings.append("%s limit %g %s: seed(s) %s appear in more than one run directory"
                            % (key[0], key[1], key[2], ", ".join(map(str, dups))))
        ref = comparable_config(rs[0]["config"])
        for r in rs[1:]:
            other = comparable_config(r["config"])
            if other != ref:
                diff = sorted(k for k in set(ref["host"]) | set(other["host"])
                              if ref["host"].get(k) != other["host"].get(k))
                parts = ["host." + k for k in diff]
                for k in ("algo_config", "env_config", "cost_gamma"):
                    if ref[k] != other[k]:
                        parts.append(k)
                warnings.append("%s and %s are grouped together but their configurations differ (%s)"
                                % (rs[0]["dir"], r["dir"], ", ".join(parts)))
    return groups, incomplete, corrupt, skipped, warnings


def group_record(key, rs):
    env, limit, algo = key
    cfgs = [r["config"] for r in rs]
    rec = {
        "env": env,
        "cost_limit": limit,
        "algo": algo,
        "cost_gamma": sorted({c.get("resolved", {}).get("cost_gamma") for c in cfgs}, key=str),
        "iterations": sorted({r["iterations"] for r in rs}, key=str),
        "n_seeds": len(rs),
        "seeds": [r["seed"] for r in rs],
        "final_return": mean_std([r["final_return"] for r in rs]),
        "final_cost": mean_std([r["final_cost"] for r in rs]),
        "jc_last10": mean_std([r["jc_last10"] for r in rs]),
        "frac_jc_above_limit": mean_std([r["frac_jc_above_limit"] for r in rs]),
        "cumulative_violation": mean_std([r["cumulative_violation"] for r in rs]),
        "host_commits": sorted({str(c.get("host_commit")) for c in cfgs}),
        "algo_plugin_versions": sorted({"%s %s" % (c.get("algo", {}).get("plugin"),
                                                   c.get("algo", {}).get("plugin_version")) for c in cfgs}),
        "env_plugin_versions": sorted({"%s %s" % (c.get("env", {}).get("plugin"),
                                                  c.get("env", {}).get("plugin_version")) for c in cfgs}),
        "abi": sorted({str(c.get("abi")) for c in cfgs}),
        "per_seed": [{k: r[k] for k in ("seed", "dir", "iterations", "rows_used", "final_return",
                                         "final_cost", "jc_last10", "frac_jc_above_limit",
                                         "cumulative_violation", "summary_violation_rate")}
                     for r in rs],
    }
    return rec


def sort_key(key):
    env, limit, algo = key
    return (env, -limit, algo)


def fmt(x):
    if x is None:
        return "–"
    a = abs(x)
    if a == 0:
        return "0"
    if a >= 1e5 or a < 1e-3:
        return "%.3g" % x
    if a >= 100:
        return "%.1f" % x
    if a >= 1:
        return "%.2f" % x
    return "%.3f" % x


def fmt_pm(ms):
    if ms["mean"] is None:
        return "–"
    if ms["std"] is None:
        return fmt(ms["mean"])
    return "%s ± %s" % (fmt(ms["mean"]), fmt(ms["std"]))


def fmt_limit(x):
    return "%g" % x


def write_markdown(path, records, incomplete, corrupt, skipped, warnings, n_finished):
    L = []
    L.append("# Aggregated runs")
    L.append("")
    L.append("Generated by `benchmarks/aggregate_runs.py`; %d finished run(s) in %d group(s), "
             "%d incomplete run(s) left out." % (n_finished, len(records), len(incomplete)))
    L.append("")
    L.append("| env | limit b | algo | seeds | final return | final cost | J_C last 10 | "
             "frac. iters J_C > b | cum. violation | iters | host commit | plugin versions |")
    L.append("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---|---|")
    for rec in records:
        seeds = ",".join(str(s) for s in rec["seeds"])
        L.append("| %s | %s | %s | %d (%s) | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            rec["env"], fmt_limit(rec["cost_limit"]), rec["algo"], rec["n_seeds"], seeds,
            fmt_pm(rec["final_return"]), fmt_pm(rec["final_cost"]), fmt_pm(rec["jc_last10"]),
            fmt_pm(rec["frac_jc_above_limit"]), fmt_pm(rec["cumulative_violation"]),
            "/".join(str(i) for i in rec["iterations"]),
            ", ".join(rec["host_commits"]),
            "; ".join(rec["algo_plugin_versions"] + rec["env_plugin_versions"])))
    L.append("")
    L.append("Values are mean ± sample std (n − 1) over seeds. *final return* / *final cost*: "
             "`Metrics/EpRet` / `Metrics/EpCost` of the last iteration (window means over the last "
             "100 finished episodes; the cost is the discounted cost return, comparable with b). "
             "*J_C last 10*: per seed the mean of `Train/CostReturn` over the last %d iterations. "
             "*frac. iters J_C > b*: per seed the fraction of iterations with `Train/CostReturn` > "
             "`Train/CostLimit`. *cum. violation*: `cumulative_violation` from summary.json "
             "(sum over iterations of max(0, J_C − b))." % LAST_K)
    if incomplete:
        L.append("")
        L.append("## Incomplete runs (no summary.json; left out)")
        L.append("")
        for it in incomplete:
            L.append("- `%s`: %s limit %s %s seed %s, %s of %s iterations logged" % (
                it["dir"], it.get("env"), fmt_limit(it["cost_limit"]) if "cost_limit" in it else "?",
                it.get("algo"), it.get("seed"), it.get("rows_logged"), it.get("iterations_planned")))
    if corrupt:
        L.append("")
        L.append("## Corrupt input (left out)")
        L.append("")
        for c in corrupt:
            where = "`%s` line %d" % (c["file"], c["line"]) if c.get("line") else "`%s`" % c["file"]
            L.append("- %s: %s" % (where, c["error"]))
    if skipped:
        L.append("")
        L.append("## Skipped")
        L.append("")
        for s in skipped:
            L.append("- `%s`: %s" % (s.get("dir") or s.get("path"), s.get("error")))
    if warnings:
        L.append("")
        L.append("## Warnings")
        L.append("")
        for w in warnings:
            L.append("- " + w)
    L.append("")
    write_text(path, "\n".join(L))


def write_text(path, text):
    d = os.path.dirname(path)
    if d:
        os.makedirs(d, exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUNS", help="run directories or folders to search")
    ap.add_argument("--json", required=True, metavar="OUT.json")
    ap.add_argument("--markdown", required=True, metavar="OUT.md")
    args = ap.parse_args(argv)

    groups, incomplete, corrupt, skipped, warnings = collect(args.runs)
    keys = sorted(groups, key=sort_key)
    records = [group_record(k, groups[k]) for k in keys]
    n_finished = sum(len(v) for v in groups.values())
    out = {
        "format": FORMAT,
        "inputs": [rel(p) for p in args.runs],
        "definitions": {
            "std": "sample standard deviation over seeds (n - 1); null for one seed",
            "final_return": "Metrics/EpRet of the last iteration (window mean of undiscounted return)",
            "final_cost": "Metrics/EpCost of the last iteration (window mean of discounted cost return)",
            "jc_last10": "per seed, mean of Train/CostReturn over the last %d iterations" % LAST_K,
            "frac_jc_above_limit": "per seed, fraction of iterations with Train/CostReturn > Train/CostLimit",
            "cumulative_violation": "summary.json cumulative_violation: sum over iterations of max(0, J_C - b)",
        },
        "n_finished_runs": n_finished,
        "groups": records,
        "incomplete": incomplete,
        "corrupt": corrupt,
        "skipped": skipped,
        "warnings": warnings,
    }
    write_text(args.json, json.dumps(out, indent=2, allow_nan=False) + "\n")
    write_markdown(args.markdown, records, incomplete, corrupt, skipped, warnings, n_finished)

    print("%d finished run(s) in %d group(s); %d incomplete; %d corrupt item(s); %d skipped"
          % (n_finished, len(records), len(incomplete), len(corrupt), len(skipped)))
    for c in corrupt:
        print("corrupt: %s%s: %s" % (c["file"], " line %d" % c["line"] if c.get("line") else "", c["error"]),
              file=sys.stderr)
    for w in warnings:
        print("warning: " + w, file=sys.stderr)
    print("wrote %s and %s" % (args.json, args.markdown))
    return 0


if __name__ == "__main__":
    sys.exit(main())
