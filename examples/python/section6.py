#!/usr/bin/env python3
"""The paper's Section 6 run from Python: the planar ACROBOTER in closed loop (computed-torque
control, backward Euler inverse dynamics, PD on the measured state) and its Fig. 5 plot.

    PYTHONPATH=build/dev/python /usr/bin/python3 examples/python/section6.py [OUT_DIR]

Prints the summary figures (the same as `underact simulate`'s summary.json) and writes
OUT_DIR/fig5_python.png (default out/python_section6): (a) the climber coordinate, desired,
simulated and both closed forms; (b) the inputs; (c) the error of each servo output.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import underact  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "acroboter_planar.yaml")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out/python_section6"
    scenario = underact.load_scenario(SCENARIO)
    run = underact.simulate(scenario)
    s = run.summary
    print(f"{scenario.name}: {s['steps']} steps of {scenario.dt} s, status {s['status']}")
    print(f"  max |phi| after 1 s      {s['constraint_violation_max_after_1s']:.3g} m")
    print(f"  least cable tension      {s['cable_tension_min']:.4g} N")
    print("  largest |u|              " +
          ", ".join(f"{k} {v:.4g} N" for k, v in s["input_abs_max"].items()))
    print("  error in the last second " +
          ", ".join(f"{k} {v:.3g} m" for k, v in s["output_error_abs_max_last_1s"].items()))

    t = run["t"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t, run["qd:x1"], label="desired (numerical inverse dynamics)")
    ax[0].plot(t, run["cf:x1_single"], "--", label="single pendulum closed form")
    ax[0].plot(t, run["cf:x1_double"], "--", label="double pendulum closed form")
    ax[0].plot(t, run["q:x1"], ":", label="simulated")
    ax[0].set_ylabel("climber x1 [m]")
    ax[0].set_title("(a) the climber", loc="left", fontsize=9)
    for u in scenario.model.inputs:
        ax[1].plot(t, run["u:" + u], label=u)
    ax[1].set_ylabel("inputs [N]")
    ax[1].set_title("(b) inputs", loc="left", fontsize=9)
    for o in scenario.model.outputs:
        ax[2].semilogy(t, np.abs(run["h:" + o] - run["p:" + o]) + 1e-16, label=o)
    ax[2].set_ylabel("|h - p| [m]")
    ax[2].set_xlabel("t [s]")
    ax[2].set_title("(c) servo output errors", loc="left", fontsize=9)
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "fig5_python.png")
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
