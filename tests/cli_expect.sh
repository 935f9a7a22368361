#!/usr/bin/env bash
# Usage: cli_expect.sh [--fresh DIR] EXIT_CODE REGEX COMMAND...
# Runs COMMAND, requires its exit code to be EXIT_CODE and its combined output to match the
# extended regular expression REGEX (newlines folded to spaces first). With --fresh, DIR is
# removed first, so that what the command writes there is its own.
set -u
if [ "$1" = "--fresh" ]; then rm -rf -- "$2"; shift 2; fi
want=$1; regex=$2; shift 2
out=$("$@" 2>&1); code=$?
echo "$out"
if [ "$code" -ne "$want" ]; then echo "FAIL: exit code $code, expected $want"; exit 1; fi
if ! printf '%s' "$out" | tr '\n' ' ' | grep -Eq -- "$regex"; then
  echo "FAIL: output does not match: $regex"; exit 1
fi
echo "PASS"
