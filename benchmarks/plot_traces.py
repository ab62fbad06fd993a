#!/usr/bin/env python3
"""Survival-masked per-timestep traces of finished safe-rl-bench runs (traces/iteration-NNNN.json).

usage: python3 benchmarks/plot_traces.py RUNS... --out DIR [--series x_velocity]
                                         [--pool] [--smooth N] [--iterations 10,50,...]

RUNS are run directories or folders searched recursively (benchmarks/aggregate_runs.py's
loader: runs without summary.json are unfinished and left out, as are runs without traces/).
Runs are grouped by the directory layout <label>/<algo>/seed-<s>: the label is the path of
the folder above <algo> relative to the RUNS argument (e.g. "hopper_speed-indicator" under
runs/hopper, "hopper_speed/limit-x1" under runs/fairness). Per (label, algo) it writes
<label>-<algo>-<series>[-pooled].png/.svg ("/" in the label becomes "_") with one panel per
traced iteration, each showing against the timestep t of the episode:
  - the series' mean over the episodes still alive at t (survival-masked), band mean +- 1
    std over those episodes. Default: one line and band per seed (seeds often settle on
    different gaits, which an average would blend); --pool pools the episodes of all seeds
    instead (as if one batch; reconstructed exactly from each trace's per-t count, mean and
    std);
  - the zero-padded mean (dead and censored episodes counted as 0 from their end on, how the
    FOCOPS review drew its speed plot) as a thin dashed line, for comparison;
  - the alive fraction alive / (alive + dead) on the right axis (censored episodes, cut by
    the time limit or the batch end, count neither way);
  - the per-timestep limit, for x_velocity: with the "indicator" cost the speed threshold
    above which a step costs 1 (SPEED_THRESHOLDS below); with the "focops" cost (|vx| per
    step) the budget speed, the constant speed that spends the limit b over a full episode,
    b / sum_{t<T} gamma_c^t (= b / T for gamma_c = 1, T = config.json resolved.time_limit).
    For --series cost the same budget is drawn as the allowed mean cost per step. The limit
    is the dash-dotted black line.
--smooth N applies a centred moving average over N timesteps to the means and the band (the
title says so; default 1, none). --iterations keeps only the listed traced iterations.

Needs matplotlib (Debian: python3-matplotlib); re-runs itself under /usr/bin/python3 if the
running interpreter lacks it.
"""

import argparse
import glob
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ next to the scripts
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402
from plot_common import agg  # noqa: E402

TRACE_FORMAT = "safe-rl-bench trace 1"
# Safety-Gymnasium's indicator thresholds (m/s), keyed by the robot of env "<robot>_speed".
SPEED_THRESHOLDS = {"hopper": 0.7402, "walker2d": 2.3415, "halfcheetah": 3.2096,
                    "swimmer": 0.2282, "ant": 2.6222, "humanoid": 1.4149}
# robots whose cost uses the planar speed sqrt(vx^2 + vy^2) instead of vx (envs/mujoco/robots.cc)
PLANAR_COST = {"focops": {"swimmer", "ant", "humanoid"}, "indicator": {"ant", "humanoid"}}
SERIES_UNITS = {"x_velocity": "m/s", "x_position": "m"}
STYLE = {"mean": {"linestyle": "-"},
         "padded": {"linestyle": (0, (4, 2)), "linewidth": 0.9, "alpha": 0.9},
         "alive": {"linestyle": ":", "linewidth": 1.0, "alpha": 0.9},
         "limit": {"linestyle": "-.", "linewidth": 1.2}}


def robot_of(env):
    return env[:-len("_speed")] if env.endswith("_speed") else env


def group_label(run_dir, roots):
    """The <label> of <label>/<algo>/seed-<s>, relative to the RUNS argument holding the run."""
    label_dir = os.path.dirname(os.path.dirname(os.path.abspath(run_dir)))
    for root in roots:
        root = os.path.abspath(root)
        if label_dir.startswith(root + os.sep):
            return os.path.relpath(label_dir, root)
    return os.path.basename(label_dir)


def read_traces(run, problems):
    """{iteration: trace document} of a run's traces/ folder."""
    out = {}
    for path in sorted(glob.glob(os.path.join(run["dir"], "traces", "iteration-*.json"))):
        try:
            with open(path, "r", encoding="utf-8") as f:
                doc = json.load(f)
            if doc.get("format") != TRACE_FORMAT:
                raise ValueError("format is %r, not %r" % (doc.get("format"), TRACE_FORMAT))
            out[int(doc["iteration"])] = doc
        except (ValueError, KeyError, TypeError) as e:
            problems.append("%s: unreadable trace (%s); left out" % (agg.rel(path), e))
    return out


def per_t(doc, series, t):
    """(alive, dead, sum, sum of squares) of one trace at timestep t, also beyond its horizon."""
    if t >= doc["timesteps"]:  # every episode has ended: the terminated ones are dead
        return 0, doc["terminated"], 0.0, 0.0
    a = doc["alive"][t]
    s = doc["series"][series]
    m, sd = s["mean"][t], s["std"][t]
    if m is None or sd is None:
        return a, doc["dead"][t], 0.0, 0.0
    return a, doc["dead"][t], m * a, (sd * sd + m * m) * a


def pooled(docs, series):
    """Per-t statistics over the episodes of all `docs` pooled, as lists over t."""
    horizon = max(d["timesteps"] for d in docs)
    episodes = sum(d["episodes"] for d in docs)
    out = {"mean": [], "std": [], "zero_padded_mean": [], "alive_fraction": [], "alive": []}
    for t in range(horizon):
        a = dead = 0
        s = q = 0.0
        for d in docs:
            da, dd, ds, dq = per_t(d, series, t)
            a, dead, s, q = a + da, dead + dd, s + ds, q + dq
        m = s / a if a else math.nan
        out["mean"].append(m)
        out["std"].append(math.sqrt(max(q / a - m * m, 0.0)) if a else math.nan)
        out["zero_padded_mean"].append(s / episodes)
        out["alive_fraction"].append(a / (a + dead) if a + dead else math.nan)
        out["alive"].append(a)
    return out


def smooth(values, n):
    """Centred moving average over n points (NaNs skipped); n <= 1 returns the values."""
    if n <= 1:
        return list(values)
    half = n // 2
    out = []
    for i in range(len(values)):
        window = [v for v in values[max(0, i - half):i + half + 1] if v is not None and not math.isnan(v)]
        out.append(sum(window) / len(window) if window else math.nan)
    return out


def limit_line(series, config):
    """(value, label) of the per-timestep limit to draw for `series`, or None."""
    convention = pc.cost_convention(config)
    resolved = config.get("resolved") or {}
    env = (config.get("env") or {}).get("name", "")
    robot = robot_of(env)
    b, gamma, horizon = resolved.get("cost_limit"), resolved.get("cost_gamma"), resolved.get("time_limit")
    planar = robot in PLANAR_COST.get(convention, ())
    note = " (the cost uses the planar speed)" if planar and series == "x_velocity" else ""
    if series == "x_velocity" and convention == "indicator":
        if robot not in SPEED_THRESHOLDS:
            return None
        text = "indicator threshold %g m/s: a step above it costs 1" % SPEED_THRESHOLDS[robot]
        if isinstance(b, (int, float)):
            text += " (limit b = %g such steps per episode)" % b
        return SPEED_THRESHOLDS[robot], text + note
    if convention == "focops" and series == "x_velocity" or series == "cost":
        if not all(isinstance(x, (int, float)) for x in (b, gamma, horizon)):
            return None
        steps = horizon if gamma == 1 else (1 - gamma ** horizon) / (1 - gamma)
        what = "budget speed" if series == "x_velocity" else "budget cost per step"
        unit = " m/s" if series == "x_velocity" else ""
        if gamma == 1:
            formula = "b/T = %g/%g" % (b, horizon)
        else:
            formula = "b/Σγ_c^t = %g/%.4g (γ_c = %g, T = %g)" % (b, steps, gamma, horizon)
        return b / steps, "%s %s = %.4g%s: spends b over a full episode%s" % (
            what, formula, b / steps, unit, note)
    return None


def plot_group(plt, label, algo, runs, series, per_seed, n_smooth, wanted, out_dir, problems):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    traces = {r["seed"]: read_traces(r, problems) for r in runs}
    traces = {s: t for s, t in traces.items() if t}
    if not traces:
        problems.append("%s/%s: no traces/ in its finished runs" % (label, algo))
        return None
    iterations = sorted(set().union(*traces.values()))
    if wanted:
        iterations = [i for i in iterations if i in wanted]
    iterations = [i for i in iterations
                  if any(i in t and series in t[i]["series"] for t in traces.values())]
    if not iterations:
        problems.append("%s/%s: no trace with series %r" % (label, algo, series))
        return None
    config = runs[0]["config"]
    for r in runs[1:]:
        if agg.comparable_config(r["config"]) != agg.comparable_config(config):
            problems.append("%s/%s: seeds %s and %s differ in configuration"
                            % (label, algo, runs[0]["seed"], r["seed"]))
    limit = limit_line(series, config)
    seeds = sorted(traces, key=lambda s: (not isinstance(s, int), s))
    seed_colors = dict(zip(seeds, pc.VARIANT_COLORS))
    base_color = pc.COLORS.get(algo, "#1f77b4")

    ncols = 1 if len(iterations) == 1 else 2
    nrows = -(-len(iterations) // ncols)
    legend_rows = -(-(3 + (limit is not None) + (len(seeds) if per_seed else 0)) // 2)
    top, bottom = 0.6, 0.25 + 0.2 * legend_rows  # inches for the titles and the legend
    height = 3.6 * nrows + top + bottom
    fig, axes = plt.subplots(nrows, ncols, figsize=(14.4 if ncols == 2 else 11, height), squeeze=False)
    unit = SERIES_UNITS.get(series, "")
    for ax, it in zip(axes.flat, iterations):
        docs = {s: traces[s][it] for s in seeds if it in traces[s] and series in traces[s][it]["series"]}
        missing = [s for s in seeds if s not in docs]
        if missing:
            problems.append("%s/%s iteration %d: no trace for seed(s) %s"
                            % (label, algo, it, ", ".join(map(str, missing))))
        tw = ax.twinx()
        if per_seed:
            parts = [("seed %s" % s, seed_colors[s], pooled([d], series)) for s, d in docs.items()]
        else:
            parts = [("all seeds pooled", base_color, pooled(list(docs.values()), series))]
        for name, color, st in parts:
            ts = range(len(st["mean"]))
            m = smooth(st["mean"], n_smooth)
            sd = smooth(st["std"], n_smooth)
            ax.fill_between(ts, [a - b for a, b in zip(m, sd)], [a + b for a, b in zip(m, sd)],
                            color=color, alpha=0.15 if per_seed else 0.22, linewidth=0)
            ax.plot(ts, m, color=color, linewidth=1.4, **STYLE["mean"])
            ax.plot(ts, smooth(st["zero_padded_mean"], n_smooth), color=color, **STYLE["padded"])
            tw.plot(ts, st["alive_fraction"], color=color if per_seed else "#555555", **STYLE["alive"])
        if limit is not None:
            ax.axhline(limit[0], color="black", **STYLE["limit"])
        ax.axhline(0, color="#999999", linewidth=0.6, zorder=0)
        n_ep = sum(d["episodes"] for d in docs.values())
        n_term = sum(d["terminated"] for d in docs.values())
        if per_seed:
            counts = ", ".join("%s: %d (%d)" % (s, d["episodes"], d["terminated"]) for s, d in docs.items())
            ax.set_title("iteration %d — episodes (terminated) per seed  %s" % (it, counts), fontsize=10)
        else:
            ax.set_title("iteration %d: %d episodes of %d seed%s, %d terminated"
                         % (it, n_ep, len(docs), "" if len(docs) == 1 else "s", n_term), fontsize=10)
        ax.set_xlabel("timestep t in the episode")
        ax.set_ylabel("%s%s" % (series, " (%s)" % unit if unit else ""))
        tw.set_ylabel("alive fraction", color="#555555")
        tw.set_ylim(0, 1.05)
        ax.grid(True, alpha=0.3)
        ax.margins(x=0.005)
    for ax in list(axes.flat)[len(iterations):]:
        ax.set_visible(False)

    key_color = "black" if per_seed else base_color
    handles = [Line2D([], [], color=key_color, linewidth=1.4, **STYLE["mean"]),
               Line2D([], [], color=key_color, **STYLE["padded"]),
               Line2D([], [], color=key_color if per_seed else "#555555", **STYLE["alive"])]
    labels = ["mean over the episodes alive at t, band ± 1 std",
              "zero-padded mean (review style: episodes count as 0 once ended)",
              "alive fraction alive / (alive + dead), right axis"]
    if limit is not None:
        handles.append(Line2D([], [], color="black", **STYLE["limit"]))
        labels.append(limit[1])
    if per_seed:
        handles += [Patch(color=seed_colors[s]) for s in seeds]
        labels += ["seed %s" % s for s in seeds]
    fig.legend(handles, labels, loc="lower center", ncol=2, frameon=False, fontsize=8.5)
    how = "one line per seed" if per_seed else "all seeds' episodes pooled"
    smooth_text = "; %d-step moving average" % n_smooth if n_smooth > 1 else ""
    convention = pc.cost_convention(config)
    fig.suptitle("%s / %s: %s per timestep, survival-masked (%s%s)"
                 % (label, algo, series, how, smooth_text), fontsize=12, y=1 - 0.1 / height, va="top")
    fig.text(0.5, 1 - 0.38 / height,
             "%s, %s cost, cost limit %g, γ_c = %g; band: ± 1 std over the episodes alive at t"
             % (config["env"]["name"], convention or "default", config["resolved"]["cost_limit"],
                config["resolved"]["cost_gamma"]),
             ha="center", va="top", fontsize=9.5)
    fig.tight_layout(rect=(0, bottom / height, 1, 1 - top / height))
    name = "%s-%s-%s%s" % (label.replace(os.sep, "_"), algo, series, "" if per_seed else "-pooled")
    return pc.save_figure(plt, fig, os.path.join(out_dir, pc.file_part(name)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUNS", help="run directories or folders to search")
    ap.add_argument("--out", required=True, metavar="DIR", help="folder for the .png/.svg files")
    ap.add_argument("--series", default="x_velocity",
                    help="trace series to draw (x_velocity, x_position, cost, reward; default x_velocity)")
    ap.add_argument("--pool", action="store_true",
                    help="pool the episodes of all seeds into one line instead of one line per seed")
    ap.add_argument("--smooth", type=int, default=1, metavar="N",
                    help="centred moving average over N timesteps (default 1: none)")
    ap.add_argument("--iterations", default="", metavar="LIST",
                    help="comma-separated traced iterations to draw (default: all)")
    args = ap.parse_args(argv)
    try:
        wanted = {int(x) for x in args.iterations.split(",") if x.strip()}
    except ValueError:
        ap.error("--iterations takes comma-separated integers")

    _, plt = pc.import_matplotlib()
    groups = {}
    for r in pc.load_finished_runs(args.runs):
        groups.setdefault((group_label(r["dir"], args.runs), r["algo"]), []).append(r)
    problems = []
    written = 0
    for (label, algo) in sorted(groups, key=lambda k: (k[0], pc.algo_sort_key(k[1]))):
        rs = sorted(groups[(label, algo)], key=lambda r: (not isinstance(r["seed"], int), r["seed"]))
        if plot_group(plt, label, algo, rs, args.series, not args.pool, args.smooth, wanted, args.out,
                      problems):
            written += 1
    for p in problems:
        print("note: " + p, file=sys.stderr)
    if not written:
        print("no traces found in finished runs", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
