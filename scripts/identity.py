#!/usr/bin/env python3
"""Runs every shipped scenario through one underact binary, or compares two such runs.

    scripts/identity.py run BINARY OUTDIR      # every command on every example, into OUTDIR
    scripts/identity.py compare DIR_A DIR_B    # the two runs, file by file, to the last bit

A restructuring or an optimisation that must not change results is checked by running the
binary built before it and the one built after it, then comparing. Compared: every file the
commands write (CSV cell by cell as text, JSON value by value) and what they print on stdout
and stderr. Left out, because they are wall-clock times of this machine: the CSV column
`step_time_us`, the JSON keys `step_time_median_us`, `step_time_worst_us` and `seconds`, and
printed lines that report how long something took. For changes that rename or add figures on
purpose: `--rename OLD=NEW` (repeatable) maps a JSON key of DIR_A to its new name in DIR_B;
`--new-key KEY` (repeatable) is a key that DIR_A's summaries may lack (left out of both);
`--status-reason` reads DIR_A's summaries as holding the reason text under `status` and the status under `status_code`
(DIR_B: the status under `status`, the reason under `reason`). `--numeric` also says, for each
CSV that differs, by how much: the largest difference of a value relative to its column's
largest magnitude, or to 1e-6 for a column at round-off level (for changes that move round-off
on purpose).
Exit code 0 when everything is identical, 1 otherwise (each difference printed).
"""
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EX = os.path.join(ROOT, "examples")

MODELS = ["acroboter_planar", "acroboter_spatial", "overhead_crane"]
CONTROL = ["acroboter_planar", "acroboter_planar_paper_gains", "acroboter_spatial_section6",
           "acroboter_spatial_rectangle", "overhead_crane"]
CLOSED_FORM = ["pendulum_fig3", "rectangle_experiment"]
# the servo-constraint literature's other benchmarks, each closed loop as shipped
OTHER_LOOPS = ["tower_crane", "quadrotor_slung_load_lqr", "mass_spring_chain"]

WALL_CLOCK_COLUMNS = {"step_time_us"}
WALL_CLOCK_KEYS = {"step_time_median_us", "step_time_worst_us", "seconds"}
WALL_CLOCK_LINE = re.compile(r"(in [0-9.]+ s\b|[0-9.]+ s on [0-9]+ threads|runs/s)")


def commands(out):
    """(name, argv) of every run; each writes into out/<name> when it has an -o."""
    runs = []
    for m in MODELS:
        runs.append((f"check_{m}", ["check", f"{EX}/{m}.yaml"]))
        runs.append((f"equilibrium_{m}", ["equilibrium", f"{EX}/{m}.yaml", "-o",
                                          f"{out}/equilibrium_{m}/u.csv"]))
    runs.append(("simulate_open_planar", ["simulate-open", f"{EX}/acroboter_planar.yaml",
                                          "--inputs", f"{out}/equilibrium_acroboter_planar/u.csv",
                                          "--perturb", "x3=0.01", "--perturb", "x4=0.01",
                                          "-o", f"{out}/simulate_open_planar"]))
    for s in CONTROL:
        runs.append((f"simulate_{s}", ["simulate", f"{EX}/{s}.yaml", "-o", f"{out}/simulate_{s}"]))
        runs.append((f"inverse_{s}", ["inverse", f"{EX}/{s}.yaml", "-o", f"{out}/inverse_{s}"]))
        runs.append((f"inverse_bdf2_{s}", ["inverse", f"{EX}/{s}.yaml", "--discretisation",
                                           "bdf2", "-o", f"{out}/inverse_bdf2_{s}"]))
        runs.append((f"stability_{s}", ["stability", f"{EX}/{s}.yaml", "-o",
                                        f"{out}/stability_{s}"]))
    for s in OTHER_LOOPS:
        runs.append((f"simulate_{s}", ["simulate", f"{EX}/{s}.yaml", "-o", f"{out}/simulate_{s}"]))
    runs.append(("design_planar", ["design-gains", f"{EX}/acroboter_planar.yaml", "-o",
                                   f"{out}/design_planar/lqr.yaml"]))
    runs.append(("sweep_planar", ["sweep", f"{EX}/acroboter_planar.yaml", "--runs", "16",
                                  "--threads", "2", "-o", f"{out}/sweep_planar"]))
    for c in CLOSED_FORM:
        runs.append((f"closed_form_{c}", ["closed-form", f"{EX}/{c}.yaml", "-o",
                                          f"{out}/closed_form_{c}"]))
    return runs


def run(binary, out):
    os.makedirs(out, exist_ok=True)
    env = dict(os.environ, UNDERACT_NO_PLOTS="1")
    for name, argv in commands(out):
        p = subprocess.run([binary] + argv, capture_output=True, text=True, env=env, cwd=ROOT)
        # paths of this run's own directory would differ between the two runs
        text = (p.stdout + "\n--- stderr\n" + p.stderr).replace(out, "OUT")
        with open(os.path.join(out, name + ".log"), "w") as f:
            f.write(f"exit {p.returncode}\n" + text)
        print(f"{name}: exit {p.returncode}")


def csv_rows(path):
    with open(path) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    keep = [i for i, h in enumerate(header) if h not in WALL_CLOCK_COLUMNS]
    return [[row.split(",")[i] if i < len(row.split(",")) else None for i in keep]
            for row in lines]


def strip(j, rename, drop=(), status_reason=False):
    if isinstance(j, dict):
        if status_reason and "status_code" in j:
            j = dict(j)
            code, text = j.pop("status_code"), j.pop("status")
            j["status"] = code
            if code != "ok":
                j["reason"] = text
        return {rename.get(k, k): strip(v, rename, drop, status_reason) for k, v in j.items()
                if k not in WALL_CLOCK_KEYS and k not in drop}
    if isinstance(j, list):
        return [strip(v, rename, drop, status_reason) for v in j]
    return j


def log_lines(path):
    with open(path) as f:
        return [l for l in f.read().splitlines() if not WALL_CLOCK_LINE.search(l)]


def numeric_difference(ra, rb):
    """The largest |a - b| / max(|column|, 1e-6) over the rows, and its column's name: a column
    at round-off level (a constraint violation of 1e-15) counts against 1e-6, and Newton's
    counts and condition estimates are not results."""
    worst, where = 0.0, ""
    header = ra[0]
    skip = {"newton_iterations", "condition"}
    cols = list(zip(*[r for r in ra[1:] if len(r) == len(header)]))
    colsb = list(zip(*[r for r in rb[1:] if len(r) == len(header)]))
    for name, x, y in zip(header, cols, colsb):
        if name in skip:
            continue
        try:
            xs, ys = [float(v) for v in x], [float(v) for v in y]
        except ValueError:
            continue
        scale = max(max((abs(v) for v in xs if v == v), default=0.0), 1e-6)
        d = max((abs(p - q) for p, q in zip(xs, ys) if p == p and q == q), default=0.0) / scale
        if d > worst:
            worst, where = d, name
    return worst, where


def compare(a, b, rename, new_keys=(), status_reason=False, numeric=False):
    differences = 0
    files = []
    for root, _, names in os.walk(a):
        for n in names:
            files.append(os.path.relpath(os.path.join(root, n), a))
    for rel in sorted(files):
        pa, pb = os.path.join(a, rel), os.path.join(b, rel)
        if not os.path.exists(pb):
            print(f"{rel}: missing in {b}")
            differences += 1
            continue
        if rel.endswith(".csv"):
            ra, rb = csv_rows(pa), csv_rows(pb)
            if ra != rb:
                first = next((i for i, (x, y) in enumerate(zip(ra, rb)) if x != y),
                             min(len(ra), len(rb)))
                print(f"{rel}: differs from row {first} ({len(ra)} and {len(rb)} rows)")
                if numeric and len(ra) == len(rb):
                    d, col = numeric_difference(ra, rb)
                    print(f"    largest difference {d:.3g} of its column's magnitude ({col})")
                differences += 1
        elif rel.endswith(".json"):
            with open(pa) as fa, open(pb) as fb:
                ja = strip(json.load(fa), rename, new_keys, status_reason)
                jb = strip(json.load(fb), {}, new_keys)
            if ja != jb:
                keys = sorted(set(ja) ^ set(jb)) if isinstance(ja, dict) else []
                changed = sorted(k for k in ja if k in jb and ja[k] != jb[k]) \
                    if isinstance(ja, dict) else []
                print(f"{rel}: differs (keys only in one: {keys}; values: {changed})")
                differences += 1
        elif rel.endswith(".log"):
            la, lb = log_lines(pa), log_lines(pb)
            if la != lb:
                first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y),
                             min(len(la), len(lb)))
                shown = la[first] if first < len(la) else "<end>"
                print(f"{rel}: output differs at line {first}: {shown!r}")
                differences += 1
        else:
            with open(pa, "rb") as fa, open(pb, "rb") as fb:
                if fa.read() != fb.read():
                    print(f"{rel}: differs")
                    differences += 1
    print(f"{len(files)} files compared, {differences} differ")
    return differences == 0


def main():
    args = sys.argv[1:]
    if len(args) == 3 and args[0] == "run":
        run(os.path.abspath(args[1]), os.path.abspath(args[2]))
        return 0
    if len(args) >= 3 and args[0] == "compare":
        rename, new_keys, status_reason, numeric = {}, set(), False, False
        rest = args[3:]
        while rest:
            if rest[0] == "--status-reason":
                status_reason, rest = True, rest[1:]
            elif rest[0] == "--numeric":
                numeric, rest = True, rest[1:]
            elif rest[0] == "--rename" and len(rest) >= 2 and "=" in rest[1]:
                old, new = rest[1].split("=", 1)
                rename[old], rest = new, rest[2:]
            elif rest[0] == "--new-key" and len(rest) >= 2:
                new_keys.add(rest[1])
                rest = rest[2:]
            else:
                print(__doc__)
                return 2
        return 0 if compare(args[1], args[2], rename, new_keys, status_reason, numeric) else 1
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main())
