#!/usr/bin/env python3
"""Plots the output of `underact closed-form DIR`: for each path variant the climber-unit
trajectory of the single vs the double pendulum model, cable lengths and tensions; for each
open-loop run the desired and simulated path (top view and elevation) and the deviation."""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {k: np.array([float(r[j]) for r in rows[1:]]) for j, k in enumerate(rows[0])}


def closed_form(path):
    c = read(path)
    t = c["t"]
    tag = os.path.basename(path)[len("closed_form"):-4].lstrip("_") or "path"
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    ax[0].plot(t, c["p:x"], "k--", label="SU x^d")
    ax[0].plot(t, c["single:x_cu"], label="x_CU single pendulum")
    ax[0].plot(t, c["double:x_cu"], label="x_CU double pendulum")
    ax[0].plot(t, c["double:x_cc"], ":", label="x_CC double pendulum")
    ax[0].set_ylabel("x [m]")
    ax[1].plot(t, c["p:y"], "k--", label="SU y^d")
    ax[1].plot(t, c["single:y_cu"], label="y_CU single")
    ax[1].plot(t, c["double:y_cu"], label="y_CU double")
    ax[1].set_ylabel("y [m]")
    ax[2].plot(t, c["single:l"], label="l single")
    ax[2].plot(t, c["double:l1"], label="l1 double (main)")
    ax[2].plot(t, c["double:l2"], label="l2 double (lower)")
    ax[2].set_ylabel("cable length [m]")
    ax[3].plot(t, c["single:ax_cu"], label="x_CU'' single")
    ax[3].plot(t, c["double:ax_cu"], label="x_CU'' double")
    ax[3].set_ylabel("climber accel. [m/s^2]")
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(f"closed forms ({tag}): single vs double pendulum", fontsize=10)
    fig.tight_layout()
    out = os.path.join(os.path.dirname(path), f"closed_form_{tag}.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


def open_loop(paths, outdir):
    groups = {}
    for p in paths:
        base = os.path.basename(p)[len("open_loop"):-4].lstrip("_")
        shape, _, ff = base.rpartition("_")
        groups.setdefault(shape or "path", []).append((ff, read(p)))
    for shape, runs in groups.items():
        fig, ax = plt.subplots(1, 3, figsize=(14, 4.3))
        first = runs[0][1]
        ax[0].plot(first["p:x"], first["p:y"], "k--", label="desired")
        ax[1].plot(first["p:y"], first["p:z"], "k--", label="desired")
        for ff, c in runs:
            ax[0].plot(c["q:xs"], c["q:ys"], label=f"simulated, {ff} feedforward")
            ax[1].plot(c["q:ys"], c["q:zs"], label=f"simulated, {ff} feedforward")
            ax[2].plot(c["t"], 1000 * c["deviation"], label=f"{ff} feedforward")
        ax[0].set_xlabel("x [m]")
        ax[0].set_ylabel("y [m]")
        ax[0].set_title("top view", fontsize=9)
        ax[0].set_aspect("equal", adjustable="datalim")
        ax[1].set_xlabel("y [m]")
        ax[1].set_ylabel("z [m]")
        ax[1].set_title("elevation", fontsize=9)
        ax[2].set_xlabel("t [s]")
        ax[2].set_ylabel("|deviation| [mm]")
        ax[2].set_title("path deviation of the SU", fontsize=9)
        for a in ax:
            a.grid(True, alpha=0.3)
            a.legend(fontsize=7)
        fig.suptitle(f"open-loop double-pendulum plant, {shape} path", fontsize=10)
        fig.tight_layout()
        out = os.path.join(outdir, f"open_loop_{shape}.png")
        fig.savefig(out, dpi=110)
        plt.close(fig)
        print("wrote", out)


def main():
    d = sys.argv[1]
    for p in sorted(glob.glob(os.path.join(d, "closed_form*.csv"))):
        closed_form(p)
    ol = sorted(glob.glob(os.path.join(d, "open_loop*.csv")))
    if ol:
        open_loop(ol, d)


if __name__ == "__main__":
    main()
