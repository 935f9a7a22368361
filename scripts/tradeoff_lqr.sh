#!/usr/bin/env bash
# Usage: scripts/tradeoff_lqr.sh [SCENARIO] [OUTDIR]
# The LQR design's trade-off (docs/control.md, "LQR on the sampled plant"): the scenario's own
# design (its design.lqr weights), then one design per input weight W_u (UNDERACT_INPUT_WEIGHTS, default "1 10 100 1000 10000 100000", 1/N^2 for
# every input) under the spectral radius bound UNDERACT_RADIUS (default 0.99). Writes
# OUTDIR/w<W_u>.yaml, .json, .txt and plots the slowest decay rate against the noise gain
# (OUTDIR/tradeoff.png). A few seconds per design.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-examples/acroboter_planar.yaml}
out=${2:-out/tradeoff_lqr}
bin=${UNDERACT_BIN:-build/release/underact}
weights=${UNDERACT_INPUT_WEIGHTS:-"1 10 100 1000 10000 100000"}
radius=${UNDERACT_RADIUS:-0.99}
mkdir -p "$out"
# the scenario's own design: section first, then every input weighted alike
"$bin" design-gains "$scenario" --method lqr --spectral-radius "$radius" -o "$out/scenario.yaml" \
  >"$out/scenario.txt" || true
grep -E "spectral radius at rest|with noise: peak \|F_L|error\| of x" "$out/scenario.txt" || true
names=(scenario)
for w in $weights; do
  echo "W_u = $w, spectral radius bound $radius"
  # exit 1 (a noisy run failed) still writes the design and its figures
  "$bin" design-gains "$scenario" --method lqr --input-weight "$w" --spectral-radius "$radius" \
    -o "$out/w$w.yaml" >"$out/w$w.txt" || true
  grep -E "spectral radius at rest|with noise: peak \|F_L|error\| of x" "$out/w$w.txt" || true
  names+=("w$w")
done
/usr/bin/python3 scripts/plot_tradeoff.py "$out" "${names[@]}"
echo "wrote $out/tradeoff.png"
