#!/usr/bin/env bash
# Builds the benchmarks (release, UNDERACT_BUILD_BENCHMARKS=ON) and runs them in one process,
# then prints a table of per-step medians and worst cases with the ratios side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DUNDERACT_BUILD_BENCHMARKS=ON \
  -DUNDERACT_BUILD_TESTS=OFF >/dev/null
cmake --build build/bench -j2 --target underact_bench
mkdir -p out
build/bench/bench/underact_bench --benchmark_out=out/bench.json --benchmark_out_format=json "$@"
/usr/bin/python3 scripts/bench_table.py out/bench.json
