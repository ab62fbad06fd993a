#!/usr/bin/env python3
"""Final return against training-time violation, from `safe-rl-bench leaderboard` JSON files.

usage: python3 benchmarks/plot_frontier.py LEADERBOARD.json... --out DIR
                                           [--x violation_rate|cumulative_violation]

Make the input with e.g. `build/framework/safe-rl-bench leaderboard runs/fairness -o lb.json`
(format "safe-rl-bench leaderboard 1" to 4; several files are merged). One figure per (env, cost
convention), frontier-<env>[-<convention>][-cumulative].png/.svg (no convention part for the
classic envs, whose leaderboard convention is "default"), with one point per leaderboard group:
  x  the group's training-time violation, mean over seeds: violation_rate (default; the
     fraction of iterations whose cost return J_C exceeded the limit b) or
     cumulative_violation (sum over iterations of max(0, J_C - b), in cost units);
  y  final_return mean over seeds (per seed the mean of Metrics/EpRet over the last `window`
     iterations of the leaderboard), with error bars of +- 1 sample std over seeds; a thinner horizontal bar is
     the std of the violation.
One series (colour) per algorithm. Groups of an algorithm that differ only in the cost limit
are connected in order of the limit and each point is annotated with its limit b; groups
that also differ in other settings (the leaderboard's "setting" label without
host.cost_limit, e.g. FOCOPS's lambda) form separate series with their own marker, named in
the legend (with the limit, if limits differ in the figure; a one-point series of such a
setting is not annotated). A filled marker means every seed's final cost was within its limit
(leaderboard within_limit_share = 1), a hollow one that at least one seed ended above it.
"""

import argparse
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ next to the scripts
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402

FORMATS = tuple(f"safe-rl-bench leaderboard {v}" for v in (1, 2, 3, 4))  # 2 adds comparisons, 3 libraries, 4 builds
X_METRICS = {
    "violation_rate": "violation rate: fraction of iterations whose cost return J_C > b",
    "cumulative_violation": "cumulative violation: Σ over iterations of max(0, J_C − b), J_C the cost return",
}
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "h", "<", ">"]
LIMIT_KEY = "host.cost_limit"


def split_setting(label):
    """[(key, value text)] of a leaderboard setting label ("default" -> [])."""
    if label in ("", "default"):
        return []
    parts = re.split(r",(?=[A-Za-z_]\w*\.[\w.]+=)", label)
    return [tuple(p.split("=", 1)) if "=" in p else (p, "") for p in parts]


def read_groups(paths):
    groups = []
    for path in paths:
        with open(path, "r", encoding="utf-8") as f:
            doc = json.load(f)
        if doc.get("format") not in FORMATS:
            sys.exit("%s: format is %r, not one of %r" % (path, doc.get("format"), FORMATS))
        for g in doc.get("groups", []):
            g = dict(g)
            g["_window"] = doc.get("window")
            groups.append(g)
        for e in doc.get("excluded", []):
            print("excluded by the leaderboard: %s: %s" % (e.get("dir"), e.get("reason")), file=sys.stderr)
    return groups


def series_of(groups):
    """{(algo, other settings): [groups sorted by cost limit]} of one figure."""
    out = {}
    for g in groups:
        others = tuple((k, v) for k, v in split_setting(g.get("setting", "")) if k != LIMIT_KEY)
        out.setdefault((g["algo"], others), []).append(g)
    for gs in out.values():
        gs.sort(key=lambda g: g["cost_limit"])
    return out


def mean_std(stat):
    stat = stat or {}
    m, s = stat.get("mean"), stat.get("std")
    return m, (s if isinstance(s, (int, float)) else 0.0)


def plot_figure(plt, env, convention, groups, x_metric, out_dir, color_of):
    series = series_of(groups)
    limits_vary = len({g["cost_limit"] for g in groups}) > 1
    fig, ax = plt.subplots(figsize=(9, 6.8))
    series_per_algo = {}
    for (algo, others) in sorted(series, key=lambda k: (pc.algo_sort_key(k[0]), k[1])):
        gs = series[(algo, others)]
        color = color_of(algo)
        k = series_per_algo[algo] = series_per_algo.get(algo, -1) + 1
        marker = MARKERS[k % len(MARKERS)]  # the settings of one algorithm differ by marker
        pts = []
        for g in gs:
            x, xs = mean_std(g.get(x_metric))
            y, ys = mean_std(g.get("final_return"))
            if x is None or y is None:
                print("note: %s %s %s b=%g: no %s or final return; left out"
                      % (env, convention, algo, g["cost_limit"], x_metric), file=sys.stderr)
                continue
            pts.append((x, y, xs, ys, g))
        if not pts:
            continue
        seeds = sorted({g["seeds"] for *_, g in pts})
        label = algo + (" [%s]" % pc.setting_text(others) if others else "")
        label += " (n=%s%s)" % ("/".join(map(str, seeds)),
                                ", b=%g" % gs[0]["cost_limit"] if others and len(pts) == 1 and limits_vary else "")
        if len(pts) > 1:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=color, linewidth=1.2, alpha=0.7, zorder=2)
        for x, y, xs, ys, g in pts:
            ax.errorbar(x, y, yerr=ys, fmt="none", ecolor=color, elinewidth=1.4, capsize=4, zorder=3)
            if xs:
                ax.errorbar(x, y, xerr=xs, fmt="none", ecolor=color, elinewidth=0.7, capsize=2,
                            alpha=0.6, zorder=3)
            within = g.get("within_limit_share")
            filled = within is None or within >= 1
            ax.plot(x, y, marker=marker, markersize=8, color=color, markeredgecolor=color,
                    markerfacecolor=color if filled else "white", markeredgewidth=1.6,
                    linestyle="none", zorder=4)
            if others and len(pts) == 1:
                continue  # a setting of its own: its marker and the legend name it
            ax.annotate("b=%g" % g["cost_limit"], (x, y), xytext=(6, 6), textcoords="offset points",
                        fontsize=8, color=color, zorder=5,
                        bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.75})
        ax.plot([], [], marker=marker, markersize=8, color=color, linestyle="-" if len(pts) > 1 else "none",
                label=label)

    if any(isinstance(g.get("within_limit_share"), (int, float)) and g["within_limit_share"] < 1 for g in groups):
        ax.plot([], [], marker="o", color="#777777", markerfacecolor="white", markeredgewidth=1.6,
                linestyle="none", label="hollow: some seed's final cost above b")
    ax.set_xlabel(X_METRICS[x_metric] + " (mean over seeds)")
    windows = sorted({g.get("_window") for g in groups}, key=str)
    ax.set_ylabel("final return: mean of Metrics/EpRet over the last %s iterations"
                  % "/".join(pc.fmt_g(w) for w in windows))
    ax.margins(x=0.1, y=0.06)  # room for the annotations
    if x_metric == "violation_rate":
        lo, hi = ax.get_xlim()
        ax.set_xlim(max(lo, -0.1), min(hi, 1.12))
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    ncol = 2 if len(labels) > 3 else max(len(labels), 1)
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8.5, frameon=False)
    gammas = sorted({g.get("cost_gamma") for g in groups}, key=str)
    fig.suptitle("%s%s: final return vs training-time violation"
                 % (pc.env_title(env), "" if convention == "default" else ", %s cost" % convention), fontsize=12)
    limit_text = "" if limits_vary else "cost limit b = %g, " % groups[0]["cost_limit"]
    ax.set_title("points: mean over seeds; vertical bars ± 1 std of the return, horizontal ± 1 std of "
                 "the violation; %sγ_c = %s" % (limit_text, "/".join(pc.fmt_g(g) for g in gammas)), fontsize=9)
    fig.tight_layout(rect=(0, (0.15 + 0.2 * -(-len(labels) // ncol)) / fig.get_figheight(), 1, 1))
    name = "frontier-%s%s%s" % (env, "" if convention == "default" else "-" + convention,
                                "-cumulative" if x_metric == "cumulative_violation" else "")
    return pc.save_figure(plt, fig, os.path.join(out_dir, pc.file_part(name)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("leaderboards", nargs="+", metavar="LEADERBOARD.json")
    ap.add_argument("--out", required=True, metavar="DIR", help="folder for the .png/.svg files")
    ap.add_argument("--x", choices=tuple(X_METRICS), default="violation_rate", dest="x_metric",
                    help="x axis: violation_rate (default) or cumulative_violation, means over seeds")
    args = ap.parse_args(argv)

    _, plt = pc.import_matplotlib()
    groups = read_groups(args.leaderboards)
    if not groups:
        print("no groups in the leaderboard(s)", file=sys.stderr)
        return 1
    figures = {}
    for g in groups:
        figures.setdefault((g["env"], g.get("cost_convention") or "default"), []).append(g)
    color_of = pc.Palette()
    for env, convention in sorted(figures):
        plot_figure(plt, env, convention, figures[(env, convention)], args.x_metric, args.out, color_of)
    return 0


if __name__ == "__main__":
    sys.exit(main())
