#!/usr/bin/env bash
# The spatial ACROBOTER (README "5d"): installs what is missing, builds the release
# preset, checks the model, prints its static tensions and open-loop modes, runs Section 6 in
# space in closed loop (gains designed from the model when the scenario is read) and its
# feedforward alone, and draws the 3-D paths, the inputs and errors, and an animation:
# out/spatial/section6/ and out/spatial/rectangle/ (the fans set, Section 7 in space), each
# with timeseries.csv, summary.json, paths.png, timeseries.png, robot.gif.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/release_build.sh
bin=build/release/underact
out=out/spatial
mkdir -p "$out"
"$bin" check examples/acroboter_spatial.yaml
"$bin" equilibrium examples/acroboter_spatial.yaml | tee "$out/equilibrium.txt"
"$bin" stability examples/acroboter_spatial_section6.yaml -o "$out/section6"
"$bin" simulate examples/acroboter_spatial_section6.yaml -o "$out/section6"
"$bin" inverse examples/acroboter_spatial_section6.yaml -o "$out/section6_feedforward"
"$bin" simulate examples/acroboter_spatial_rectangle.yaml -o "$out/rectangle"
/usr/bin/python3 scripts/plot_spatial.py "$out/section6"
/usr/bin/python3 scripts/plot_spatial.py "$out/rectangle"
echo
echo "summary ($out/section6/summary.json):"
cat "$out/section6/summary.json"
