#!/usr/bin/env python3
"""Usage: plot_accuracy.py ACCURACY.csv OUT.png

Tables (markdown, on stdout) and a log-log plot of the convergence study written by
underact_accuracy: the ACROBOTER climber against the double-pendulum closed form (m), the crane's
relative input error against (13)/(17), and the crane's F_t roughness (largest second
difference over the move, N), against the step, one line per discretisation."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    for k in ("dt", "error", "roughness", "condition"):
        r[k] = float(r[k])


def series(case, formulation=None, servo=None):
    out = {}
    for r in rows:
        if r["case"] != case or (formulation and r["formulation"] != formulation):
            continue
        if servo and r["servo_constraints"] != servo:
            continue
        key = r["discretisation"] + ("" if servo or r["servo_constraints"] == "task"
                                     else " / " + r["servo_constraints"])
        out.setdefault(key, []).append(r)
    return out


def order(rs, k):
    a, b = rs[k - 1], rs[k]
    if a["error"] > 0 and b["error"] > 0:
        return math.log(a["error"] / b["error"]) / math.log(a["dt"] / b["dt"])
    return float("nan")


def table(title, data, value, unit, extra=None):
    print(f"\n**{title}** ({unit}; order = log(e_before / e) / log(h_before / h))\n")
    dts = sorted({r["dt"] for rs in data.values() for r in rs}, reverse=True)
    head = "| discretisation | " + " | ".join(f"{d * 1000:g} ms" for d in dts) + " |"
    print(head)
    print("|" + "---|" * (len(dts) + 1))
    for key, rs in data.items():
        rs = sorted(rs, key=lambda r: -r["dt"])
        cells = []
        for k, r in enumerate(rs):
            if r["status"] != "ok":
                cells.append(f"fails ({r['status']})")
                continue
            c = f"{r[value]:.3g}"
            if value == "error" and k > 0 and rs[k - 1]["status"] == "ok":
                c += f" ({order(rs, k):.2f})"
            cells.append(c)
        print(f"| {key} | " + " | ".join(cells) + " |")


acro_p = series("acroboter", "partitioned")
acro_f = series("acroboter", "full")
crane = series("crane")
crane4 = series("crane_c4")
table("ACROBOTER climber vs the double-pendulum closed form, partitioned", acro_p, "error", "m")
table("ACROBOTER climber vs the double-pendulum closed form, full", acro_f, "error", "m")
table("Crane (c6 paths): relative input error vs (13)/(17)", crane, "error", "relative")
table("Crane (c6 paths): roughness of F_t", crane, "roughness", "N")
table("Crane (c6 paths): condition estimate of the scaled Newton matrix (largest over the run)",
      crane, "condition", "pivot ratio")
table("Crane with c4 paths: relative input error", crane4, "error", "relative")

fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
style = {"backward_euler": "o-", "bdf2": "s-", "bdf3": "^-"}


def plot(a, data, value):
    for key, rs in data.items():
        rs = sorted(rs, key=lambda r: r["dt"])
        d = key.split(" / ")[0]
        ls = style.get(d, "o-")
        if "position" in key:
            ls = ls.replace("-", "--")
        a.loglog([r["dt"] * 1000 for r in rs], [r[value] for r in rs], ls, label=key)
    a.set_xlabel("step h (ms)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=7)


plot(ax[0], {**{"partitioned " + k: v for k, v in acro_p.items()},
             **{"full " + k: v for k, v in acro_f.items()}}, "error")
ax[0].set_title("ACROBOTER: climber vs closed form")
ax[0].set_ylabel("max |x1 - x1 closed form| (m)")
plot(ax[1], crane, "error")
ax[1].set_title("crane: relative input error vs (13)/(17)")
ax[1].set_ylabel("max |u - u exact| / max |u exact|")
plot(ax[2], crane, "roughness")
ax[2].set_title("crane: roughness of F_t over the move")
ax[2].set_ylabel("max |second difference of F_t| (N)")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
print(f"\nwrote {sys.argv[2]}", file=sys.stderr)
