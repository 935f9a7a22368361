#!/usr/bin/env bash
# Usage: scripts/tradeoff.sh [SCENARIO] [OUTDIR]
# The gain design's trade-off (docs/control.md, "Gain design"): designs gains for a range of
# noise weights w_n (UNDERACT_WEIGHTS, default "0 1 3 10 30") under a loose bound on the radius
# (UNDERACT_RADIUS, default 0.999), writes OUTDIR/w<w>.yaml and .json, and plots the slowest
# decay rate against the noise gain (OUTDIR/tradeoff.png). About 5 minutes per weight on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-examples/acroboter_planar.yaml}
out=${2:-out/tradeoff}
bin=${UNDERACT_BIN:-build/release/underact}
weights=${UNDERACT_WEIGHTS:-"0 1 3 10 30"}
radius=${UNDERACT_RADIUS:-0.999}
mkdir -p "$out"
for w in $weights; do
  echo "noise weight $w"
  "$bin" design-gains "$scenario" --noise-weight "$w" --spectral-radius "$radius" \
    -o "$out/w$w.yaml" >"$out/w$w.txt"
  grep -E "spectral radius at rest|with noise: peak \|F_L" "$out/w$w.txt" || true
done
/usr/bin/python3 scripts/plot_tradeoff.py "$out" $weights
echo "wrote $out/tradeoff.png"
