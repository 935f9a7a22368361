#!/usr/bin/env bash
# The README's test command: installs what is missing, builds the dev preset and runs the whole
# test suite, then builds the asan preset (AddressSanitizer + UBSan) and runs the suite again
# (all but the install test and the one long scenario labelled slow), then builds the libFuzzer
# targets and runs each for 60 s (scripts/fuzz.sh; UNDERACT_FUZZ_SECONDS=0 skips them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset dev
cmake --build --preset dev
ctest --preset dev
if [ "${UNDERACT_SKIP_ASAN:-0}" != "1" ]; then
  cmake --preset asan
  cmake --build --preset asan
  ctest --preset asan -E install -LE slow
fi
seconds=${UNDERACT_FUZZ_SECONDS:-60}
if [ "$seconds" != "0" ]; then
  bash scripts/fuzz.sh "$seconds" 2
fi
