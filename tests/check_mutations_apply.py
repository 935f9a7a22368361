#!/usr/bin/env python3
"""Every patch of tests/mutations/ applies to the present sources. scripts/mutate.sh counts a
patch that does not as a mutant not caught, so a change that moves the lines a mutation edits
would otherwise lose that check silently until the next mutation run.

Usage: check_mutations_apply.py SOURCE_DIR (exit 0: all apply; 1: some do not; 77: neither git
nor patch is installed)."""
import glob
import os
import shutil
import subprocess
import sys

root = sys.argv[1]
if shutil.which("git"):
    command = ["git", "apply", "--check"]
elif shutil.which("patch"):
    command = ["patch", "-p1", "--dry-run", "-s", "-i"]
else:
    print("neither git nor patch is installed")
    sys.exit(77)
patches = sorted(glob.glob(os.path.join(root, "tests", "mutations", "*.patch")))
# git apply in a subdirectory of another repository ignores the paths outside it (and would pass
# for nothing, as in scripts/mutate.sh's copy under build/): no repository above the tree
env = dict(os.environ, GIT_CEILING_DIRECTORIES=os.path.dirname(os.path.abspath(root)))
stale = []
for p in patches:
    r = subprocess.run(command + [p], cwd=root, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        stale.append(os.path.basename(p))
        print(f"{os.path.basename(p)} does not apply: {(r.stderr or r.stdout).strip()}")
print(f"{len(patches)} mutation patches, {len(stale)} do not apply")
sys.exit(1 if stale or not patches else 0)
