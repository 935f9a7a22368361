#!/usr/bin/env python3
"""Plots an `underact simulate` timeseries.csv in the layout of the paper's Fig. 5:
(a) the climber coordinate: desired (numerical inverse dynamics), the single and double
pendulum closed forms, and the simulated plant; (b) inputs; (c) multipliers; (d) paths of the
points in the x-z plane, desired dashed and simulated solid; then for every servo output the
desired and simulated value and the error. Writes fig5.png next to the CSV. SI units."""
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
    cols = {}
    for j, k in enumerate(rows[0]):
        try:
            cols[k] = np.array([float(r[j]) for r in rows[1:]])
        except ValueError:
            pass
    return cols


def names(c, prefix):
    return [k[len(prefix):] for k in c if k.startswith(prefix)]


def main():
    path = sys.argv[1]
    c = read(path)
    t = c["t"]
    outputs = names(c, "p:")
    coords = names(c, "q:")
    ref = [k for k in c if k.startswith("cf:")]
    climber = ref[0][3:].rsplit("_", 1)[0] if ref else coords[0]
    npanel = 4 + 2 * len(outputs)
    ncol = 2
    nrow = (npanel + 1) // 2
    fig, axes = plt.subplots(nrow, ncol, figsize=(12, 2.6 * nrow))
    axes = axes.ravel()
    letters = "abcdefghijklmnopqrstuvwxyz"
    k = 0

    def next_ax(title):
        nonlocal k
        ax = axes[k]
        ax.set_title(f"({letters[k]}) {title}", fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
        k += 1
        return ax

    ax = next_ax(f"climber {climber} [m]")
    ax.plot(t, c["qd:" + climber], label="desired (numerical)")
    for r in ref:
        ax.plot(t, c[r], "--", label=r[3:].replace(climber + "_", "") + " pendulum closed form")
    ax.plot(t, c["q:" + climber], ":", label="simulated")
    ax.legend(fontsize=7)
    ax = next_ax("inputs [N]")
    for u in names(c, "u:"):
        ax.plot(t, c["u:" + u], label=u)
    ax.legend(fontsize=7, ncol=4)
    ax = next_ax("multipliers (controller)")
    for m in names(c, "lambda:"):
        ax.plot(t, c["lambda:" + m], label=m)
    ax.legend(fontsize=7)
    ax = next_ax("paths in the x-z plane [m]: desired --, simulated -")
    for x in [q for q in coords if q.startswith("x")]:
        z = "z" + x[1:]
        if z in coords:
            line, = ax.plot(c["q:" + x], c["q:" + z], label=f"({x}, {z})")
            ax.plot(c["qd:" + x], c["qd:" + z], "--", color=line.get_color(), lw=0.8)
    ax.legend(fontsize=7)
    for o in outputs:
        ax = next_ax(f"{o} [m]")
        ax.plot(t, c["p:" + o], "--", label="desired")
        ax.plot(t, c["h:" + o], label="simulated")
        ax.legend(fontsize=7)
        ax = next_ax(f"{o} error h - p [m]")
        ax.plot(t, c["h:" + o] - c["p:" + o])
    for a in axes[k:]:
        a.axis("off")
    for a in axes[max(0, k - 2):k]:
        a.set_xlabel("t [s]")
    fig.suptitle("closed loop: " + os.path.basename(os.path.dirname(os.path.abspath(path))), fontsize=10)
    fig.tight_layout()
    out = os.path.join(os.path.dirname(os.path.abspath(path)), "fig5.png")
    fig.savefig(out, dpi=100)
    print("wrote", out)


if __name__ == "__main__":
    main()
