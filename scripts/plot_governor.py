#!/usr/bin/env python3
"""The plot of a governed run (`controller.governor`): the path's rate s' and the time lost
t - s(t) over the run, then each bounded input against its bounds (outside them shaded).
Usage: plot_governor.py SUMMARY.json TIMESERIES.csv; writes governed.png beside the CSV."""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    summary, table = sys.argv[1], sys.argv[2]
    with open(summary) as f:
        s = json.load(f)
    with open(table, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    col = {k: np.array([float(r[j]) if r[j] else np.nan for r in rows[1:]])
           for j, k in enumerate(head) if k in ("t", "path_time") or k.startswith("u:")}
    t, s_t = col["t"], col["path_time"]
    limits = s.get("input_limits", {})
    names = list(limits)
    fig, axes = plt.subplots(len(names) + 1, 1, figsize=(8.5, 2.2 * (len(names) + 1) + 0.6),
                             squeeze=False, sharex=True)
    ax = axes[0, 0]
    rate = np.gradient(s_t, t)
    ax.plot(t, rate, color="tab:blue", label="rate s' (1: the task as written)")
    ax.set_ylabel("rate, 1")
    ax.set_ylim(0, max(1.05, np.nanmax(rate) * 1.05))
    twin = ax.twinx()
    twin.plot(t, t - s_t, color="tab:orange", label="time lost t - s(t), s")
    twin.set_ylabel("time lost, s")
    g = s.get("governor", {})
    ax.set_title("governed path: time lost %.3g s, least rate %.3g"
                 % (g.get("time_lost", math.nan), g.get("least_rate", math.nan)))
    lines = ax.get_legend_handles_labels()
    more = twin.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], loc="lower left", fontsize=8)
    for ax, name in zip(axes[1:, 0], names):
        b = limits[name]
        lo = b["lower"] if b["lower"] is not None else -math.inf
        hi = b["upper"] if b["upper"] is not None else math.inf
        u = col["u:" + name]
        ax.plot(t, u, color="tab:red" if b["steps_over"] else "tab:blue", label=name)
        top, bottom = np.nanmax(u), np.nanmin(u)
        span = max(top - bottom, 1e-9)
        view = (bottom - 0.3 * span, top + 0.3 * span)
        for edge, other in ((lo, view[0] - span), (hi, view[1] + span)):
            if math.isfinite(edge):
                ax.axhline(edge, color="k", lw=0.8, ls="--")
                ax.axhspan(min(edge, other), max(edge, other), color="0.85", zorder=0)
        ax.set_ylim(*view)
        unit = "N m" if name.startswith("M") or name.startswith("tau") else "N"
        ax.set_ylabel("%s, %s" % (name, unit))
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("t, s")
    fig.tight_layout()
    out = os.path.join(os.path.dirname(os.path.abspath(table)), "governed.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
