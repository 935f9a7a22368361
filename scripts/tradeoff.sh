#!/usr/bin/env bash
# Usage: scripts/tradeoff.sh [SCENARIO] [OUTDIR]
# The gain design's trade-off (docs/control.md, "Gain design"): a design per bound on the
# spectral radius at rest (UNDERACT_RADII, default "0.999 0.997 0.995 0.993 0.99", i.e. a
# rising weight on the decay rate) with the noise weight UNDERACT_NOISE_WEIGHT (default 1), each
# starting from the one before (a continuation: the cost has several local minima). Writes
# OUTDIR/r<bound>.yaml, .json, .txt and plots the slowest decay rate against the noise gain
# (OUTDIR/tradeoff.png). About 2 to 5 minutes per design on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-examples/acroboter_planar.yaml}
out=${2:-out/tradeoff}
bin=${UNDERACT_BIN:-build/release/underact}
radii=${UNDERACT_RADII:-"0.999 0.997 0.995 0.993 0.99"}
weight=${UNDERACT_NOISE_WEIGHT:-1}
mkdir -p "$out"
start=()
names=()
for r in $radii; do
  echo "spectral radius bound $r, noise weight $weight"
  "$bin" design-gains "$scenario" --noise-weight "$weight" --spectral-radius "$r" "${start[@]}" \
    -o "$out/r$r.yaml" >"$out/r$r.txt"
  grep -E "spectral radius at rest|with noise: peak \|F_L|in [0-9.]+ s on" "$out/r$r.txt" || true
  start=(--start "$out/r$r.yaml")
  names+=("r$r")
done
/usr/bin/python3 scripts/plot_tradeoff.py "$out" "${names[@]}"
echo "wrote $out/tradeoff.png"
