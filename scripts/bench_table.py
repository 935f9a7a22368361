#!/usr/bin/env python3
"""Prints the benchmark JSON of scripts/bench.sh as Markdown: the controller table (per-step
median, p99, p99.9 and worst in microseconds, Newton matrices (refreshes) and iterations per
step), the ratios of
benchmarks run side by side in this one process, and the scaling table (median and worst step
against n, dense and sparse LU, with the crossover), and the cost of loading and checking a
model against its number of elements."""
import json
import sys

b = json.load(open(sys.argv[1]))
runs = [x for x in b["benchmarks"] if x.get("run_type", "iteration") == "iteration"]
for x in runs:
    if x.get("error_occurred"):
        print(f"FAILED: {x['name']}: {x.get('error_message', '')}", file=sys.stderr)
runs = [x for x in runs if not x.get("error_occurred")]
rows = {x["name"].split("/")[0]: x for x in runs
        if not x["name"].startswith(("BM_Scaling", "BM_ModelCheck"))}
ctx = b["context"]
print(f"host {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} cpus, {ctx.get('date', '')}")
print()
print("| benchmark | median per step [us] | p99 [us] | p99 of each step's median [us] "
      "| p99.9 [us] | worst [us] "
      "| Newton matrices / step (at once + spread) | iterations / step "
      "| median with a new matrix / without [us] | median with a spread piece [us] (share) "
      "| pass [ms] |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
UNIT_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def pass_ms(x):
    return x["real_time"] * UNIT_MS[x.get("time_unit", "ns")]


for name, x in rows.items():
    ms = pass_ms(x)
    if "median_us" in x:
        jac = f"{x['jacobians_per_step']:.3f}" if "jacobians_per_step" in x else ""
        if x.get("spread_matrices_per_step", 0.0) > 0.0:
            jac += f" + {x['spread_matrices_per_step']:.3f}"
        spread = (f"{x['spread_median_us']:.2f} ({x['spread_share']:.3f})"
                  if "spread_median_us" in x else "")
        it = f"{x['iterations_per_step']:.2f}" if "iterations_per_step" in x else ""
        p999 = f"{x['p999_us']:.2f}" if "p999_us" in x else ""
        structural = f"{x['step_median_p99_us']:.2f}" if "step_median_p99_us" in x else ""
        kinds = " / ".join(f"{x[k]:.2f}" if k in x else "-"
                           for k in ("refresh_median_us", "reuse_median_us"))
        kinds = kinds if "refresh_share" in x else ""
        print(f"| {name} | {x['median_us']:.2f} | {x['p99_us']:.2f} | {structural} | {p999} "
              f"| {x['worst_us']:.1f} | {jac} | {it} | {kinds} | {spread} | {ms:.2f} |")
    else:
        print(f"| {name} | | | | | | | | | | {ms:.2f} |")
print()
if "BM_SweepPlanar" in rows:
    x = rows["BM_SweepPlanar"]
    print(f"- sweep (acroboter_planar.yaml, {int(x['runs'])} closed loops of 12 s, all cores): "
          f"{x['runs_per_s']:.1f} runs/s ({pass_ms(x) / 1e3:.2f} s)")
for name, what in (("BM_SpatialLqrDesign", "10 ms"), ("BM_SpatialLqrDesign1ms", "1 ms")):
    if name in rows:
        print(f"- LQR design of the spatial ACROBOTER at {what}: {pass_ms(rows[name]):.1f} ms")


def ratio(num, den, what):
    a, c = rows.get(num), rows.get(den)
    if a and c:
        print(f"- {what}: {a['median_us'] / c['median_us']:.1f}x (median step {a['median_us']:.2f} "
              f"/ {c['median_us']:.2f} us; per pass {pass_ms(a) / pass_ms(c):.1f}x)")


print()
ratio("BM_ControllerStepFiniteDifference", "BM_ControllerStepAnalytic",
      "finite-difference baseline (full Newton) / production step (analytic (45), reused matrix)")
ratio("BM_ControllerStepFiniteDifference", "BM_ControllerStepAnalyticFullNewton",
      "same Newton strategy (full Newton): finite differences / analytic (45)")
ratio("BM_ControllerStepFiniteDifferenceReuse", "BM_ControllerStepAnalytic",
      "same Newton strategy (reused matrix): finite differences / analytic (45)")
ratio("BM_NewtonMatrixFiniteDifference", "BM_NewtonMatrixAnalytic",
      "one Newton matrix: finite differences (2N residuals) / analytic (45)")
ratio("BM_ControllerStepAnalyticFullNewton", "BM_ControllerStepAnalytic",
      "full Newton / reused matrix, both analytic")
ratio("BM_ControllerStepBdf2", "BM_ControllerStepAnalytic",
      "BDF2 / backward Euler (partitioned, production setting)")
ratio("BM_ControllerStepBdf3", "BM_ControllerStepAnalytic",
      "BDF3 / backward Euler (partitioned, production setting)")
ratio("BM_FullFormulationStepBdf2", "BM_FullFormulationStep",
      "BDF2 with the minimal extension / backward Euler (full formulation)")
ratio("BM_PlantStepMujoco", "BM_PlantStepMujocoJobLibrary",
      "plant per period, the same job (RK4, 10 x 1 ms): MuJoCo / the library's")
ratio("BM_SpatialControllerStep1ms", "BM_SpatialControllerStep",
      "spatial step at 1 ms / at 10 ms (backward Euler, the full extension, scheduled gains)")
ratio("BM_SpatialControllerStepBdf2At1ms", "BM_SpatialControllerStepBdf2",
      "spatial step at 1 ms / at 10 ms (BDF2)")
for name, what in (("BM_TowerCraneStep", "tower crane"), ("BM_SpatialControllerStep",
                   "spatial step at 10 ms"), ("BM_SpatialControllerStepBdf2At1ms",
                   "spatial step, BDF2 at 1 ms")):
    ratio(name + "Ordered", name, f"linear_solver: ordered / dense ({what})")

scal = [x for x in runs if x["name"].startswith("BM_Scaling")]
if scal:
    series = {}
    for x in scal:
        series.setdefault(x["label"], {})[int(x["K"])] = x
    labels = sorted(series)
    Ks = sorted({int(x["K"]) for x in scal})
    print()
    print("Scaling, median (worst) step [us]:")
    print()
    print("| K | n | " + " | ".join(labels) + " |")
    print("|---|---|" + "---|" * len(labels))
    for K in Ks:
        cells = []
        for lab in labels:
            x = series[lab].get(K)
            cells.append(f"{x['median_us']:.1f} ({x['worst_us']:.0f})" if x else "")
        print(f"| {K} | {7 * K} | " + " | ".join(cells) + " |")
    print()
    for mode in ("reuse", "full_newton"):
        sp = series.get(f"full_sparse/{mode}", {})
        dense = [series.get(f"partitioned_dense/{mode}", {}), series.get(f"full_dense/{mode}", {})]
        cross = next((K for K in Ks if K in sp and all(
            K in d and sp[K]["median_us"] < d[K]["median_us"] for d in dense)), None)
        where = f"K = {cross} (n = {7 * cross})" if cross else "not within K <= 32"
        print(f"- sparse LU faster than both dense variants ({mode}, median step) from {where}")

check = [x for x in runs if x["name"].startswith("BM_ModelCheck")]
if check:
    print()
    print("Loading and checking a model (the planar ACROBOTER with extra point masses):")
    print()
    print("| elements | n | load + check [ms] | per element [us] |")
    print("|---|---|---|---|")
    for x in sorted(check, key=lambda x: x["elements"]):
        ms = pass_ms(x)
        per = 1000.0 * ms / x["elements"]
        print(f"| {int(x['elements'])} | {int(x['n'])} | {ms:.2f} | {per:.1f} |")
