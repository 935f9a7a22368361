#!/usr/bin/env bash
# Builds the benchmarks (release, UNDERACT_BUILD_BENCHMARKS=ON), runs them all in one process
# (extra arguments go to Google Benchmark, e.g. --benchmark_filter=Controller), prints the
# tables with the ratios side by side, and plots the scaling study to docs/scaling.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DUNDERACT_BUILD_BENCHMARKS=ON \
  -DUNDERACT_BUILD_TESTS=OFF >/dev/null
cmake --build build/bench -j2 --target underact_bench
mkdir -p out
build/bench/bench/underact_bench --benchmark_out=out/bench.json --benchmark_out_format=json "$@"
/usr/bin/python3 scripts/bench_table.py out/bench.json | tee out/bench_table.md
if grep -q BM_Scaling out/bench.json; then
  /usr/bin/python3 scripts/plot_scaling.py out/bench.json docs/scaling.png
fi
