#!/usr/bin/env python3
"""The plot of `underact feasibility`: each bounded input of the task's feedforward against its
bounds, at the speed checked and at the fastest feasible uniform time scaling, over the task's
own time (the scaled run's time t mapped back to t0 + speed (t - t0)), the region outside the
bounds shaded. Usage: plot_feasibility.py FEASIBILITY.json FEEDFORWARD.csv [FASTEST.csv];
writes feasibility.png beside the JSON file."""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = {}
    for j, k in enumerate(head):
        if k == "t" or k.startswith("u:"):
            cols[k] = np.array([float(r[j]) if r[j] else np.nan for r in rows[1:]])
    return cols


def main():
    summary, at_csv = sys.argv[1], sys.argv[2]
    fastest_csv = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
    with open(summary) as f:
        s = json.load(f)
    limits = s["limits"]
    speed = s["speed"]
    fastest = s["time_scaling"]["speed"]
    at = read(at_csv)
    t0 = at["t"][0]
    fast = read(fastest_csv) if fastest_csv else None
    names = list(limits)
    fig, axes = plt.subplots(len(names), 1, figsize=(8.5, 2.4 * len(names) + 0.6),
                             squeeze=False, sharex=True)
    for ax, name in zip(axes[:, 0], names):
        b = limits[name]
        lo = b["lower"] if b["lower"] is not None else -math.inf
        hi = b["upper"] if b["upper"] is not None else math.inf
        u = at["u:" + name]
        tt = t0 + speed * (at["t"] - t0)
        ax.plot(tt, u, color="tab:red" if b["steps_outside"] else "tab:blue",
                label="x%.4g (as checked)" % speed)
        if fast is not None:
            ax.plot(t0 + fastest * (fast["t"] - t0), fast["u:" + name], color="tab:green",
                    label="x%.4g (fastest feasible)" % fastest)
        top, bottom = np.nanmax(u), np.nanmin(u)
        if fast is not None:
            top = max(top, np.nanmax(fast["u:" + name]))
            bottom = min(bottom, np.nanmin(fast["u:" + name]))
        span = max(top - bottom, 1e-9)
        ymin = min(bottom, lo if math.isfinite(lo) else bottom) - 0.1 * span
        ymax = max(top, hi if math.isfinite(hi) else top) + 0.1 * span
        for bound in (lo, hi):
            if math.isfinite(bound):
                ax.axhline(bound, color="k", linestyle="--", linewidth=0.8)
        if math.isfinite(hi):
            ax.axhspan(hi, ymax, color="0.85", zorder=0)
        if math.isfinite(lo):
            ax.axhspan(ymin, lo, color="0.85", zorder=0)
        ax.set_ylim(ymin, ymax)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("the task's own time t0 + speed (t - t0), s")
    fig.suptitle("%s: feasibility (inputs in their units; shaded: outside the bounds)" %
                 s["scenario"], fontsize=10)
    fig.tight_layout()
    out = os.path.join(os.path.dirname(os.path.abspath(summary)), "feasibility.png")
    fig.savefig(out, dpi=110)
    print("wrote " + out)


if __name__ == "__main__":
    main()
