#!/usr/bin/env python3
"""examples/cpp/section6.cpp (the Section 6 run built in C++ without YAML) against the CLI's
run of examples/acroboter_planar.yaml: every figure the example prints must equal the CLI's
summary.json. Both build the same model, task and gains, one in code and one from the file,
and step the same library loop, so they agree to the last bit (17 digits printed; 4 ulp of
slack for the decimal round trip).

Usage: check_cpp_example.py EXAMPLE CLI SCENARIO WORK_DIR
"""
import json
import math
import os
import subprocess
import sys

example, cli, scenario, work = sys.argv[1:5]
env = dict(os.environ, UNDERACT_NO_PLOTS="1")
out = subprocess.run([example], capture_output=True, text=True, check=True).stdout
subprocess.run([cli, "simulate", scenario, "-o", work], env=env, check=True,
               stdout=subprocess.DEVNULL)
s = json.load(open(os.path.join(work, "summary.json")))
figures = dict(line.split(" ", 1) for line in out.splitlines())
assert figures.pop("status") == "ok" == s["status"], out
assert int(figures.pop("steps")) == s["steps"]
bad = []
for key, text in figures.items():
    ref = s
    for part in key.split("."):
        ref = ref[part]
    if not math.isclose(float(text), ref, rel_tol=4 * sys.float_info.epsilon, abs_tol=1e-300):
        bad.append(f"{key}: example {text}, CLI {ref!r}")
if bad or len(figures) < 10:
    sys.exit("the C++ example differs from the CLI:\n  " + "\n  ".join(bad or ["too few figures"]))
print(f"the C++ example equals the CLI's summary in {len(figures) + 2} figures")
