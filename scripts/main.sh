#!/usr/bin/env bash
# The README's main command: installs what is missing, builds the release preset and runs the
# planar ACROBOTER job, writing CSV, summary and plots to out/acroboter_planar/.
#
# For now (foundation milestone) the job is the open-loop plant: the static-equilibrium inputs
# of H0 held constant, the swinging unit started 1 cm off in x as in SPEC section 3. It shows
# why the computed-torque controller is needed: the tilt of the swinging unit is unstable.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset release
cmake --build --preset release
bin=build/release/underact
model=examples/acroboter_planar.yaml
out=out/acroboter_planar
mkdir -p "$out"
"$bin" check "$model"
"$bin" equilibrium "$model" -o "$out/equilibrium_inputs.csv" --t-end 2 --dt 0.01
"$bin" simulate-open "$model" --inputs "$out/equilibrium_inputs.csv" -o "$out" \
  --perturb x3=0.01 --perturb x4=0.01
/usr/bin/python3 scripts/plot_timeseries.py "$out/timeseries.csv" \
  --title "ACROBOTER planar, open loop: equilibrium tensions held, SU 1 cm off in x"
echo "results in $out/: timeseries.csv, summary.json, *.png"
