#!/usr/bin/env bash
# Usage: scripts/accuracy.sh [BUILD_DIR]
# The convergence study of the discretisations (docs/control.md, "Discretisation"): builds
# underact_accuracy (release, in BUILD_DIR, default build/release), runs it on the shipped
# examples, writes out/accuracy/accuracy.csv and the markdown tables, and plots
# docs/accuracy.png (log-log error against step). About a second of computing.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DUNDERACT_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target underact_accuracy
mkdir -p out/accuracy
"$build/underact_accuracy" examples >out/accuracy/accuracy.csv
/usr/bin/python3 scripts/plot_accuracy.py out/accuracy/accuracy.csv docs/accuracy.png \
  | tee out/accuracy/accuracy_tables.md
