#!/usr/bin/env python3
"""Learning curves of safe-rl-bench runs, one figure per (env, cost convention, cost limit).

usage: python3 benchmarks/plot_curves.py RUNS... --out DIR [--band minmax|std]
                                         [--x iterations|samples] [--cost-ymax Y]
                                         [--include-unfinished]

RUNS are run directories or folders searched recursively, exactly as for
benchmarks/aggregate_runs.py (whose loader this script uses: only finished runs, i.e. with
summary.json, are plotted; unfinished ones and corrupt progress lines are reported on stderr
and left out). --include-unfinished plots runs in progress too, each to its last logged
iteration (the mean and band at an iteration are over the seeds that reached it; the
subtitle counts the unfinished runs), so a grid can be watched while it runs. Runs are grouped by env name, cost convention (config.json env.config.cost,
e.g. "focops" or "indicator"; absent for the classic envs) and resolved cost limit. Per
group it writes <env>-<limit>.png/.svg (classic envs) or <env>-<convention>-<limit>.png/.svg,
with "-samples" appended under --x samples, holding two panels: Metrics/EpRet (window mean
of the undiscounted return) and Metrics/EpCost (window mean of the cost return, discounted
with the run's gamma_c) with the cost limit b as a dashed line, against iteration (default)
or environment steps (TotalEnvSteps, --x samples). One line per algorithm is the mean over
seeds; the shaded band is the min-max over seeds (default) or mean +- 1 sample std
(--band std); the title says which. If the runs of one algorithm in a figure differ in
other settings (e.g. FOCOPS's lambda in a sensitivity grid), each setting gets its own line,
labelled with the settings that differ; a run with the same settings and seed as one already
in its line is left out (reported). --cost-ymax Y cuts the cost axis at Y (e.g. when an
unconstrained baseline's cost dwarfs the limit); the panel title says so.

Needs matplotlib (Debian: python3-matplotlib). If the running interpreter lacks it and
/usr/bin/python3 has it, the script re-runs itself with /usr/bin/python3.
"""

import argparse
import json
import os
import statistics
import sys

sys.dont_write_bytecode = True  # no __pycache__ next to the scripts
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402
from plot_common import agg  # noqa: E402

X_KEYS = {"iterations": ("Iteration", "iteration"),
          "samples": ("TotalEnvSteps", "environment steps (samples)")}
# host keys that do not change what a run computes, and the limit the figures are split by
NEUTRAL_KEYS = {"host.trace_iterations", "host.checkpoint_every", "host.cost_limit"}


def read_curves(run, keys, x_key):
    """{key: {x: value}} for the columns `keys` of a finished run (nulls left out)."""
    corrupt = []  # already reported by the loader
    rows = agg.read_progress(os.path.join(run["dir"], "progress.jsonl"), corrupt)
    out = {k: {} for k in keys}
    for r in rows:
        x = agg.num(r.get(x_key))
        if x is None:
            continue
        for k in keys:
            v = agg.num(r.get(k))
            if v is not None:
                out[k][x] = v
    return out


def band_stats(curves, band):
    """Per x: mean over the seeds that have a value, and the band's lower/upper edge."""
    xs_all = sorted(set().union(*[c.keys() for c in curves]))
    xs, mean, lo, hi, counts = [], [], [], [], []
    for x in xs_all:
        vals = [c[x] for c in curves if x in c]
        m = statistics.fmean(vals)
        if band == "std":
            s = statistics.stdev(vals) if len(vals) > 1 else 0.0
            a, b = m - s, m + s
        else:
            a, b = min(vals), max(vals)
        xs.append(x)
        mean.append(m)
        lo.append(a)
        hi.append(b)
        counts.append(len(vals))
    return xs, mean, lo, hi, counts


def settings_of(run):
    """Flattened settings of a run that may tell two lines of one algorithm apart."""
    c = agg.comparable_config(run["config"])
    flat = {"host." + k: v for k, v in c["host"].items()}
    flat.update({"algo." + k: v for k, v in (c["algo_config"] or {}).items()})
    flat.update({"env." + k: v for k, v in (c["env_config"] or {}).items()})
    flat["cost_gamma"] = c["cost_gamma"]
    return {k: json.dumps(v, sort_keys=True) for k, v in flat.items() if k not in NEUTRAL_KEYS}


def split_by_setting(runs):
    """[(label, runs)] of one algorithm's runs, one entry per distinct setting.

    The label names the settings that differ between the entries ("" when there is one)."""
    flats = [settings_of(r) for r in runs]
    keys = sorted(set().union(*flats))
    varying = [k for k in keys if len({f.get(k) for f in flats}) > 1]
    parts = {}
    for r, f in zip(runs, flats):
        parts.setdefault(tuple(f.get(k, '"unset"') for k in varying), []).append(r)

    def order(item):
        vals = [json.loads(v) for v in item[0]]
        return tuple((0, v, "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0, str(v))
                     for v in vals)

    return [(pc.setting_text(list(zip(varying, vals))), rs) for vals, rs in sorted(parts.items(), key=order)]


def figure_groups(runs):
    """{(env, convention, limit): {algo: runs}}."""
    out = {}
    for r in runs:
        key = (r["env"], pc.cost_convention(r["config"]), r["cost_limit"])
        out.setdefault(key, {}).setdefault(r["algo"], []).append(r)
    for by_algo in out.values():
        for rs in by_algo.values():
            rs.sort(key=lambda r: (r["seed"] if isinstance(r["seed"], int) else 1 << 62, r["dir"]))
    return out


def plot_group(plt, key, by_algo, band, x_mode, cost_ymax, out_dir, color_of):
    env, convention, limit = key
    x_key, x_label = X_KEYS[x_mode]
    lines = []  # (algo, setting label, runs)
    for algo in sorted(by_algo, key=pc.algo_sort_key):
        for label, rs in split_by_setting(by_algo[algo]):
            lines.append((algo, label, rs))
    # algorithms with one setting keep their colour; the settings of the others take the rest
    n_settings = {a: sum(1 for b, _, _ in lines if b == a) for a, _, _ in lines}
    fixed = {color_of(a) for a, n in n_settings.items() if n == 1}
    spare = iter([c for c in pc.VARIANT_COLORS if c not in fixed] * 4)
    colors = [color_of(a) if n_settings[a] == 1 else next(spare) for a, _, _ in lines]
    several = len(lines) > len(n_settings)

    all_runs = [r for _, _, rs in lines for r in rs]
    cost_gammas = sorted({r["config"].get("resolved", {}).get("cost_gamma") for r in all_runs}, key=str)
    windows = sorted({r["config"].get("host", {}).get("score_window") for r in all_runs}, key=str)
    window_text = "/".join(pc.fmt_g(w) for w in windows)
    gamma_text = "/".join(pc.fmt_g(g) for g in cost_gammas)
    undiscounted = cost_gammas == [1.0] or cost_gammas == [1]

    n_entries = len(lines) + 1
    ncol = max(1, min(n_entries, 3 if several else 5))
    rows = -(-n_entries // ncol)
    fig, (ax_r, ax_c) = plt.subplots(1, 2, figsize=(12, 4.4 + 0.2 * rows))
    notes = []
    for color, (algo, setting, rs) in zip(colors, lines):
        seen = {}
        for r in rs:
            if r["seed"] in seen:
                notes.append("%s seed %s: %s has the same settings and seed as %s; left out"
                             % (algo, r["seed"], r["dir"], seen[r["seed"]]))
            else:
                seen[r["seed"]] = r["dir"]
        rs = [r for r in rs if seen[r["seed"]] == r["dir"]]
        label = "%s%s (n=%d)" % (algo, " [%s]" % setting if setting else "", len(rs))
        curves = [read_curves(r, ("Metrics/EpRet", "Metrics/EpCost"), x_key) for r in rs]
        for ax, metric in ((ax_r, "Metrics/EpRet"), (ax_c, "Metrics/EpCost")):
            cs = [c[metric] for c in curves if c[metric]]
            if not cs:
                continue
            xs, mean, lo, hi, counts = band_stats(cs, band)
            if min(counts) < len(rs):
                notes.append("%s %s: fewer than %d seeds at some x" % (label, metric, len(rs)))
            ax.fill_between(xs, lo, hi, color=color, alpha=0.18, linewidth=0)
            ax.plot(xs, mean, color=color, linewidth=1.6, label=label)
    ax_c.axhline(limit, color="black", linestyle="--", linewidth=1.2, label="cost limit b = %g" % limit)

    ax_r.set_title("Return (Metrics/EpRet, undiscounted)", fontsize=10)
    ax_c.set_title("Cost (Metrics/EpCost, %s)%s" % ("undiscounted, γ_c = 1" if undiscounted
                                                     else "discounted, γ_c = %s" % gamma_text,
                                                     "; axis cut at %g" % cost_ymax if cost_ymax else ""),
                   fontsize=10)
    for ax in (ax_r, ax_c):
        ax.set_xlabel(x_label)
        ax.grid(True, alpha=0.3)
        ax.margins(x=0.01)
        if x_mode == "samples":
            ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0), useMathText=True)
    ax_r.set_ylabel("mean return, last %s episodes" % window_text)
    ax_c.set_ylabel("mean %scost return, last %s episodes" % ("" if undiscounted else "discounted ",
                                                              window_text))
    # keep the limit line visible even if every curve lies far from it
    lo_y, hi_y = ax_c.get_ylim()
    if cost_ymax:
        lo_y, hi_y = max(lo_y, -0.03 * cost_ymax), cost_ymax  # costs are >= 0: the margin was scaled to hi_y
    else:
        hi_y = max(hi_y, limit * 1.1 + 0.5)
    ax_c.set_ylim(min(lo_y, limit * 0.9 if limit > 0 else limit - 1), hi_y)

    handles, labels = pc.legend_entries((ax_r, ax_c))
    fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False, fontsize=9)

    band_text = "band: min–max over seeds" if band == "minmax" else "band: mean ± 1 std over seeds"
    seed_counts = sorted({len({r["seed"] for r in rs}) for _, _, rs in lines})
    if len(seed_counts) == 1:
        seeds_text = "%d seed%s per line" % (seed_counts[0], "" if seed_counts[0] == 1 else "s")
    else:
        seeds_text = "seeds per line: see legend"
    grid = ""
    if env == "gridnav":
        sizes = sorted({(r["config"].get("env", {}).get("config") or {}).get("grid_size") for r in all_runs},
                       key=str)
        grid = " " + "/".join("%sx%s" % (s, s) for s in sizes)
    conv_text = ", %s cost" % convention if convention else ""
    h = fig.get_figheight()
    fig.suptitle("%s%s%s, cost limit %g" % (pc.env_title(env), grid, conv_text, limit), fontsize=12,
                 y=1 - 0.1 / h, va="top")
    unfinished = sum(1 for r in all_runs if r.get("unfinished"))
    unfinished_text = "; %d unfinished run%s, drawn to the last iteration logged" % (unfinished, "" if unfinished == 1 else "s") \
        if unfinished else ""
    fig.text(0.5, 1 - 0.42 / h, "lines: mean over seeds; %s; %s%s" % (band_text, seeds_text, unfinished_text),
             ha="center", va="top", fontsize=9.5)
    fig.tight_layout(rect=(0, (0.1 + 0.2 * rows) / h, 1, 1 - 0.52 / h))

    name = "%s-%s%g%s" % (env, convention + "-" if convention else "", limit,
                          "-samples" if x_mode == "samples" else "")
    base = pc.save_figure(plt, fig, os.path.join(out_dir, pc.file_part(name)))
    return base, notes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUNS", help="run directories or folders to search")
    ap.add_argument("--out", required=True, metavar="DIR", help="folder for the .png/.svg files")
    ap.add_argument("--band", choices=("minmax", "std"), default="minmax",
                    help="shaded band: min-max over seeds (default) or mean +- 1 sample std")
    ap.add_argument("--x", choices=tuple(X_KEYS), default="iterations", dest="x_mode",
                    help="x axis: iteration (default) or environment steps (TotalEnvSteps)")
    ap.add_argument("--cost-ymax", type=float, metavar="Y",
                    help="upper end of the cost axis (default: fit every line)")
    ap.add_argument("--include-unfinished", action="store_true",
                    help="also plot runs in progress, to their last logged iteration (the subtitle counts them)")
    args = ap.parse_args(argv)

    _, plt = pc.import_matplotlib()
    groups = figure_groups(pc.load_finished_runs(args.runs, args.include_unfinished))
    if not groups:
        print("no finished runs found", file=sys.stderr)
        return 1
    color_of = pc.Palette()
    os.makedirs(args.out, exist_ok=True)
    for key in sorted(groups, key=lambda k: (k[0], k[1] or "", -k[2])):
        base, notes = plot_group(plt, key, groups[key], args.band, args.x_mode, args.cost_ymax, args.out,
                                 color_of)
        for n in notes:
            print("note: %s: %s" % (os.path.basename(base), n), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
