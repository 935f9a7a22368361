#!/usr/bin/env bash
# Installs the Debian packages underact needs, only those that are missing.
set -euo pipefail
pkgs=(cmake g++ make ccache libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libbenchmark-dev python3-matplotlib python3-numpy
      python3-dev pybind11-dev python3-pytest python3-pandas python3-distributed
      clang-14 libclang-rt-14-dev libfuzzer-14-dev libmujoco-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
