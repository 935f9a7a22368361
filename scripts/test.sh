#!/usr/bin/env bash
# The README's test command: installs what is missing, then
#  1. the plain CMake build with default options (Release, the tests, the CLI and the Python
#     module, as a new user gets from `cmake -S . -B build`; only the browser tests required)
#     and its whole test suite: the GoogleTest suites, the allocation fence (malloc counter),
#     the CLI and hostile-input checks, pytest on the Python module, the replay pages in
#     headless Chromium (label browser), the install and add_subdirectory consumers;
#  2. the asan preset (AddressSanitizer + UBSan, Eigen's allocation assertion on) and the suite
#     again (all but the install test, the long scenarios labelled slow, and Python);
#  3. the libFuzzer targets, 60 s each (scripts/fuzz.sh; UNDERACT_FUZZ_SECONDS=0 skips them).
# The dev preset (RelWithDebInfo, Eigen's allocation hooks) is for working on the code.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# ccache (CMakeLists.txt) keys on paths relative to the tree and ignores the directory the
# compiler runs in, so that a clone elsewhere reuses what this tree compiled.
export CCACHE_BASEDIR="$(pwd)" CCACHE_NOHASHDIR=1
# The default, sanitizer, fuzz and release builds together take about 4.5 GB of cache, which
# ccache's default limit of 5 GB evicts from (a clean clone then compiled half its files again).
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-12G}"
cmake -S . -B build/default -DUNDERACT_REQUIRE_BROWSER_TESTS=ON
cmake --build build/default -j2
ctest --test-dir build/default -j2 --output-on-failure
if [ "${UNDERACT_SKIP_ASAN:-0}" != "1" ]; then
  cmake --preset asan
  cmake --build --preset asan
  ctest --preset asan -E install -LE slow
fi
seconds=${UNDERACT_FUZZ_SECONDS:-60}
if [ "$seconds" != "0" ]; then
  bash scripts/fuzz.sh "$seconds" 2
fi
