#!/usr/bin/env python3
"""Plots the stability_path.csv of `underact stability --along-path`: the frozen spectral radius
of the sampled closed loop at each instant along the task, with the stability bound 1, and the
dominant mode's growth rate. Writes stability_path.png next to the CSV."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    path = sys.argv[1]
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t"]) for r in rows]
    rho = [float(r["spectral_radius"]) for r in rows]
    growth = [float(r["growth_rate"]) for r in rows]
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    a.plot(t, rho, lw=1.2, label="frozen spectral radius")
    a.axhline(1.0, color="k", lw=0.8, ls="--", label="stability bound")
    a.fill_between(t, 1.0, rho, where=[r >= 1.0 for r in rho], color="tab:red", alpha=0.3,
                   label="unstable while the motion passes")
    a.set_ylabel("spectral radius")
    a.legend(loc="best", fontsize=8)
    a.grid(alpha=0.3)
    b.plot(t, growth, lw=1.0, color="tab:green")
    b.axhline(0.0, color="k", lw=0.8, ls="--")
    b.set_ylabel("dominant growth ln|mu|/dt, 1/s")
    b.set_xlabel("t, s")
    b.grid(alpha=0.3)
    fig.suptitle("sampled closed loop linearised along the path")
    fig.tight_layout()
    out = os.path.join(os.path.dirname(path) or ".", "stability_path.png")
    fig.savefig(out, dpi=100)
    print("wrote %s" % out)


if __name__ == "__main__":
    main()
