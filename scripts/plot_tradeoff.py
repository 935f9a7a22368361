#!/usr/bin/env python3
"""The gain design's trade-off: for the designs DIR/NAME.json (scripts/tradeoff.sh), the
slowest decay rate at rest (1/s) against the noise gain (the rms deviation of the inputs from
the feedforward in the noisy runs, N), one point per design labelled with its radius bound and
noise weight, the scenario's own gains as a star. Usage: plot_tradeoff.py DIR NAME...; writes
DIR/tradeoff.png. Also for the LQR designs of scripts/tradeoff_lqr.sh (labelled by W_u)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out, names = sys.argv[1], sys.argv[2:]
    designs = []
    for name in names:
        with open(os.path.join(out, "%s.json" % name)) as f:
            d = json.load(f)
        st = d["settings"]
        if st.get("method") == "lqr" and name == "scenario":
            label = "LQR, the scenario's design.lqr weights"
        elif st.get("method") == "lqr":
            label = "LQR, W_u = %g" % st["input_weight_first"]
        else:
            label = "rho < %g, w_n = %g" % (st["spectral_radius"], st["noise_weight"])
        designs.append((label, d))
    base = designs[0][1]["scenario_gains"]
    inputs = list(base["noisy_input_rms"].keys())
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    # the input with the largest noise response: its rms deviation and its peak
    worst = max(inputs, key=lambda u: base["noisy_input_rms"][u])
    for ax, key, what in zip(axes, ["noisy_input_rms", "noisy_input_peak"],
                             ["rms deviation of %s" % worst, "peak |%s|" % worst]):
        xs = [d["designed"][key][worst] for _, d in designs]
        ys = [d["designed"]["decay_rate"] for _, d in designs]
        ax.plot(xs, ys, "o:", label="designed (in the order given)")
        for (w, _), x, y in zip(designs, xs, ys):
            ax.annotate(w, (x, y), textcoords="offset points", xytext=(5, 4), fontsize=7)
        ax.plot([base[key][worst]], [base["decay_rate"]], "*", ms=12, label="scenario's gains")
        ax.set_xscale("log")
        ax.set_xlabel("%s under measurement noise and delay, N" % what)
        ax.set_ylabel("slowest decay at rest, 1/s")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("gain design: decay rate against noise gain (%s)" % designs[0][1]["scenario"])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "tradeoff.png"), dpi=110)


if __name__ == "__main__":
    main()
