#!/usr/bin/env bash
# Usage: run.sh BUILD_DIR CONSUMER_SOURCE WORK_DIR
# Installs the built project into WORK_DIR/prefix and builds and runs the consumer against it.
set -euo pipefail
build=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer"
echo "consumer built against $work/prefix and ran"
