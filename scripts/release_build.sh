#!/usr/bin/env bash
# The release build the README's run scripts share: installs what is missing, then configures and
# builds the release preset (build/release/underact).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset release
cmake --build --preset release
