#!/usr/bin/env python3
"""Pictures of a spatial run of any model (`underact simulate`, `inverse` or `simulate-open`):
  paths.png       3-D view: each output point's desired and actual path (the outputs that are a
                  point's position, from the run's scene.json), and the trace of every point mass
                  and of every point on a rail or in a plane
  timeseries.png  the inputs and every servo output's error against time
  robot.gif       an animation of the model: its bodies, cables, springs and links (scene.json)
Usage: plot_spatial.py RUN_DIR [--no-animation]; RUN_DIR holds the run's timeseries.csv and
scene.json. Names come from the run, none is assumed. Needs /usr/bin/python3 with
python3-matplotlib (and python3-pil for the GIF)."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("plot_spatial.py: %s has no rows" % path)
    cols = {k: [] for k in rows[0]}
    for r in rows:
        for k, v in r.items():
            try:
                cols[k].append(float(v))
            except (TypeError, ValueError):
                cols[k].append(float("nan"))
    return cols


def read_scene(run):
    path = os.path.join(run, "scene.json")
    if not os.path.exists(path):
        sys.exit("plot_spatial.py: %s not found (written by underact's runs; for an older run "
                 "folder: underact view RUN_DIR --model FILE)" % path)
    with open(path) as f:
        scene = json.load(f)
    for k in ("points", "bodies", "lines", "arrows", "output_points"):
        scene.setdefault(k, [])  # a list the model has no element of is absent
    return scene


class Points:
    """The scene's point maps evaluated on the run's coordinates (q: simulated, else qd:)."""

    def __init__(self, scene, c):
        self.c = c
        self.maps = {p["name"]: p for p in scene["points"]}
        self.rows = len(c["t"])

    def column(self, coordinate):
        return self.c.get("q:" + coordinate) or self.c.get("qd:" + coordinate)

    def at(self, name, k):
        p = self.maps[name]
        x = list(p["offset"])
        for coord, d in zip(p["coordinates"], p["directions"]):
            col = self.column(coord)
            v = col[k] if col else 0.0
            x = [a + b * v for a, b in zip(x, d)]
        return x

    def trace(self, name):
        pts = [self.at(name, k) for k in range(self.rows)]
        return [list(a) for a in zip(*pts)]


def paths(scene, c, out):
    pts = Points(scene, c)
    fig = plt.figure(figsize=(8, 6.5))
    ax = fig.add_subplot(projection="3d")
    drawn = 0
    for op in scene.get("output_points", []):
        names = op["outputs"]
        if all("p:" + n in c for n in names):
            ax.plot(*[c["p:" + n] for n in names], "k--", lw=1, label="%s, desired" % op["name"])
            drawn += 1
        if all("h:" + n in c for n in names):
            ax.plot(*[c["h:" + n] for n in names], lw=1.5, label="%s, actual" % op["name"])
            drawn += 1
    for p in scene["points"]:
        n = len(p["coordinates"])
        if n and (p["mass"] > 0 or n < 3):
            ax.plot(*pts.trace(p["name"]), lw=0.8, alpha=0.8, label="point %s" % p["name"])
            drawn += 1
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_zlabel("z, m")
    if drawn:
        ax.legend(fontsize=7, loc="upper left")
    ax.set_title("%s: paths over %.3g s" % (scene["model"], c["t"][-1] - c["t"][0]))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def timeseries(scene, c, out):
    t = c["t"]
    inputs = [k for k in c if k.startswith("u:")]
    outputs = [k[2:] for k in c if k.startswith("p:") and "h:" + k[2:] in c]
    torques = {a["input"] for a in scene.get("arrows", []) if a.get("torque")}
    n = 2 if outputs else 1
    fig, axes = plt.subplots(n, 1, figsize=(9, 3.2 * n), sharex=True)
    axes = axes if n > 1 else [axes]
    for k in inputs:
        name = k[2:]
        axes[0].plot(t, c[k], lw=1, label="%s, %s" % (name, "N m" if name in torques else "N"))
    axes[0].set_ylabel("inputs")
    if inputs:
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
    fig.suptitle("%s: inputs and servo output errors" % scene["model"])
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def animate(scene, c, out, seconds_per_frame=0.1):
    """The model's bodies (their points joined), lines (cables, springs, links) and point masses."""
    pts = Points(scene, c)
    t = c["t"]
    step = max(1, int(round(seconds_per_frame / (t[1] - t[0])))) if len(t) > 1 else 1
    frames = list(range(0, len(t), step))
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    segments = []  # (style, width, [point names])
    for b in scene.get("bodies", []):
        ring = b["points"] + b["points"][:1] if len(b["points"]) > 2 else b["points"]
        segments.append(("C0-", 2.0, ring))
    for line in scene.get("lines", []):
        style = "C1-" if line["kind"] in ("cable", "elastic_cable") else "k-"
        segments.append((style, 1.0, line["points"]))
    masses = [p["name"] for p in scene["points"] if p["mass"] > 0]
    artists = [ax.plot([], [], [], style, lw=w)[0] for style, w, _ in segments]
    dots = ax.plot([], [], [], "ko", ms=4)[0]
    lo = [min(v) for v in zip(*[pts.at(p["name"], 0) for p in scene["points"]])]
    hi = lo[:]
    for k in frames:
        for p in scene["points"]:
            x = pts.at(p["name"], k)
            lo = [min(a, b) for a, b in zip(lo, x)]
            hi = [max(a, b) for a, b in zip(hi, x)]
    span = max(max(h - l for h, l in zip(hi, lo)), 0.1)
    for setter, a in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), range(3)):
        m = 0.5 * (lo[a] + hi[a])
        setter(m - 0.55 * span, m + 0.55 * span)
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_zlabel("z, m")
    title = ax.set_title("")

    def put(artist, xs):
        artist.set_data([x[0] for x in xs], [x[1] for x in xs])
        artist.set_3d_properties([x[2] for x in xs])

    def draw(i):
        k = frames[i]
        for artist, (_, _, names) in zip(artists, segments):
            put(artist, [pts.at(n, k) for n in names])
        put(dots, [pts.at(n, k) for n in masses])
        title.set_text("%s, t = %.1f s" % (scene["model"], t[k]))
        return artists + [dots, title]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    anim.save(out, writer=animation.PillowWriter(fps=10))
    plt.close(fig)


def main():
    run = sys.argv[1]
    c = read(os.path.join(run, "timeseries.csv"))
    scene = read_scene(run)
    paths(scene, c, os.path.join(run, "paths.png"))
    timeseries(scene, c, os.path.join(run, "timeseries.png"))
    written = ["paths.png", "timeseries.png"]
    if "--no-animation" not in sys.argv:
        animate(scene, c, os.path.join(run, "robot.gif"))
        written.append("robot.gif")
    for w in written:
        print("wrote %s" % os.path.join(run, w))


if __name__ == "__main__":
    main()
