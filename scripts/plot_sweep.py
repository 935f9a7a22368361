#!/usr/bin/env python3
"""Histograms of an `underact sweep`: for each gain set (runs_<label>.csv in DIR) the peak
output errors after settling (mm), the peak |input| (N) and the least cable tension (N) over
the runs that reached the end, overlaid. Usage: plot_sweep.py DIR LABEL...; writes
DIR/sweep.png."""
import csv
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
    ok = head.index("ok")
    data = [r for r in rows[1:] if r[ok] == "1"]
    cols = {}
    for j, k in enumerate(head[:-1]):
        cols[k] = np.array([float(r[j]) for r in data]) if data else np.array([])
    return cols, len(rows) - 1


def main():
    out, labels = sys.argv[1], sys.argv[2:]
    sets = {lab: read(os.path.join(out, "runs_%s.csv" % lab)) for lab in labels}
    first = sets[labels[0]][0]
    figs = [k for k in first if k.startswith("error_peak:")]
    figs += [k for k in first if k.startswith("input_peak:")]
    figs.append("tension_min")
    cols = 3
    rows = (len(figs) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for ax, key in zip(axes.flat, figs):
        scale, unit = (1e3, "mm") if key.startswith("error") else (1.0, "N")
        values = [sets[lab][0][key] * scale for lab in labels]
        finite = np.concatenate([v[np.isfinite(v)] for v in values]) if values else []
        if len(finite) == 0:
            ax.set_visible(False)
            continue
        bins = np.linspace(finite.min(), finite.max(), 30) if finite.max() > finite.min() else 10
        for lab, v in zip(labels, values):
            done, total = len(v), sets[lab][1]
            ax.hist(v[np.isfinite(v)], bins=bins, alpha=0.5,
                    label="%s (%d/%d ran)" % (lab, done, total))
        name = key.split(":")[-1]
        what = {"error_peak": "peak |error| of %s" % name, "input_peak": "peak |%s|" % name}
        ax.set_xlabel("%s, %s" % (what.get(key.split(":")[0], "least cable tension"), unit))
        ax.set_ylabel("runs")
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(figs):]:
        ax.set_visible(False)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=110)


if __name__ == "__main__":
    main()
