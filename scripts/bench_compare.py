#!/usr/bin/env python3
"""Two builds' benchmarks side by side: runs the benchmark binaries BASE and NEW alternately
(BASE, NEW, BASE, NEW, ...) ROUNDS times on the same machine in one session, so that a change of
load hits both alike, and prints for each benchmark the median over the rounds of its median
step, of its 99th percentile and of its Newton matrices per step (or of its pass time, where it
has no per-step figure) and the ratio NEW / BASE.

Usage: bench_compare.py BASE_BENCH NEW_BENCH [ROUNDS] [--benchmark_filter=REGEX]
(default: 5 rounds, every benchmark but the scaling study and the model check)."""
import json
import os
import statistics
import subprocess
import sys
import tempfile


def run(binary, flt):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    try:
        subprocess.run([binary, f"--benchmark_filter={flt}", f"--benchmark_out={out}",
                        "--benchmark_out_format=json"], check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            b = json.load(f)
    finally:
        os.unlink(out)
    figures = {}
    for x in b["benchmarks"]:
        if x.get("run_type", "iteration") != "iteration" or x.get("error_occurred"):
            continue
        name = x["name"].split("/")[0]
        if "median_us" in x:
            figures[name] = ("median step [us]", x["median_us"])
            if "p99_us" in x:
                figures[name + " p99"] = ("p99 step [us]", x["p99_us"])
            if "step_median_p99_us" in x:
                figures[name + " p99 of step medians"] = ("p99 of each step's median [us]",
                                                          x["step_median_p99_us"])
            if "jacobians_per_step" in x:
                figures[name + " matrices"] = ("Newton matrices / step", x["jacobians_per_step"])
            if "spread_matrices_per_step" in x:
                figures[name + " spread"] = ("spread refreshes / step",
                                             x["spread_matrices_per_step"])
        else:
            ms = x["real_time"] if x.get("time_unit") == "ms" else x["real_time"] / 1e6
            figures[name] = ("pass [ms]", ms)
    return figures


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    flt = next((a.split("=", 1)[1] for a in argv[1:] if a.startswith("--benchmark_filter=")),
               "^BM_(?!Scaling|ModelCheck)")
    if len(args) < 2:
        print(__doc__)
        return 2
    base, new = args[0], args[1]
    rounds = int(args[2]) if len(args) > 2 else 5
    seen = {"base": {}, "new": {}}
    for r in range(rounds):
        for tag, binary in (("base", base), ("new", new)):
            for name, (unit, v) in run(binary, flt).items():
                seen[tag].setdefault(name, (unit, []))[1].append(v)
        if sys.stderr.isatty():
            print(f"\rround {r + 1}/{rounds}", end="", file=sys.stderr, flush=True)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    print(f"{rounds} rounds, alternately; medians over the rounds\n")
    print("| benchmark | figure | base | new | new / base |")
    print("|---|---|---|---|---|")
    for name, (unit, values) in seen["base"].items():
        if name not in seen["new"]:
            continue
        b = statistics.median(values)
        n = statistics.median(seen["new"][name][1])
        ratio = f"{n / b:.3f}" if b != 0 else "-"
        print(f"| {name} | {unit} | {b:.3f} | {n:.3f} | {ratio} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
