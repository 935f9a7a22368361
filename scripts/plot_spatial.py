#!/usr/bin/env python3
"""Pictures of a spatial ACROBOTER run (examples/acroboter_spatial_section6.yaml):
  paths.png       3-D view: the SU's CG desired and simulated, the cable connector, the climber
  timeseries.png  the inputs and every servo output's error against time (as for Fig. 5)
  robot.gif       an animation of the robot: the RRT links, the cables, the plate, the tool point
Usage: plot_spatial.py RUN_DIR [--no-animation]; RUN_DIR holds the timeseries.csv of `underact
simulate` (or `inverse`: then the controller's desired motion is drawn). Needs /usr/bin/python3
with python3-matplotlib (and python3-pil for the GIF)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402

ANCHOR = (-0.6, 0.0, 0.0)  # the climber's joint 1, examples/acroboter_spatial.yaml


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [] for k in rows[0]}
    for r in rows:
        for k, v in r.items():
            try:
                cols[k].append(float(v))
            except (TypeError, ValueError):
                cols[k].append(float("nan"))
    return cols


def pick(c, name):
    """A coordinate of the plant (q:) if simulated, else the controller's (qd:)."""
    return c["q:" + name] if "q:" + name in c else c["qd:" + name]


def point(c, p, k):
    """Point p at row k; the climber's points J, E have no z coordinate (the ceiling, z = 0)."""
    return [pick(c, a + p)[k] if ("q:" + a + p in c or "qd:" + a + p in c) else 0.0
            for a in ("x", "y", "z")]


def paths(c, out):
    fig = plt.figure(figsize=(8, 6.5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(c["p:x"], c["p:y"], c["p:z"], "k--", lw=1, label="SU CG, desired")
    if "h:x" in c:
        ax.plot(c["h:x"], c["h:y"], c["h:z"], "C0", lw=1.5, label="SU CG, simulated")
    ax.plot(pick(c, "xC"), pick(c, "yC"), pick(c, "zC"), "C1", label="cable connector")
    zero = [0.0] * len(c["t"])
    ax.plot(pick(c, "xE"), pick(c, "yE"), zero, "C2", label="climber end effector E")
    ax.plot(pick(c, "xJ"), pick(c, "yJ"), zero, "C3", label="climber elbow J")
    cf = [k for k in c if k.startswith("cf:") and k.endswith("_double")]
    if len(cf) == 2:
        ax.plot(c[cf[0]], c[cf[1]], zero, "k:", label="E, double-pendulum closed form")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_zlabel("z, m")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("spatial ACROBOTER: paths over %.0f s" % c["t"][-1])
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def timeseries(c, out):
    t = c["t"]
    inputs = [k for k in c if k.startswith("u:")]
    outputs = [k[2:] for k in c if k.startswith("p:") and "h:" + k[2:] in c]
    n = 2 if outputs else 1
    fig, axes = plt.subplots(n, 1, figsize=(9, 3.2 * n), sharex=True)
    axes = axes if n > 1 else [axes]
    for k in inputs:
        name = k[2:]
        unit = "N m" if name.startswith(("tau", "M_")) else "N"
        axes[0].plot(t, c[k], lw=1, label="%s, %s" % (name, unit))
    axes[0].set_ylabel("inputs")
    axes[0].legend(fontsize=7, ncol=4)
    axes[0].grid(True, alpha=0.3)
    if outputs:
        for o in outputs:
            e = [abs(h - p) for h, p in zip(c["h:" + o], c["p:" + o])]
            axes[1].semilogy(t, [max(v, 1e-16) for v in e], lw=1, label=o)
        axes[1].set_ylabel("|h - p| (m, or direction cosines)")
        axes[1].legend(fontsize=7, ncol=4)
        axes[1].grid(True, alpha=0.3)
    axes[-1].set_xlabel("t, s")
    fig.suptitle("spatial ACROBOTER: inputs and servo output errors")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def animate(c, out, seconds_per_frame=0.1):
    t = c["t"]
    step = max(1, int(round(seconds_per_frame / (t[1] - t[0]))))
    frames = list(range(0, len(t), step))
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    lines = {name: ax.plot([], [], [], style, lw=w)[0] for name, style, w in [
        ("rrt", "C3o-", 2.5), ("main", "k-", 1), ("orient", "C1-", 1), ("plate", "C0-", 2),
        ("tool", "C0-", 1.5), ("path", "C0:", 1)]}
    ax.set_xlim(-0.7, 0.5)
    ax.set_ylim(-0.6, 0.6)
    ax.set_zlim(-1.9, 0.1)
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_zlabel("z, m")
    title = ax.set_title("")

    def draw(i):
        k = frames[i]
        J = point(c, "J", k)[:2] + [0.0]
        E = point(c, "E", k)[:2] + [0.0]
        C = point(c, "C", k)
        P = [point(c, str(j), k) for j in (1, 2, 3, 4)]
        O = [sum(p[a] for p in P[:3]) / 3 for a in range(3)]

        def put(line, pts):
            line.set_data([p[0] for p in pts], [p[1] for p in pts])
            line.set_3d_properties([p[2] for p in pts])

        put(lines["rrt"], [ANCHOR, J, E])
        put(lines["main"], [E, C])
        put(lines["orient"], [P[0], C, P[1], C, P[2]])
        put(lines["plate"], [P[0], P[1], P[2], P[0]])
        put(lines["tool"], [O, P[3]])
        hx = c["h:x"] if "h:x" in c else c["p:x"]
        hy = c["h:y"] if "h:y" in c else c["p:y"]
        hz = c["h:z"] if "h:z" in c else c["p:z"]
        put(lines["path"], list(zip(hx[:k + 1], hy[:k + 1], hz[:k + 1])))
        title.set_text("t = %.1f s" % t[k])
        return list(lines.values()) + [title]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    anim.save(out, writer=animation.PillowWriter(fps=10))
    plt.close(fig)


def main():
    run = sys.argv[1]
    c = read(os.path.join(run, "timeseries.csv"))
    paths(c, os.path.join(run, "paths.png"))
    timeseries(c, os.path.join(run, "timeseries.png"))
    written = ["paths.png", "timeseries.png"]
    if "--no-animation" not in sys.argv:
        animate(c, os.path.join(run, "robot.gif"))
        written.append("robot.gif")
    for w in written:
        print("wrote %s" % os.path.join(run, w))


if __name__ == "__main__":
    main()
