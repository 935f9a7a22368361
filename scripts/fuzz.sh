#!/usr/bin/env bash
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [JOBS]
# Builds the libFuzzer targets (fuzz preset: clang-14, ASan + UBSan), seeds a corpus for each
# from examples/ and tests/data/, and runs each target for SECONDS_PER_TARGET (default 60),
# JOBS at a time (default 2). Prints executions, coverage and corpus size per target and exits
# non-zero if any target found a crash, a leak, undefined behaviour or a timeout (the inputs
# that did are kept in build/fuzz/run/findings/). docs/reliability.md explains the campaign.
# UNDERACT_FUZZ_BIN=DIR runs fuzz targets already built there (no build), and
# UNDERACT_FUZZ_WORK=DIR keeps the corpora and logs there (default build/fuzz/run): a long
# campaign can run from a copy while the tree is rebuilt.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=${2:-2}
if [ -z "${UNDERACT_FUZZ_BIN:-}" ]; then
  bash scripts/install_deps.sh
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
fi
bin=${UNDERACT_FUZZ_BIN:-build/fuzz/fuzz}
work=${UNDERACT_FUZZ_WORK:-build/fuzz/run}
findings=$work/findings
mkdir -p "$work" "$findings"
targets=(model scenario expression csv arrays mujoco_files)

# seed corpora (regenerated each run; the corpora the fuzzers grow are kept between runs)
seed() { mkdir -p "$work/seed_$1" "$work/corpus_$1"; }
for t in "${targets[@]}"; do rm -rf "$work/seed_$t"; seed "$t"; done
yamls=(examples/*.yaml tests/data/*.yaml tests/data/bad/*.yaml)
for f in "${yamls[@]}"; do
  b=$(basename "$f" .yaml)
  cp "$f" "$work/seed_model/$b.yaml"
  { printf '\000'; cat "$f"; } > "$work/seed_scenario/c_$b"
  { printf '\001'; cat "$f"; } > "$work/seed_scenario/f_$b"
  { printf '\002'; cat "$f"; } > "$work/seed_scenario/e_$b"
done
i=0
for e in "m*L^2/12" "-L/2" "sqrt(2)*pi - 3e-2" "(m + L)^-2" "2^3^2"; do
  printf '\000%s' "$e" > "$work/seed_expression/n$i"; i=$((i + 1))
done
for e in "(x + z)/2" "P.z - 2*x" "-(x - 3*(z + 1))/4" "x*2 - P.x/0.5"; do
  printf '\001%s' "$e" > "$work/seed_expression/l$i"; i=$((i + 1))
done
for f in tests/data/*.csv tests/data/bad/*.csv; do cp "$f" "$work/seed_csv/"; done
# MuJoCo files: the shipped XML, and one that includes a part and names an asset in a meshdir
for f in examples/mujoco/*.xml; do cp "$f" "$work/seed_mujoco_files/"; done
printf '%s\n--part--\n%s' \
  '<mujoco><compiler meshdir="m"/><include file="part.xml"/><asset><mesh name="a" file="a.stl"/></asset></mujoco>' \
  '<mujocoinclude><worldbody><body name="b"><site name="s"/></body></worldbody></mujocoinclude>' \
  > "$work/seed_mujoco_files/included"
# arrays: scenario byte, call byte, then lengths and numbers (fuzz/fuzz_arrays.cpp); one seed per
# call and scenario, every array at its length and near the initial state
for sc in 0 1; do
  for c in 0 1 2 3 4 5 6; do
    { printf "\\$(printf %03o $sc)\\$(printf %03o $c)"; head -c 256 /dev/zero | tr '\000' '\100'; } \
      > "$work/seed_arrays/s${sc}c${c}"
  done
done

run() {
  local t=$1
  local log="$work/$t.log"
  local dict=()
  [ "$t" = model ] || [ "$t" = scenario ] && dict=(-dict=fuzz/yaml.dict)
  set +e
  "$bin/fuzz_$t" "$work/corpus_$t" "$work/seed_$t" "${dict[@]}" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
    -artifact_prefix="$findings/${t}-" </dev/null >"$log" 2>&1
  echo $? > "$work/$t.rc"
  set -e
}
pids=()
for t in "${targets[@]}"; do
  run "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait

status=0
printf '\n| target | seconds | executions | exec/s | coverage (edges) | features | corpus | result |\n'
printf '|---|---|---|---|---|---|---|---|\n'
for t in "${targets[@]}"; do
  log="$work/$t.log"
  rc=$(cat "$work/$t.rc")
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  eps=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo "?")
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo "?")
  corp=$(echo "$last" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*' || echo "?")
  result="ok"
  if [ "$rc" != 0 ]; then
    result="FINDING (exit $rc, see $log)"
    status=1
  fi
  printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$t" "$seconds" "$runs" "$eps" "$cov" "$ft" \
    "$corp" "$result"
done
if [ $status -ne 0 ]; then
  for t in "${targets[@]}"; do
    [ "$(cat "$work/$t.rc")" = 0 ] || { echo "---- $t"; grep -E "ERROR|SUMMARY|Test unit|artifact" "$work/$t.log" | head -20; }
  done
fi
exit $status
