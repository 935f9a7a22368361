#!/usr/bin/env python3
"""Log-log plot of the scaling benchmarks in the JSON of scripts/bench.sh: median controller
step against n for dense and sparse LU, with the Newton matrix reused (the default) and
refreshed every iteration (full Newton), worst steps dotted. Usage: plot_scaling.py JSON PNG"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

b = json.load(open(sys.argv[1]))
scal = [x for x in b["benchmarks"] if x["name"].startswith("BM_Scaling")]
if not scal:
    sys.exit("no BM_Scaling results in " + sys.argv[1])
series = {}
for x in scal:
    series.setdefault(x["label"], []).append(x)
style = {"partitioned_dense": ("C0", "o"), "full_dense": ("C1", "s"), "full_sparse": ("C2", "^")}
fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
for ax, mode, title in ((axes[0], "reuse", "Newton matrix reused (default)"),
                        (axes[1], "full_newton", "new Newton matrix every iteration")):
    for variant, (c, mk) in style.items():
        pts = sorted(series.get(f"{variant}/{mode}", []), key=lambda x: x["n"])
        if not pts:
            continue
        n = [x["n"] for x in pts]
        ax.loglog(n, [x["median_us"] for x in pts], color=c, marker=mk,
                  label=variant.replace("_", ", ") + " LU, median")
        ax.loglog(n, [x["worst_us"] for x in pts], color=c, ls=":", lw=1,
                  label=variant.replace("_", ", ") + " LU, worst")
    n0 = [7, 224]
    ax.loglog(n0, [2.0 * (v / 7) for v in n0], "k--", lw=0.8, label="slope 1")
    ax.loglog(n0, [2.0 * (v / 7) ** 3 for v in n0], "k-.", lw=0.8, label="slope 3")
    ax.set_title(title)
    ax.set_xlabel("n (coordinates), K units, n = 7K")
    ax.grid(True, which="both", alpha=0.3)
axes[0].set_ylabel("controller step [us]")
handles, labels = axes[1].get_legend_handles_labels()
fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8)
fig.suptitle("Scaling: K planar ACROBOTER units on one rail, 100 steps of 0.01 s each")
fig.tight_layout(rect=(0, 0.13, 1, 1))
fig.savefig(sys.argv[2], dpi=90)
print("wrote", sys.argv[2])
