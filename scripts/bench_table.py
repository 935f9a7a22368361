#!/usr/bin/env python3
"""Prints the benchmark JSON of scripts/bench.sh as a Markdown table, per-step figures in
microseconds, whole runs in milliseconds, with the finite-difference / analytic ratio."""
import json
import sys

b = json.load(open(sys.argv[1]))
rows = {x["name"]: x for x in b["benchmarks"]}
print(f"host: {b['context'].get('host_name', '?')}, {b['context'].get('num_cpus', '?')} cpus, "
      f"{b['context'].get('date', '')}")
print()
print("| benchmark | median per step [us] | p99 [us] | worst [us] | per pass / run [ms] |")
print("|---|---|---|---|---|")
for name, x in rows.items():
    ms = x["real_time"] if x.get("time_unit") == "ms" else x["real_time"] / 1e6
    if "median_us" in x:
        print(f"| {name} | {x['median_us']:.2f} | {x['p99_us']:.2f} | {x['worst_us']:.1f} | {ms:.2f} |")
    else:
        print(f"| {name} | | | | {ms:.2f} |")
a, f = rows.get("BM_ControllerStepAnalytic"), rows.get("BM_ControllerStepFiniteDifference")
if a and f:
    print()
    print(f"finite-difference / analytic Jacobian, median step: {f['median_us'] / a['median_us']:.2f}x")
