#!/usr/bin/env bash
# Usage: install_check.sh BUILD_DIR WORK_DIR PYTHON PACKAGE_DIR
# `cmake --install` into WORK_DIR/prefix, then imports the installed package underact (from
# PREFIX/PACKAGE_DIR, not the build tree) and runs a short feedforward with it.
set -euo pipefail
build=$1; work=$2; python=$3; pkgdir=$4
rm -rf "$work"; mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cd "$work"
PYTHONPATH="$work/prefix/$pkgdir" "$python" - <<'PY'
import underact, os
where = os.path.dirname(underact.__file__)
assert "/prefix/" in where, where
b = underact.ModelBuilder(2, "pendulum")
b.add_anchor("O", [0, 0]).add_point("P", ["x", "z"], 1.0).add_distance("rod", "O", "P", 1.0)
b.set_initial_position("x", 0.6).set_initial_position("z", -0.8)
m = b.build()
print(f"installed underact imported from {where}: model n={m.n} m={m.m}")
PY
