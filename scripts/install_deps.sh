#!/usr/bin/env bash
# Installs what underact needs, only what is missing: the Debian packages, then the Node.js
# packages of the replay page (web/package-lock.json: three.js, uPlot, esbuild, puppeteer-core)
# into web/node_modules, from the npm registry.
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs=(cmake g++ make ccache libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libbenchmark-dev python3-matplotlib python3-numpy
      python3-dev pybind11-dev python3-pytest python3-pandas python3-distributed
      clang-14 libclang-rt-14-dev libfuzzer-14-dev libmujoco-dev chromium)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm: any installed (Debian's nodejs and npm, or a vendor's nodejs with npm inside)
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# The replay page's packages, exactly as locked; again only when the lock file changed. No
# install scripts run (esbuild's binary comes in its platform package).
stamp=web/node_modules/.underact-lock
if ! cmp -s web/package-lock.json "$stamp" 2>/dev/null; then
  echo "installing the replay page's Node.js packages (web/package-lock.json)"
  (cd web && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
  cp web/package-lock.json "$stamp"
fi
