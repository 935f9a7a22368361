#!/usr/bin/env bash
# Usage: scripts/mutate.sh [PATTERN...]
# The mutation check (docs/testing.md): applies each patch of tests/mutations/ (those whose name
# contains one of the PATTERNs; all without one) one at a time to a scratch copy of the tree in build/mutate/src, rebuilds it
# incrementally, runs the whole test suite (all of CTest but the install test and the check that
# the patches apply, which a patch applied to the copy fails by construction), and prints
# "caught" with the first tests that failed, or NOT CAUGHT. A mutation that no longer applies or
# does not compile is reported as such. Exits 1 if any mutation was not caught.
# Run by hand: about two hours on 2 cores (a baseline build and suite of some 10 minutes, then
# about a minute and a half per mutation). Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/.."
patterns=("$@")
root=$(pwd)
work=$root/build/mutate
src=$work/src
build=$work/build
log=$work/log
mkdir -p "$work" "$log"

# The scratch copy: the tracked and untracked (not ignored) files of this tree. Only files that
# differ are copied, with a new time stamp, so that the kept build rebuilds exactly those (a
# copy that kept the original's older time would hide a mutant left by an interrupted run).
mkdir -p "$src"
git ls-files -co --exclude-standard -z | while IFS= read -r -d '' f; do
  if [ -f "$f" ] && ! cmp -s "$f" "$src/$f"; then
    mkdir -p "$src/$(dirname "$f")"
    cp "$f" "$src/$f"
  fi
done
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUNDERACT_BUILD_TESTS=ON \
  -DUNDERACT_EIGEN_MALLOC_CHECK=ON >"$log/configure.txt"
run_suite() {  # $1: log file, [$2: more ctest arguments]; prints the names of failed tests
  ctest --test-dir "$build" -j2 -E '^(install|mutations)\.' --timeout 300 ${2:-} >"$1" 2>&1 || true
  grep -E '^\s+[0-9]+ - ' "$1" | sed -E 's/^\s+[0-9]+ - ([^ ]+).*/\1/' || true
}
# A mutant is first run against the suite without the input-checking tests (labels hostile and
# bad_input, which take most of the time and test the readers, not the mathematics), and against
# the whole suite only if that catches nothing: the verdict is the whole suite's either way.
run_mutant() {  # $1: log file stem
  local failed
  failed=$(run_suite "$1.tests.txt" "-LE hostile|bad_input")
  [ -n "$failed" ] || failed=$(run_suite "$1.tests_all.txt")
  echo "$failed"
}
echo "baseline: building and testing the unmutated copy"
if ! cmake --build "$build" -j2 >"$log/baseline_build.txt" 2>&1; then
  # A run killed mid-build can leave a truncated archive behind; a clean rebuild is the cure.
  echo "the unmutated copy does not build; see $log/baseline_build.txt" \
    "(after an interrupted run, delete $build and try again)" >&2
  tail -5 "$log/baseline_build.txt" >&2
  exit 2
fi
failed=$(run_suite "$log/baseline_tests.txt")
if [ -n "$failed" ]; then
  echo "the unmutated tree fails its own tests: $failed" >&2
  exit 2
fi

results=()
not_caught=0
start_all=$(date +%s)
for p in tests/mutations/*.patch; do
  name=$(basename "$p" .patch)
  if ((${#patterns[@]} > 0)); then
    wanted=0
    for pat in "${patterns[@]}"; do [[ "$name" == *"$pat"* ]] && wanted=1; done
    ((wanted)) || continue
  fi
  what=$(head -1 "$p" | sed 's/^# //')
  t0=$(date +%s)
  if ! patch -p1 -d "$src" --dry-run -s <"$p" >/dev/null 2>&1; then
    results+=("| $name | $what | DOES NOT APPLY | | |")
    not_caught=$((not_caught + 1))
    continue
  fi
  patch -p1 -d "$src" -s <"$p"
  if ! cmake --build "$build" -j2 >"$log/$name.build.txt" 2>&1; then
    result="DOES NOT COMPILE"
    by=""
    not_caught=$((not_caught + 1))
  else
    failed=$(run_mutant "$log/$name")
    if [ -n "$failed" ]; then
      result="caught"
      n=$(echo "$failed" | wc -l)
      by=$(echo "$failed" | head -3 | paste -sd ' ' -)
      if [ "$n" -gt 3 ]; then by="$by (+$((n - 3)) more)"; fi
    else
      result="NOT CAUGHT"
      by=""
      not_caught=$((not_caught + 1))
    fi
  fi
  patch -p1 -R -d "$src" -s <"$p"
  secs=$(($(date +%s) - t0))
  results+=("| $name | $what | $result | $by | $secs |")
  echo "$name: $result ${by:+by $by} (${secs} s)"
done
# leave the copy built unmutated, so that the next run starts incrementally
cmake --build "$build" -j2 >"$log/final_build.txt" 2>&1 || true

echo
echo "| mutation | what | result | caught by (first tests) | s |"
echo "|---|---|---|---|---|"
printf '%s\n' "${results[@]}"
echo
echo "${#results[@]} mutations, $((${#results[@]} - not_caught)) caught, $not_caught not; $(($(date +%s) - start_all)) s"
[ "$not_caught" -eq 0 ]
