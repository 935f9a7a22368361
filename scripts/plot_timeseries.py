#!/usr/bin/env python3
"""Plots an underact timeseries.csv: positions, velocities, servo outputs, inputs, multipliers
and the constraint violation, one PNG per group, next to the CSV. Units: SI (m, m/s, N)."""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        try:
            cols[name] = np.array([float(r[j]) for r in body])
        except ValueError:
            pass  # text columns such as status
    return cols


def group(cols, prefix):
    return [(k[len(prefix):], v) for k, v in cols.items() if k.startswith(prefix)]


def panel(ax, t, series, ylabel, log=False):
    for name, v in series:
        if log:
            ax.semilogy(t, np.maximum(np.abs(v), 1e-18), label=name)
        else:
            ax.plot(t, v, label=name)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if series:
        ax.legend(fontsize=7, ncol=min(len(series), 4))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("csv")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    cols = read(a.csv)
    t = cols["t"]
    outdir = os.path.dirname(os.path.abspath(a.csv))
    groups = [
        ("q:", "position [m]", False),
        ("v:", "velocity [m/s]", False),
        ("h:", "servo output h(q) [m]", False),
        ("u:", "input [N]", False),
        ("lambda:", "multiplier", False),
        ("phi:", "|constraint violation|", True),
    ]
    present = [(p, y, lg) for p, y, lg in groups if group(cols, p)]
    fig, axes = plt.subplots(len(present), 1, figsize=(9, 2.3 * len(present)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, (p, y, lg) in zip(axes, present):
        panel(ax, t, group(cols, p), y, lg)
    axes[-1].set_xlabel("t [s]")
    if a.title:
        fig.suptitle(a.title, fontsize=10)
    fig.tight_layout()
    path = os.path.join(outdir, "timeseries.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)

    # Planar path of every point with x/z coordinates, if the columns are there.
    xs = [k[2:] for k in cols if k.startswith("q:x")]
    pairs = [(x, "z" + x[1:]) for x in xs if "q:z" + x[1:] in cols]
    if pairs:
        fig, ax = plt.subplots(figsize=(6, 5))
        for x, z in pairs:
            ax.plot(cols["q:" + x], cols["q:" + z], label=f"({x}, {z})")
            ax.plot(cols["q:" + x][0], cols["q:" + z][0], "k.", ms=4)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        ax.set_title("paths in the x-z plane (dots: start)", fontsize=9)
        fig.tight_layout()
        path = os.path.join(outdir, "paths.png")
        fig.savefig(path, dpi=110)
        print("wrote", path)


if __name__ == "__main__":
    main()
