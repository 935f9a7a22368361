#!/usr/bin/env python3
"""Usage: scripts/error_matrix.py UNDERACT OUTDIR [EXAMPLE ...]

Is a run ever vouched for with a wrong input? Every example's feedforward (`underact inverse`)
at 10, 5, 2 and 1 ms with every discretisation, each input's true error measured against a fine
reference and judged, as the tool's own error estimate is, against the input's own size (its
peak in the reference, or the scenario's `run.error_scale`). A run whose status is ok while an
input is wrong by more than the tolerance (0.1 of its size) is a false vouch: printed as WRONG,
and the exit code is 1.

The reference of an example: BDF3 at 1.25 ms, if it differs from BDF3 at 2.5 ms by at most 0.02
of each input's size (five times below the tolerance; the difference, not a fraction of it
by the order, since a multistep run at a small step may be the worse of the two); else BDF2 at
the same steps; else the same at 2.5 and 5 ms; else the example has no reference and its runs
are not judged here (the quadrotor is judged against its closed form instead:
tests/test_slung_load_quadrotor.cpp). An input that is zero
to round-off (a fan the motion never needs) is sized at least 1e-9 of the largest input's peak,
as the tool floors it. Runs are compared on the instants every run has
(multiples of 10 ms). Writes OUTDIR/<example>/<discretisation>_<dt>/ and prints a markdown
table (docs/control.md, "Error estimate").
"""
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DTS = [0.01, 0.005, 0.002, 0.001]
SCHEMES = ["backward_euler", "bdf2", "bdf3"]
TOLERANCE = 0.1
REFERENCE_SHARE = 0.02
ROUND_OFF_SHARE = 1e-9
GRID = 0.01

# the feedforwards of the shipped examples (the others are models or closed-form studies)
EXAMPLES = ["acroboter_planar", "acroboter_planar_elastic", "acroboter_planar_fast",
            "acroboter_spatial_section6", "acroboter_spatial_rectangle",
            "acroboter_spatial_rectangle_fast", "cart_pole_cart_output", "cart_pole_hanging",
            "cart_pole_inverted", "mass_spring_chain", "overhead_crane", "quadrotor_slung_load",
            "tower_crane", "two_mass_nonminimum_phase", "quadrotor_figure_eight",
            "acroboter_spatial_waypoints"]


def run(binary, example, scheme, dt, out):
    """Runs `inverse`; returns (status, {input: {grid index: value}}), status None if no CSV."""
    os.makedirs(out, exist_ok=True)
    argv = [binary, "inverse", os.path.join(ROOT, "examples", example + ".yaml"),
            "--dt", repr(dt), "--discretisation", scheme, "--max-rows", "100000000", "-o", out]
    proc = subprocess.run(argv, capture_output=True, text=True)
    path = os.path.join(out, "timeseries.csv")
    if not os.path.exists(path):
        return None, {}, proc.stderr.strip().splitlines()[-1:] or [""]
    status = "failed"
    try:
        with open(os.path.join(out, "summary.json")) as f:
            status = json.load(f)["status"]
    except (OSError, KeyError, ValueError):
        pass
    inputs = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            t = float(row["t"])
            k = round(t / GRID)
            if abs(t - k * GRID) > 1e-9:
                continue
            for name, value in row.items():
                if name.startswith("u:"):
                    inputs.setdefault(name[2:], {})[k] = float(value)
    return status, inputs, [proc.stderr.strip()]


def error_scale(example):
    """run.error_scale of the example, {input: size} (the tool's own parser is not at hand)."""
    scale = {}
    with open(os.path.join(ROOT, "examples", example + ".yaml")) as f:
        for line in f:
            s = line.split("#")[0].strip()
            if s.startswith("error_scale:") and "{" in s:
                for item in s[s.index("{") + 1:s.index("}")].split(","):
                    name, value = item.split(":")
                    scale[name.strip()] = float(value)
    return scale


def worst_ratio(run_inputs, ref_inputs, size):
    """The largest |u - u_ref| / size over the common instants, and its input."""
    worst, where = 0.0, ""
    for name, ref in ref_inputs.items():
        values = run_inputs.get(name, {})
        for k, r in ref.items():
            if k in values:
                e = abs(values[k] - r) / size[name]
                if e > worst or e != e:
                    worst, where = e, name
    return worst, where


def reference(binary, example, out):
    """(inputs, sizes, label, its own worst error share) or None."""
    scale = error_scale(example)
    for h in (0.00125, 0.0025):
        for scheme in ("bdf3", "bdf2"):
            coarse = run(binary, example, scheme, 2 * h,
                         os.path.join(out, "ref", f"{scheme}_{2e3 * h:g}ms"))
            fine = run(binary, example, scheme, h, os.path.join(out, "ref", f"{scheme}_{1e3 * h:g}ms"))
            if coarse[0] is None or fine[0] is None:
                continue
            peak = {n: max(abs(v) for v in fine[1][n].values()) for n in fine[1]}
            floor = ROUND_OFF_SHARE * max(peak.values())
            size = {n: scale.get(n, max(peak[n], floor)) for n in fine[1]}
            diff, _ = worst_ratio(coarse[1], fine[1], size)
            if diff <= REFERENCE_SHARE:
                return fine[1], size, f"{scheme} {1e3 * h:g} ms", diff
    return None


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    binary, outdir = sys.argv[1], sys.argv[2]
    examples = sys.argv[3:] or EXAMPLES
    tty = sys.stderr.isatty()
    wrong = []
    print("| example | scheme | " + " | ".join(f"{dt * 1e3:g} ms" for dt in DTS) + " |")
    print("|---|---|" + "---|" * len(DTS))
    notes = []
    for example in examples:
        out = os.path.join(outdir, example)
        if tty:
            print(f"\r{example}: reference      ", end="", file=sys.stderr, flush=True)
        ref = reference(binary, example, out)
        if ref is None:
            notes.append(f"{example}: no reference within {REFERENCE_SHARE} of its inputs' sizes")
            continue
        ref_inputs, size, label, own = ref
        notes.append(f"{example}: reference {label}, off the next coarser by {own:.2g} of the sizes")
        for scheme in SCHEMES:
            cells = []
            for dt in DTS:
                if tty:
                    print(f"\r{example}: {scheme} {dt * 1e3:g} ms      ", end="", file=sys.stderr,
                          flush=True)
                status, inputs, _ = run(binary, example, scheme, dt,
                                        os.path.join(out, f"{scheme}_{dt * 1e3:g}ms"))
                if status is None:
                    cells.append("no run")
                    continue
                ratio, name = worst_ratio(inputs, ref_inputs, size)
                cell = f"{status} {ratio:.2g} {name}"
                if status == "ok" and not ratio <= TOLERANCE:
                    cell = "**WRONG** " + cell
                    wrong.append(f"{example} {scheme} {dt} s: {name} off by {ratio:.3g} of its size")
                cells.append(cell)
            print(f"| {example} | {scheme} | " + " | ".join(cells) + " |", flush=True)
    if tty:
        print("\r" + " " * 60 + "\r", end="", file=sys.stderr)
    print()
    for n in notes:
        print(f"- {n}")
    for w in wrong:
        print(f"WRONG: {w}")
    print(f"{len(wrong)} runs vouched for with an input off by more than {TOLERANCE} of its size")
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
