#!/usr/bin/env bash
# The README's main command: installs what is missing, builds the release preset and runs the
# Section 6 ACROBOTER scenario end to end (closed-loop computed-torque control, default gains),
# writing timeseries.csv, summary.json, the Fig. 5 plots and the replay page view.html to
# out/acroboter_planar/, and the
# stability analysis of the sampled closed loop.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/release_build.sh
bin=build/release/underact
scenario=examples/acroboter_planar.yaml
out=out/acroboter_planar
"$bin" check "$scenario"
"$bin" simulate "$scenario" -o "$out"
"$bin" stability "$scenario" -o "$out"
echo
echo "summary ($out/summary.json):"
cat "$out/summary.json"
echo "results in $out/: timeseries.csv, summary.json, fig5.png, view.html (open it in a browser), stability.json"
