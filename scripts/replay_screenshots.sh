#!/usr/bin/env bash
# The replay pages' pictures in docs/ and their figures (docs/replay.md): runs the Section 6
# planar ACROBOTER, the spatial rectangle, the quadrotor with a slung load and the spatial
# Section 6 run (12 s) into out/replay/, opens each page in headless Chromium (the browser test,
# web/test/view_test.mjs) and writes docs/replay_*.png and, for each, its size, load time and
# frames per second. Needs a release build (scripts/release_build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/underact
out=out/replay
mkdir -p "$out"
export UNDERACT_NO_PLOTS=1
run() {  # NAME SCENARIO BODIES LINES [SCREENSHOT]
  "$bin" simulate "examples/$2" -o "$out/$1" >/dev/null
  local shot=()
  [ -n "${5:-}" ] && shot=(--page-screenshot "$5")
  node web/test/view_test.mjs "$out/$1" --bodies "$3" --lines "$4" --size 1100x640 "${shot[@]}" |
    /usr/bin/python3 -c '
import json, os, sys
r = json.load(sys.stdin)
print("%-10s %6.0f KiB  load %5d ms (in the page %5d ms)  %4.1f frames/s  %d positions checked, worst %.1e m" % (
    sys.argv[1], os.path.getsize(r["page"]) / 1024, r["load_ms"], r["startup_ms"], r["fps"],
    r["scrub"]["positions_checked"], r["scrub"]["worst_difference_m"]))' "$1"
}
run planar acroboter_planar.yaml SU F1,F2,F3 docs/replay_planar.png
run rectangle acroboter_spatial_rectangle.yaml SU T0,T1,T2,T3 docs/replay_rectangle.png
run quadrotor quadrotor_slung_load.yaml Q link docs/replay_quadrotor.png
run section6 acroboter_spatial_section6.yaml SU T0,T1,T2,T3
