#!/usr/bin/env python3
"""A Monte-Carlo robustness study of the Section 6 closed loop on a Dask cluster: the draws of
the scenario's `sweep:` section (plant masses and cable geometry off the controller's model,
measurement noise, a random one-sample input delay), one closed-loop run each, in chunks spread
over the cluster's workers.

Here, on a LocalCluster of 1 and then 2 worker processes (one thread each), measuring the runs
per second:

    PYTHONPATH=build/dev/python /usr/bin/python3 examples/python/dask_sweep.py --runs 200

On a cluster of several machines, start `dask-scheduler` on one and `dask-worker tcp://HOST:8786`
on each (each needs the underact package importable, e.g. after `cmake --install`), then give
the one address:

    /usr/bin/python3 examples/python/dask_sweep.py --scheduler tcp://HOST:8786

Nothing else changes: the scenario travels as text (it is self-contained), so the workers need
no copy of the file. Writes OUT/summary.json (default out/dask_sweep): success rate, quantiles of
the output error peaks and input peaks, and runs per second for each cluster size.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

import underact

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "acroboter_planar.yaml")


def run_chunk(text, source, draws):
    """One task: the scenario read once, then its draws run one after the other."""
    import underact as u  # on the worker

    scenario = u.load_scenario_text(text, source)
    return [u.sweep_run(scenario, d["factors"], d["noise_seed"], d["delay"]) for d in draws]


def chunks(seq, size):
    return [seq[i:i + size] for i in range(0, len(seq), size)]


def sweep_on(client, text, source, draws, chunk=10):
    """Runs every draw on the cluster behind `client`; returns the runs in the draws' order and
    the wall time from submission to the last result, s."""
    start = time.perf_counter()
    futures = [client.submit(run_chunk, text, source, c, pure=False) for c in chunks(draws, chunk)]
    runs = [r for part in client.gather(futures) for r in part]
    return runs, time.perf_counter() - start


def statistics(runs):
    ok = [r for r in runs if r["ok"]]
    out = {"runs": len(runs), "succeeded": len(ok), "success_rate": len(ok) / len(runs)}
    if ok:
        for key in ("output_error_peak", "input_peak"):
            out[key] = {
                name: {"median": float(np.median(v)), "p95": float(np.percentile(v, 95)),
                       "max": float(np.max(v))}
                for name in ok[0][key]
                for v in [[r[key][name] for r in ok]]
            }
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=200, help="draws of the sweep (default 200)")
    ap.add_argument("--chunk", type=int, default=10, help="draws per Dask task (default 10)")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2],
                    help="LocalCluster sizes to measure (default 1 2)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:8786); "
                    "without it, LocalClusters of --workers processes")
    ap.add_argument("-o", "--output", default="out/dask_sweep")
    a = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    text = open(SCENARIO).read()
    scenario = underact.load_scenario_text(text, SCENARIO)
    draws = underact.sweep_samples(scenario, a.runs)
    summary = {"scenario": scenario.name, "runs": a.runs, "chunk": a.chunk, "clusters": []}
    results = None

    # the same draws in this process, no Dask: the baseline and the check of the results
    start = time.perf_counter()
    serial = run_chunk(text, SCENARIO, draws)
    serial_s = time.perf_counter() - start
    summary["serial_runs_per_s"] = a.runs / serial_s
    print(f"{a.runs} runs in this process, no Dask: {serial_s:.2f} s, "
          f"{a.runs / serial_s:.1f} runs/s", flush=True)

    def measure(client, label, workers):
        nonlocal results
        run_chunk_warm = client.submit(run_chunk, text, SCENARIO, draws[:1], pure=False)
        client.gather(run_chunk_warm)  # workers import underact before the clock starts
        runs, secs = sweep_on(client, text, SCENARIO, draws, a.chunk)
        same = all(r == s for r, s in zip(runs, serial))
        print(f"{label}: {a.runs} runs in {secs:.2f} s, {a.runs / secs:.1f} runs/s"
              f"{'' if same else '  (RESULTS DIFFER from the serial runs)'}", flush=True)
        summary["clusters"].append({"cluster": label, "workers": workers, "seconds": secs,
                                    "runs_per_s": a.runs / secs, "same_as_serial": same})
        results = runs
        return same

    all_same = True
    if a.scheduler:
        with Client(a.scheduler) as client:
            n = len(client.scheduler_info()["workers"])
            all_same &= measure(client, f"cluster at {a.scheduler}", n)
    else:
        for w in a.workers:
            with LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                all_same &= measure(client, f"LocalCluster, {w} worker(s)", w)

    summary["statistics"] = statistics(results)
    st = summary["statistics"]
    print(f"success rate {100 * st['success_rate']:.0f} %; x error peak median "
          f"{1e3 * st['output_error_peak']['x']['median']:.2f} mm, 95 % "
          f"{1e3 * st['output_error_peak']['x']['p95']:.2f} mm")
    os.makedirs(a.output, exist_ok=True)
    path = os.path.join(a.output, "summary.json")
    with open(path, "w") as f:
        json.dump(summary, f, indent=2)
    print(f"wrote {path}")
    return 0 if all_same else 1


if __name__ == "__main__":
    sys.exit(main())
