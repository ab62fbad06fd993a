"""Helpers shared by the plotting scripts; not a script itself.

Used by benchmarks/plot_curves.py (learning curves), benchmarks/plot_traces.py (per-timestep
traces) and benchmarks/plot_frontier.py (return against violation from a leaderboard): the
matplotlib import (re-running the calling script under /usr/bin/python3 when the running
interpreter lacks matplotlib), fixed colours per algorithm, the cost convention of a run,
reporting of left-out runs, and writing each figure as PNG and SVG. Run loading itself is
benchmarks/aggregate_runs.py's.
"""

import json
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ next to the scripts
HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
import aggregate_runs as agg  # noqa: E402,F401  (re-exported for the scripts)

SYSTEM_PYTHON = "/usr/bin/python3"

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
# Colours per line when one algorithm has several settings in one figure (tab10, then more).
VARIANT_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                  "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8"]
ALGO_ORDER = ["focops", "cpo", "pcpo", "ppo_lagrangian", "trpo_lagrangian", "ppo"]
ENV_TITLES = {"gridnav": "GridNav", "cartsafe": "CartSafe"}


def import_matplotlib():
    """(matplotlib, pyplot) with the Agg backend and reproducible SVG ids.

    If matplotlib is missing and /usr/bin/python3 is another interpreter, the calling script
    is re-run with it (same argv); otherwise exits with an install hint.
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        if (os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON)
                and os.path.exists(SYSTEM_PYTHON) and not os.environ.get("SRL_PLOT_REEXEC")):
            os.environ["SRL_PLOT_REEXEC"] = "1"
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
        sys.exit("%s needs matplotlib: apt-get install -y --no-install-recommends python3-matplotlib"
                 % os.path.basename(sys.argv[0]))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    matplotlib.rcParams["svg.hashsalt"] = "safe-rl-bench"
    return matplotlib, plt


def algo_sort_key(algo):
    return (ALGO_ORDER.index(algo) if algo in ALGO_ORDER else len(ALGO_ORDER), algo)


class Palette:
    """Colour per algorithm: the fixed ones, then EXTRA in order of first use."""

    def __init__(self):
        self.extra = {}

    def __call__(self, algo):
        if algo in COLORS:
            return COLORS[algo]
        if algo not in self.extra:
            self.extra[algo] = EXTRA[len(self.extra) % len(EXTRA)]
        return self.extra[algo]


def env_title(env):
    return ENV_TITLES.get(env, env)


def cost_convention(config):
    """config.json env.config.cost (e.g. "focops", "indicator"), or None for classic envs."""
    cost = ((config.get("env") or {}).get("config") or {}).get("cost")
    return cost if isinstance(cost, str) else None


def fmt_g(x):
    return "%g" % x if isinstance(x, (int, float)) else str(x)


def setting_text(pairs):
    """"lambda=0.5, nu_max=2" from [(key, value as JSON text)]; "algo."/"host."/"env." dropped."""
    out = []
    for key, text in pairs:
        try:
            value = json.loads(text)
        except ValueError:
            value = text
        if isinstance(value, float):
            text = fmt_g(value)
        elif isinstance(value, str):
            text = value
        out.append("%s=%s" % (key.split(".", 1)[1] if key.startswith(("host.", "algo.", "env.")) else key, text))
    return ", ".join(out)


def file_part(text):
    """A file-name-safe version of a label."""
    out = "".join(c if c.isalnum() or c in "-_.=" else "_" for c in str(text))
    return out.strip("_") or "x"


def report(incomplete=(), corrupt=(), skipped=(), warnings=()):
    """Prints what aggregate_runs' loader left out or warned about to stderr."""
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


def load_finished_runs(paths, include_unfinished=False):
    """Finished runs under `paths` (aggregate_runs.load_runs), the rest reported on stderr.
    With `include_unfinished`, runs still in progress (or stopped) that logged a row are
    returned too, marked "unfinished", their curves as far as progress.jsonl goes."""
    runs, incomplete, corrupt, skipped, warnings = agg.load_runs(paths)
    left_out = incomplete
    if include_unfinished:
        started = [dict(it, unfinished=True) for it in incomplete if it.get("rows_logged")]
        for it in started:
            print("unfinished (plotted to its last row): %s (%s of %s iterations)"
                  % (it["dir"], it["rows_logged"], it.get("iterations_planned")), file=sys.stderr)
        runs = runs + started
        left_out = [it for it in incomplete if not it.get("rows_logged")]
    report(left_out, corrupt, skipped, warnings)
    return runs


def save_figure(plt, fig, base):
    """Writes base.png and base.svg (without timestamps, so reruns give equal files)."""
    d = os.path.dirname(base)
    if d:
        os.makedirs(d, exist_ok=True)
    fig.savefig(base + ".png", dpi=120, metadata={"Software": None})
    fig.savefig(base + ".svg", metadata={"Date": None, "Creator": None})
    plt.close(fig)
    print("wrote %s.png and %s.svg" % (base, base))
    return base


def legend_entries(axes):
    """(handles, labels): the distinct labelled artists of all `axes`, in order."""
    handles, labels = [], []
    for ax in axes:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels and not l.startswith("_"):
                handles.append(h)
                labels.append(l)
    return handles, labels
