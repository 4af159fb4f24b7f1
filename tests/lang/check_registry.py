#!/usr/bin/env python3
"""Diagnostic registry coverage: every code registered in lang/syntax/diagnostic_codes.def
(`DIAG(P001, "summary")`) must be expected by at least one tests/lang case
(`// expect error: ... [P001]`), and every code a case expects must be registered.

Usage: check_registry.py [--def PATH] [--cases DIR]
Exit status 0 when both hold; otherwise 1, listing the codes without a case and the unregistered
codes (with the cases that expect them).
"""

import argparse
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DIAG_DEF = re.compile(r"^\s*DIAG\(\s*([A-Z][0-9]{3})\s*,\s*\"(.*)\"\s*\)")
EXPECT = re.compile(r"//\s*expect (?:error|warning)\S*:.*\[([A-Z][0-9]{3})\]\s*$")


def registered_codes(path):
    codes = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = DIAG_DEF.match(line)
            if m:
                codes[m.group(1)] = m.group(2)
    return codes


def expected_codes(cases_dir):
    code_to_cases = {}
    for dirpath, dirnames, filenames in os.walk(cases_dir):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith("_"))
        for name in sorted(filenames):
            if not name.endswith(".lbr") or name.startswith("_"):
                continue
            path = os.path.join(dirpath, name)
            with open(path, "rb") as f:
                text = f.read().decode("utf-8", errors="replace")
            for line in text.splitlines():
                m = EXPECT.search(line)
                if m:
                    code_to_cases.setdefault(m.group(1), set()).add(
                        os.path.relpath(path, cases_dir))
    return code_to_cases


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--def", dest="def_path",
                    default=os.path.join(ROOT, "lang", "syntax", "diagnostic_codes.def"))
    ap.add_argument("--cases", default=HERE)
    args = ap.parse_args()
    codes = registered_codes(args.def_path)
    used = expected_codes(args.cases)
    untested = sorted(c for c in codes if c not in used)
    unregistered = sorted(c for c in used if c not in codes)
    print(f"{len(codes)} registered codes, {len(codes) - len(untested)} expected by a case")
    for c in untested:
        print(f"no case expects {c} ({codes[c]})")
    for c in unregistered:
        print(f"{c} is expected by {', '.join(sorted(used[c]))} but not registered")
    return 1 if untested or unregistered else 0


if __name__ == "__main__":
    sys.exit(main())
