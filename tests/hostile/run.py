#!/usr/bin/env python3
"""Runner of the hostile-input suite (cases.py; docs/reliability.md).

Usage:
  run.py UNDERACT --list             the case names, one per line (CTest registers each)
  run.py UNDERACT --case NAME        run one case; exit 0 when it passes
  run.py UNDERACT --all [--table]    run every case; with --table, the class table
  run.py UNDERACT --agree            `check` against `inverse` and `simulate` on every case's
                                     scenario: check refuses a file exactly when a run does

Each case runs the command-line tool in a fresh directory holding the files the case writes,
with a wall-clock timeout and bounds on file size and (outside the sanitizers) memory, and
asserts the exit code, that the message names the file, line and field where one exists, the
words of the message, and the case's own checks of what was or was not written.
"""
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402
import surfaces  # noqa: E402,F401  (appends the later surfaces' cases to cases.CASES)

TIMEOUT_S = 120          # far above any case's need: a hang shows as a failure, not a stall
MAX_FILE_BYTES = 256 << 20
MAX_MEMORY_BYTES = 4 << 30


def limit_resources():
    resource.setrlimit(resource.RLIMIT_FSIZE, (MAX_FILE_BYTES, MAX_FILE_BYTES))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    if not os.environ.get("UNDERACT_SANITIZED"):  # ASan reserves terabytes of address space
        resource.setrlimit(resource.RLIMIT_AS, (MAX_MEMORY_BYTES, MAX_MEMORY_BYTES))


def line_of(path, marker):
    """1-based line of the first line of `path` containing `marker`."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for i, text in enumerate(f, 1):
            if marker in text:
                return i
    raise AssertionError(f"case error: marker {marker!r} not in {path}")


def prepare(case):
    """A fresh directory holding the case's files, its setup done."""
    work = tempfile.mkdtemp(prefix="hostile_")
    for name, text in case.files.items():
        path = os.path.join(work, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        mode = "wb" if isinstance(text, bytes) else "w"
        with open(path, mode) as f:
            f.write(text)
    if case.setup:
        case.setup(work)
    return work


def run_in(exe, args, work, plots=False):
    """The tool run in `work`: the CompletedProcess, or None on a timeout."""
    env = dict(os.environ)
    env.pop("UNDERACT_NO_PLOTS", None)
    if not plots:
        env["UNDERACT_NO_PLOTS"] = "1"
    try:
        return subprocess.run([exe] + args, cwd=work, env=env, capture_output=True,
                              timeout=TIMEOUT_S, preexec_fn=limit_resources)
    except subprocess.TimeoutExpired:
        return None


def run_case(exe, case):
    """Returns (ok, detail)."""
    work = prepare(case)
    try:
        t0 = time.monotonic()
        p = run_in(exe, case.args, work, case.plots)
        if p is None:
            return False, f"no answer within {TIMEOUT_S} s (a hang)"
        seconds = time.monotonic() - t0
        out = (p.stdout + p.stderr).decode("utf-8", errors="replace")
        shown = out if len(out) < 2000 else out[:2000] + "..."
        if p.returncode != case.rc:
            return False, f"exit code {p.returncode}, expected {case.rc}\n{shown}"
        if len(p.stderr) > case.max_stderr:
            return False, f"{len(p.stderr)} bytes on stderr (a flood)\n{shown}"
        if case.where is not None:
            file, line, field = case.where
            want = re.escape(file)
            if line == "*":
                want += ":[0-9]+"
            elif line is not None:
                n = line if isinstance(line, int) else line_of(os.path.join(work, file), line)
                want += f":{n}"
            want += ": "
            if field is not None:
                want += f"field '{re.escape(field)}': "
            if not re.search(want, out):
                return False, f"the message does not say {want!r}\n{shown}"
        elif case.field is not None and f"field '{case.field}'" not in out:
            return False, f"the message does not name field {case.field!r}\n{shown}"
        if case.words and not re.search(case.words, out, re.S):
            return False, f"the message does not match {case.words!r}\n{shown}"
        if case.check:
            problem = case.check(work, out)
            if problem:
                return False, f"{problem}\n{shown}"
        return True, f"{seconds:.2f} s: {out.strip().splitlines()[-1] if out.strip() else ''}"
    finally:
        shutil.rmtree(work, ignore_errors=True)


# The options `check` shares with the running commands (a value follows each), and the budget's.
SHARED_OPTIONS = {"--dt", "--t-end", "--discretisation", "--servo-constraints",
                  "--max-rows", "--max-work", "--max-values"}
RUNS = ("inverse", "simulate")


def agreement(exe, case):
    """None when the case runs no scenario; else (ok, detail): `check` of the case's scenario
    refuses it (exit 2) exactly when `inverse` or `simulate` of it, with the same shared options,
    refuses it."""
    cmd = next((i for i, a in enumerate(case.args) if a in RUNS), None)
    if cmd is None:
        return None
    rest = case.args[cmd + 1:]
    files = [a for i, a in enumerate(rest) if not a.startswith("-")
             and (i == 0 or rest[i - 1] not in SHARED_OPTIONS | {"-o", "--output"})]
    if not files:
        return None
    shared = []
    for i, a in enumerate(case.args):
        if a in SHARED_OPTIONS and i + 1 < len(case.args):
            shared += [a, case.args[i + 1]]
    verdicts = {}
    work = prepare(case)
    try:
        for command in ("check",) + RUNS:
            args = [command, files[0]] + shared + ([] if command == "check" else ["-o", "out_" + command])
            p = run_in(exe, args, work)
            if p is None:
                return False, f"{command}: no answer within {TIMEOUT_S} s"
            verdicts[command] = (p.returncode, (p.stdout + p.stderr).decode("utf-8", "replace"))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    check_refuses = verdicts["check"][0] == 2
    runs_refuse = [c for c in RUNS if verdicts[c][0] == 2]
    ok = check_refuses == bool(runs_refuse)
    codes = ", ".join(f"{c} {verdicts[c][0]}" for c in verdicts)
    if ok:
        return True, codes
    shown = "\n".join(f"--- {c} (exit {rc}):\n{out[-1200:]}" for c, (rc, out) in verdicts.items())
    return False, codes + "\n" + shown


def main(argv):
    exe = os.path.abspath(argv[1])
    all_cases = cases.CASES
    names = [c.name for c in all_cases]
    assert len(names) == len(set(names)), "case names must be unique"
    if argv[2] == "--list":
        print("\n".join(names))
        return 0
    if argv[2] == "--case":
        case = next(c for c in all_cases if c.name == argv[3])
        ok, detail = run_case(exe, case)
        print(("PASS " if ok else "FAIL ") + case.name + ": " + detail)
        return 0 if ok else 1
    if argv[2] == "--agree":
        failed = checked = 0
        for c in all_cases:
            r = agreement(exe, c)
            if r is None:
                continue
            checked += 1
            failed += not r[0]
            print(("AGREE " if r[0] else "DISAGREE ") + c.name + ": " + r[1])
        print(f"{checked} scenarios: check and the runs agree on {checked - failed}")
        return 1 if failed else 0
    if argv[2] == "--all":
        by_class = {}
        failed = 0
        for c in all_cases:
            ok, detail = run_case(exe, c)
            failed += not ok
            by_class.setdefault(c.klass, []).append((c, ok))
            print(("PASS " if ok else "FAIL ") + c.name + ": " + detail.splitlines()[0])
        if "--table" in argv:
            print("\n| class | cases | passed | exit codes |\n|---|---|---|---|")
            for k, rows in by_class.items():
                codes = sorted({c.rc for c, _ in rows})
                print(f"| {k} | {len(rows)} | {sum(ok for _, ok in rows)} | "
                      f"{', '.join(map(str, codes))} |")
            print(f"| all | {len(all_cases)} | {len(all_cases) - failed} | |")
        return 1 if failed else 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
