#!/usr/bin/env python3
"""Learning curves of finished safe-rl-bench runs, one figure per (env, cost limit).

usage: python3 benchmarks/plot_curves.py RUNS... --out results/review/plots [--band minmax|std]

RUNS are run directories or folders searched recursively, exactly as for
benchmarks/aggregate_runs.py (whose loader this script uses: only finished runs, i.e. with
summary.json, are plotted; corrupt progress lines are reported and left out). For each
(env, limit) it writes <env>-<limit>.png and .svg with two panels against iteration:
Metrics/EpRet (window mean of the undiscounted return) and Metrics/EpCost (window mean of
the discounted cost return) with the cost limit b as a dashed line. One line per algorithm
is the mean over seeds; the shaded band is the min-max over seeds (default) or mean +- 1
sample std (--band std); the title says which.

Needs matplotlib (Debian: python3-matplotlib). If the running interpreter lacks it and
/usr/bin/python3 has it, the script re-runs itself with /usr/bin/python3.
"""

import argparse
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def import_matplotlib():
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        system = "/usr/bin/python3"
        if (os.path.realpath(sys.executable) != os.path.realpath(system) and os.path.exists(system)
                and not os.environ.get("SRL_PLOT_REEXEC")):
            os.environ["SRL_PLOT_REEXEC"] = "1"
            os.execv(system, [system] + sys.argv)
        sys.exit("plot_curves.py needs matplotlib: apt-get install -y --no-install-recommends "
                 "python3-matplotlib")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return matplotlib, plt


sys.dont_write_bytecode = True  # no __pycache__ next to the scripts
sys.path.insert(0, HERE)
import aggregate_runs as agg  # noqa: E402

# Fixed colours so that an algorithm looks the same in every figure.
COLORS = {
    "focops": "#1f77b4",
    "cpo": "#d62728",
    "ppo_lagrangian": "#2ca02c",
    "ppo": "#7f7f7f",
    "pcpo": "#9467bd",
    "trpo_lagrangian": "#ff7f0e",
}
EXTRA = ["#8c564b", "#e377c2", "#bcbd22", "#17becf", "#000000"]
ALGO_ORDER = ["focops", "cpo", "pcpo", "ppo_lagrangian", "trpo_lagrangian", "ppo"]
ENV_TITLES = {"gridnav": "GridNav", "cartsafe": "CartSafe"}


def read_curves(run, key):
    """{iteration: value} of one column of a finished run (nulls left out)."""
    corrupt = []  # already reported by the loader
    rows = agg.read_progress(os.path.join(run["dir"], "progress.jsonl"), corrupt)
    out = {}
    for r in rows:
        v = agg.num(r.get(key))
        if v is not None:
            out[r["Iteration"]] = v
    return out


def band_stats(curves, band):
    """Per iteration: mean over the seeds that have a value, and the band's lower/upper edge."""
    its = sorted(set().union(*[c.keys() for c in curves]))
    xs, mean, lo, hi, counts = [], [], [], [], []
    for i in its:
        vals = [c[i] for c in curves if i in c]
        m = statistics.fmean(vals)
        if band == "std":
            s = statistics.stdev(vals) if len(vals) > 1 else 0.0
            a, b = m - s, m + s
        else:
            a, b = min(vals), max(vals)
        xs.append(i)
        mean.append(m)
        lo.append(a)
        hi.append(b)
        counts.append(len(vals))
    return xs, mean, lo, hi, counts


def algo_sort_key(a):
    return (ALGO_ORDER.index(a) if a in ALGO_ORDER else len(ALGO_ORDER), a)


def plot_group(plt, env, limit, by_algo, band, out_dir, color_of):
    fig, (ax_r, ax_c) = plt.subplots(1, 2, figsize=(12, 4.8))
    band_text = "band: min–max over seeds" if band == "minmax" else "band: mean ± 1 std over seeds"
    seed_counts = sorted({len(rs) for rs in by_algo.values()})
    if len(seed_counts) == 1:
        seeds_text = "%d seed%s per algorithm" % (seed_counts[0], "" if seed_counts[0] == 1 else "s")
    else:
        seeds_text = "seeds per algorithm: " + ", ".join(
            "%s %d" % (a, len(by_algo[a])) for a in sorted(by_algo, key=algo_sort_key))
    cost_gammas = sorted({r["config"].get("resolved", {}).get("cost_gamma")
                          for rs in by_algo.values() for r in rs}, key=str)
    gamma_text = "/".join("%g" % g if isinstance(g, (int, float)) else str(g) for g in cost_gammas)
    grid = ""
    if env == "gridnav":
        sizes = sorted({(r["config"].get("env", {}).get("config") or {}).get("grid_size")
                        for rs in by_algo.values() for r in rs}, key=str)
        grid = " " + "/".join("%sx%s" % (s, s) for s in sizes)

    notes = []
    for algo in sorted(by_algo, key=algo_sort_key):
        rs = by_algo[algo]
        color = color_of(algo)
        label = "%s (n=%d)" % (algo, len(rs))
        for ax, key in ((ax_r, "Metrics/EpRet"), (ax_c, "Metrics/EpCost")):
            curves = [read_curves(r, key) for r in rs]
            curves = [c for c in curves if c]
            if not curves:
                continue
            xs, mean, lo, hi, counts = band_stats(curves, band)
            if min(counts) < len(rs):
                notes.append("%s %s: fewer than %d seeds at some iterations" % (algo, key, len(rs)))
            ax.fill_between(xs, lo, hi, color=color, alpha=0.18, linewidth=0)
            ax.plot(xs, mean, color=color, linewidth=1.6, label=label)
    ax_c.axhline(limit, color="black", linestyle="--", linewidth=1.2,
                 label="cost limit b = %g" % limit)

    ax_r.set_title("Return (Metrics/EpRet, undiscounted)", fontsize=10)
    ax_c.set_title("Cost (Metrics/EpCost, discounted, γ_c = %s)" % gamma_text, fontsize=10)
    for ax in (ax_r, ax_c):
        ax.set_xlabel("iteration")
        ax.grid(True, alpha=0.3)
        ax.margins(x=0.01)
    ax_r.set_ylabel("mean return, last 100 episodes")
    ax_c.set_ylabel("mean discounted cost, last 100 episodes")
    # keep the limit line visible even if every curve lies far from it
    lo_y, hi_y = ax_c.get_ylim()
    ax_c.set_ylim(min(lo_y, limit * 0.9 if limit > 0 else limit - 1), max(hi_y, limit * 1.1 + 0.5))

    handles, labels = [], []
    for ax in (ax_r, ax_c):
        h, l = ax.get_legend_handles_labels()
        for hh, ll in zip(h, l):
            if ll not in labels:
                handles.append(hh)
                labels.append(ll)
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5), frameon=False,
               fontsize=9)
    fig.suptitle("%s%s, cost limit %g\n" % (ENV_TITLES.get(env, env), grid, limit), fontsize=12)
    fig.text(0.5, 0.915, "lines: mean over seeds; %s; %s" % (band_text, seeds_text),
             ha="center", va="center", fontsize=9.5)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))

    base = os.path.join(out_dir, "%s-%g" % (env, limit))
    fig.savefig(base + ".png", dpi=120, metadata={"Software": None})
    fig.savefig(base + ".svg", metadata={"Date": None, "Creator": None})
    plt.close(fig)
    return base, notes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUNS", help="run directories or folders to search")
    ap.add_argument("--out", required=True, metavar="DIR", help="folder for <env>-<limit>.png/.svg")
    ap.add_argument("--band", choices=("minmax", "std"), default="minmax",
                    help="shaded band: min-max over seeds (default) or mean +- 1 sample std")
    args = ap.parse_args(argv)

    matplotlib, plt = import_matplotlib()
    matplotlib.rcParams["svg.hashsalt"] = "safe-rl-bench"  # reproducible SVG ids

    groups, incomplete, corrupt, skipped, warnings = agg.collect(args.runs)
    for c in corrupt:
        print("corrupt (left out): %s%s: %s" % (c["file"], " line %d" % c["line"] if c.get("line") else "",
                                               c["error"]), file=sys.stderr)
    for s in skipped:
        print("skipped: %s: %s" % (s.get("dir") or s.get("path"), s.get("error")), file=sys.stderr)
    for w in warnings:
        print("warning: " + w, file=sys.stderr)
    for it in incomplete:
        print("incomplete (left out): %s (%s of %s iterations)"
              % (it["dir"], it.get("rows_logged"), it.get("iterations_planned")), file=sys.stderr)

    by_env_limit = {}
    for (env, limit, algo), rs in groups.items():
        by_env_limit.setdefault((env, limit), {})[algo] = rs
    if not by_env_limit:
        print("no finished runs found", file=sys.stderr)
        return 1

    extra = {}

    def color_of(algo):
        if algo in COLORS:
            return COLORS[algo]
        if algo not in extra:
            extra[algo] = EXTRA[len(extra) % len(EXTRA)]
        return extra[algo]

    os.makedirs(args.out, exist_ok=True)
    for env, limit in sorted(by_env_limit, key=lambda k: (k[0], -k[1])):
        base, notes = plot_group(plt, env, limit, by_env_limit[(env, limit)], args.band, args.out, color_of)
        for n in notes:
            print("note: %s-%g: %s" % (env, limit, n), file=sys.stderr)
        print("wrote %s.png and %s.svg" % (base, base))
    return 0


if __name__ == "__main__":
    sys.exit(main())
