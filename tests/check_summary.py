#!/usr/bin/env python3
"""Usage: check_summary.py SUMMARY.json 'EXPR' ['EXPR' ...]
Each EXPR is a Python comparison over the summary object `s` (e.g.
"s['c4']['single_climber_acceleration_jump_max'] < 1e-9"); exits 1 naming the first one false."""
import json
import sys

s = json.load(open(sys.argv[1]))
for expr in sys.argv[2:]:
    ok = eval(expr, {"s": s})  # expressions come from the project's own CMake test list
    print(("PASS " if ok else "FAIL ") + expr)
    if not ok:
        sys.exit(1)
