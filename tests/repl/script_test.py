#!/usr/bin/env python3
"""Runs a REPL script as `lbrm repl < SCRIPT` in a scratch folder (@ROOT@ in the script stands
for the repository) and checks the exit code and the output: each line of EXPECTED must occur,
in order, as part of a line of the output (stdout, then stderr after a line `--- stderr`);
runs of blanks compare as one blank.

usage: script_test.py LBRM SCRIPT EXPECTED EXIT_CODE [FILE_THAT_MUST_EXIST]..."""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def squeezed(text):
    return " ".join(text.split())


def in_order(expected, lines):
    """The first expected line not found in order, or None (runs of blanks compare as one)."""
    lines = [squeezed(l) for l in lines]
    at = 0
    for want in expected:
        while at < len(lines) and squeezed(want) not in lines[at]:
            at += 1
        if at == len(lines):
            return want
        at += 1
    return None


def main():
    lbrm, script, expected_file, code = sys.argv[1:5]
    must_exist = sys.argv[5:]
    with open(script) as f:
        text = f.read().replace("@ROOT@", ROOT)
    with open(expected_file) as f:
        expected = [l.rstrip("\n") for l in f if l.strip() and not l.startswith("#")]
    with tempfile.TemporaryDirectory() as work:
        run = subprocess.run([os.path.abspath(lbrm), "repl"], input=text, cwd=work,
                             capture_output=True, text=True, timeout=300)
        output = run.stdout.splitlines() + ["--- stderr"] + run.stderr.splitlines()
        problems = []
        if run.returncode != int(code):
            problems.append(f"exit code {run.returncode}, expected {code}")
        if (missing := in_order(expected, output)) is not None:
            problems.append(f"expected (in order) but not found: {missing!r}")
        for name in must_exist:
            if not os.path.exists(os.path.join(work, name)):
                problems.append(f"the script did not write {name}")
    if problems:
        print("\n".join(output))
        print("\n".join("FAIL: " + p for p in problems))
        sys.exit(1)
    print(f"ok: exit code {code}, {len(expected)} expected lines in order")


if __name__ == "__main__":
    main()
