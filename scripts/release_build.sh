#!/usr/bin/env bash
# The release build the README's run scripts share: installs what is missing, then configures and
# builds the release preset (build/release/underact).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# ccache keys on paths relative to the tree (as in scripts/test.sh): a clone elsewhere reuses what
# this tree compiled
export CCACHE_BASEDIR="$(pwd)" CCACHE_NOHASHDIR=1
# The default, sanitizer, fuzz and release builds together take about 4.5 GB of cache, which
# ccache's default limit of 5 GB evicts from (a clean clone then compiled half its files again).
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-12G}"
cmake --preset release
cmake --build --preset release
