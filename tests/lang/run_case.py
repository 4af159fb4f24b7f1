#!/usr/bin/env python3
"""Runs one tests/lang case: `lbrm check` / `lbrm flatten` on a .lbr file, compared with the
expectations written in the file's own comments.

Expectation syntax (each is a `//` line comment; see tests/lang/README.md for examples):

  // expect error: MESSAGE [CODE]
        The next line that is not itself an `// expect ...`/`// allow:` comment must get an error whose
        message is exactly MESSAGE and whose code is CODE. The `[CODE]` part may be left out (then any code
        matches). Several expectations in a row all refer to the same next line.
  // expect error~: TEXT [CODE]
        The same, but TEXT need only be a substring of the message (empty TEXT: any message).
  // expect error@+N: ...   // expect error@-N: ...
        The line N lines below / above this comment line.
  // expect error@L: ...    // expect error@L:C: ...    // expect error@+N:C: ...
        Absolute line L (of the file lbrm reads), and with `:C` also the column (1-based, in code
        points). Without a column the column is not checked.
  // expect error@none: ...     a diagnostic without location     // expect error@*: ... anywhere
        (`~` goes before `@`: `// expect error~@+2:5: unknown`).
  // expect warning...: same forms for warnings. Warnings are only checked when expected.
        Every expected error must be reported, and no unexpected error may be reported.
        A case that expects errors must exit with 65 (unless `expect exit:` says otherwise).

  // expect flat:
  // <line of the flat model>
  // ...
  //
        The exact `lbrm flatten` output (golden), up to a bare `//` line or the first line that is
        not a comment. Blank lines and trailing spaces of the output are not compared.
  // expect reduced:
  // <line of the reduced DAE>
  //
        The exact `lbrm flatten --reduced` output (golden), same block rules as `expect flat:`.
  // expect counts: unknowns=3 equations=3 states=1 parameters=2
        The counts printed by `lbrm check` (only the keys given are compared); also aliases,
        selected_states, dummy_derivatives, blocks, solver_unknowns (after reduction).
  // expect exit: N            the exit code (default 0, or 65 when errors are expected)
  // expect stdout~: TEXT      stdout (of the last command run) contains TEXT
  // expect stdout!~: TEXT     stdout does not contain TEXT
  // expect stderr~: TEXT      stderr (diagnostics with excerpts and notes) contains TEXT
  // expect stderr!~: TEXT     stderr does not contain TEXT

  Commands and inputs:
  // args: --class X --lib {dir}/_lib
        Options appended to every `lbrm check|flatten FILE` this case runs.
  // run: ARGS...
        Instead of check/flatten, run `lbrm ARGS` (shell words); `{file}` is the file lbrm should
        read, `{dir}` the case's folder. Used by command-line cases.
  // env: NAME=VALUE           environment for lbrm (`{dir}` is substituted)
  // allow: other-errors       errors beyond the expected ones do not fail the case (follow-on
                               errors of a truncated or huge input); the expected ones must appear
  // input: PATH               lbrm reads PATH (relative to the case) instead of the case itself;
                               locations then refer to PATH (raw byte inputs such as `.bin` files)
  // generate: PYTHON-EXPR     lbrm reads a temporary `<case>.lbr` file holding the bytes (or str)
                               the expression evaluates to, e.g. `"(" * 100000`. Locations then
                               refer to the generated file.

  Which command runs: `flatten` if the case has `expect flat:`, `flatten --reduced` if it has
  `expect reduced:`, `check` if it has `expect counts:` or neither block, each that applies.

Usage:  run_case.py --lbrm PATH [--update] CASE.lbr...
  --update rewrites the `expect flat:`, `expect reduced:` and `expect counts:` blocks of the given cases from lbrm's
  actual output (review the result with `git diff` before committing).
Exit status: 0 when every case passes, 1 otherwise (with a readable report).
"""

import argparse
import difflib
import os
import re
import shlex
import subprocess
import sys
import tempfile

TIMEOUT_SECONDS = 60

EXPECT_DIAG = re.compile(
    r"^\s*//\s*expect (?P<sev>error|warning)(?P<sub>~)?(?:@(?P<loc>[^:\s]+(?::\d+)?))?:\s?"
    r"(?P<body>.*?)\s*$")
EXPECT_OTHER = re.compile(r"^\s*//\s*expect (?P<key>flat|reduced|counts|exit|stdout~|stdout!~|stderr~|stderr!~):\s?(?P<body>.*?)\s*$")
DIRECTIVE = re.compile(r"^\s*//\s*(?P<key>args|run|env|input|generate|allow):\s?(?P<body>.*?)\s*$")
ANY_EXPECT = re.compile(r"^\s*//\s*expect\b")
EXPECT_OR_ALLOW = re.compile(r"^\s*//\s*(?:expect\b|allow:)")
CODE_SUFFIX = re.compile(r"^(?P<msg>.*?)\s*\[(?P<code>[A-Z][0-9]{3})\]$")

# lbrm diagnostics: `file:line:col: error: message [CODE]` or `error: message [CODE]`.
DIAG_LINE = re.compile(
    r"^(?:(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): )?(?P<sev>error|warning): (?P<msg>.*?)"
    r"(?: \[(?P<code>[A-Z][0-9]{3})\])?\s*$")

COUNT_KEYS = ["unknowns", "equations", "states", "parameters", "initial_equations", "aliases",
              "selected_states", "dummy_derivatives", "blocks", "solver_unknowns"]
COUNT_SYNONYMS = {
    "unknowns": "unknowns", "variables": "unknowns",
    "equations": "equations",
    "states": "states", "differentiated": "states",
    "differentiated variables": "states", "differentiated_variables": "states",
    "parameters": "parameters",
    "initial equations": "initial_equations", "initial_equations": "initial_equations",
    "aliases": "aliases",
    "selected states": "selected_states", "selected_states": "selected_states",
    "dummy derivatives": "dummy_derivatives", "dummy_derivatives": "dummy_derivatives",
    "blocks": "blocks",
    "solver unknowns": "solver_unknowns", "solver_unknowns": "solver_unknowns",
}


class Expectation:
    def __init__(self, severity, substring, line, col, any_place, no_place, message, code,
                 source_line):
        self.severity = severity
        self.substring = substring
        self.line = line          # None: any line
        self.col = col            # None: any column
        self.any_place = any_place
        self.no_place = no_place
        self.message = message
        self.code = code          # None: any code
        self.source_line = source_line  # where the expectation is written (1-based)

    def matches(self, d, target_path):
        if d["sev"] != self.severity:
            return False
        if self.code is not None and d["code"] != self.code:
            return False
        if self.substring:
            if self.message not in d["msg"]:
                return False
        elif d["msg"] != self.message:
            return False
        if self.any_place:
            return True
        if self.no_place:
            return d["file"] is None
        if d["file"] is None or not same_file(d["file"], target_path):
            return False
        if self.line is not None and d["line"] != self.line:
            return False
        if self.col is not None and d["col"] != self.col:
            return False
        return True

    def describe(self):
        where = ("anywhere" if self.any_place else "without location" if self.no_place
                 else f"line {self.line}" + (f":{self.col}" if self.col is not None else ""))
        how = "containing" if self.substring else "exactly"
        code = f" [{self.code}]" if self.code else ""
        return f"{self.severity} at {where}, {how} `{self.message}`{code}" \
               f" (expectation on line {self.source_line})"


def same_file(printed, target):
    if printed == target:
        return True
    try:
        if os.path.realpath(printed) == os.path.realpath(target):
            return True
    except OSError:
        pass
    return os.path.basename(printed) == os.path.basename(target)


class Case:
    """The expectations and directives of one case file."""

    def __init__(self, path):
        self.path = path
        self.dir = os.path.dirname(os.path.abspath(path))
        with open(path, "rb") as f:
            raw = f.read()
        self.text = raw.decode("utf-8", errors="surrogateescape")
        self.lines = self.text.split("\n")
        self.diags = []
        self.flat = None            # list of lines, or None
        self.flat_span = None       # (first body line index, end index) in self.lines (0-based)
        self.reduced = None         # `expect reduced:` block (lbrm flatten --reduced), or None
        self.reduced_span = None
        self.counts = None          # dict
        self.counts_line = None
        self.exit = None
        self.stdout_has = []
        self.stdout_lacks = []
        self.stderr_has = []
        self.stderr_lacks = []
        self.args = []
        self.run = None
        self.env = {}
        self.input = None
        self.generate = None
        self.allow_other_errors = False
        self.errors = []            # problems with the case file itself
        self._parse()

    def subst(self, s):
        return s.replace("{dir}", self.dir)

    def _parse(self):
        n = len(self.lines)
        i = 0
        while i < n:
            line = self.lines[i]
            m = EXPECT_DIAG.match(line)
            if m:
                self._diag(m, i)
                i += 1
                continue
            m = EXPECT_OTHER.match(line)
            if m:
                key, body = m.group("key"), m.group("body")
                if key in ("flat", "reduced"):
                    if getattr(self, key) is not None:
                        self.errors.append(f"line {i + 1}: second `expect {key}:` block")
                    j = i + 1
                    body_lines = []
                    while j < n:
                        s = self.lines[j].rstrip("\r")
                        if not s.lstrip().startswith("//"):
                            break
                        content = s.lstrip()[2:]
                        if content.strip() == "":
                            break
                        body_lines.append(content[1:] if content.startswith(" ") else content)
                        j += 1
                    setattr(self, key, [b.rstrip() for b in body_lines])
                    setattr(self, key + "_span", (i + 1, i + 1 + len(body_lines)))
                    i = j
                    continue
                if key == "counts":
                    self.counts_line = i
                    self.counts = {}
                    for part in body.split():
                        if "=" not in part:
                            self.errors.append(f"line {i + 1}: bad count `{part}`")
                            continue
                        k, v = part.split("=", 1)
                        if k not in COUNT_KEYS or not v.isdigit():
                            self.errors.append(f"line {i + 1}: bad count `{part}`")
                            continue
                        self.counts[k] = int(v)
                elif key == "exit":
                    self.exit = int(body)
                elif key == "stdout~":
                    self.stdout_has.append(body)
                elif key == "stdout!~":
                    self.stdout_lacks.append(body)
                elif key == "stderr~":
                    self.stderr_has.append(body)
                elif key == "stderr!~":
                    self.stderr_lacks.append(body)
                i += 1
                continue
            m = DIRECTIVE.match(line)
            if m:
                key, body = m.group("key"), m.group("body")
                if key == "args":
                    self.args += [self.subst(a) for a in shlex.split(body)]
                elif key == "run":
                    self.run = [self.subst(a) for a in shlex.split(body)]
                elif key == "env":
                    k, _, v = body.partition("=")
                    self.env[k.strip()] = self.subst(v.strip())
                elif key == "input":
                    self.input = os.path.join(self.dir, body)
                elif key == "generate":
                    self.generate = body
                elif key == "allow":
                    if body != "other-errors":
                        self.errors.append(f"line {i + 1}: unknown `allow: {body}`")
                    self.allow_other_errors = True
                i += 1
                continue
            if ANY_EXPECT.match(line):
                self.errors.append(f"line {i + 1}: unrecognized expectation `{line.strip()}`")
            i += 1

    def _diag(self, m, i):
        body = m.group("body")
        code = None
        cm = CODE_SUFFIX.match(body)
        if cm:
            body, code = cm.group("msg"), cm.group("code")
        loc = m.group("loc")
        line = col = None
        any_place = no_place = False
        if loc is None:
            # the next line that is not an expectation comment
            j = i + 1
            while j < len(self.lines) and EXPECT_OR_ALLOW.match(self.lines[j]):
                j += 1
            line = j + 1
        elif loc == "*":
            any_place = True
        elif loc == "none":
            no_place = True
        else:
            lm = re.fullmatch(r"([+-]?)(\d+)(?::(\d+))?", loc)
            if not lm:
                self.errors.append(f"line {i + 1}: bad location `@{loc}`")
                return
            sign, num, c = lm.group(1), int(lm.group(2)), lm.group(3)
            line = (i + 1 + num) if sign == "+" else (i + 1 - num) if sign == "-" else num
            col = int(c) if c else None
        if body == "" and m.group("sub") != "~":
            self.errors.append(f"line {i + 1}: empty expected message (use `~:` for any)")
        self.diags.append(Expectation(m.group("sev"), m.group("sub") == "~", line, col,
                                      any_place, no_place, body, code, i + 1))


def parse_diagnostics(text):
    out = []
    for line in text.splitlines():
        m = DIAG_LINE.match(line)
        if not m:
            continue
        out.append({
            "file": m.group("file"),
            "line": int(m.group("line")) if m.group("line") else None,
            "col": int(m.group("col")) if m.group("col") else None,
            "sev": m.group("sev"),
            "msg": m.group("msg"),
            "code": m.group("code"),
            "text": line,
        })
    return out


def parse_counts(text):
    """Reads `key: N` / `key = N` / `N key` pairs from `lbrm check` output."""
    found = {}
    for line in text.splitlines():
        for m in re.finditer(r"([A-Za-z_][A-Za-z_ ]*?)\s*[:=]\s*(\d+)", line):
            k = COUNT_SYNONYMS.get(m.group(1).strip().lower())
            if k and k not in found:
                found[k] = int(m.group(2))
        for m in re.finditer(r"(\d+)\s+([A-Za-z_]+(?: [a-z]+)?)", line):
            k = COUNT_SYNONYMS.get(m.group(2).strip().lower())
            if k is None:
                k = COUNT_SYNONYMS.get(m.group(2).split()[0].lower())
            if k and k not in found:
                found[k] = int(m.group(1))
    return found


def run_lbrm(lbrm, argv, env_extra):
    env = dict(os.environ)
    env.update(env_extra)
    try:
        p = subprocess.run([lbrm] + argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           env=env, timeout=TIMEOUT_SECONDS)
    except subprocess.TimeoutExpired:
        return None, "", f"timeout after {TIMEOUT_SECONDS} s"
    return (p.returncode, p.stdout.decode("utf-8", errors="replace"),
            p.stderr.decode("utf-8", errors="replace"))


def normalize_output(text):
    return [ln.rstrip() for ln in text.splitlines() if ln.strip() != ""]


def evaluate(case, lbrm, update):
    """Returns (ok, report lines, updated text or None)."""
    report = []
    if case.errors:
        return False, [f"bad case file: {e}" for e in case.errors], None

    tmpdir = None
    target = case.path
    if case.input:
        target = case.input
    if case.generate is not None:
        tmpdir = tempfile.mkdtemp(prefix="lbrm_case_")
        target = os.path.join(tmpdir, os.path.basename(case.path))
        try:
            data = eval(case.generate, {"__builtins__": {"bytes": bytes, "range": range,
                                                          "str": str, "len": len}})
        except Exception as e:  # a broken expression is a broken case
            return False, [f"bad case file: generate expression failed: {e}"], None
        if isinstance(data, str):
            data = data.encode("utf-8", errors="surrogateescape")
        with open(target, "wb") as f:
            f.write(data)

    try:
        commands = []
        if case.run is not None:
            commands.append(("run", [a.replace("{file}", target) for a in case.run]))
        else:
            if case.flat is not None:
                commands.append(("flatten", ["flatten", target] + case.args))
            if case.reduced is not None:
                commands.append(("reduced", ["flatten", "--reduced", target] + case.args))
            if case.counts is not None or (case.flat is None and case.reduced is None):
                commands.append(("check", ["check", target] + case.args))

        ok = True
        flat_actual = counts_actual = reduced_actual = None
        expected_exit = case.exit
        if expected_exit is None:
            expected_exit = 65 if any(e.severity == "error" for e in case.diags) else 0
        check_warnings = any(e.severity == "warning" for e in case.diags)
        last_stdout = last_stderr = ""
        for kind, argv in commands:
            rc, out, err = run_lbrm(lbrm, argv, case.env)
            shown = "lbrm " + " ".join(shlex.quote(a) for a in argv)
            last_stdout, last_stderr = out, err
            if rc is None:
                return False, [f"{shown}: {err}"], None
            if rc < 0 or rc == 70 or rc >= 128:
                ok = False
                report.append(f"{shown}: crashed (exit status {rc})")
                report += ["  " + ln for ln in err.splitlines()[-20:]]
                continue
            if rc != expected_exit:
                ok = False
                report.append(f"{shown}: exit status {rc}, expected {expected_exit}")
            diags = parse_diagnostics(err + "\n" + out)
            if not check_warnings:
                diags = [d for d in diags if d["sev"] == "error"]
            unmatched = list(diags)
            for e in case.diags:
                hit = next((d for d in unmatched if e.matches(d, target)), None)
                if hit is None:
                    ok = False
                    report.append(f"{shown}: missing {e.describe()}")
                else:
                    unmatched.remove(hit)
            for d in unmatched:
                if case.allow_other_errors:
                    continue
                ok = False
                report.append(f"{shown}: unexpected diagnostic: {d['text']}")
            if report and ((unmatched and not case.allow_other_errors) or rc != expected_exit):
                report += ["  | " + ln for ln in (err.splitlines()[:40])]
            if kind == "flatten":
                flat_actual = normalize_output(out)
                if rc == 0 and case.flat is not None and flat_actual != case.flat and not update:
                    ok = False
                    report.append(f"{shown}: flat output differs (--- expected, +++ actual):")
                    report += ["  " + ln.rstrip("\n") for ln in difflib.unified_diff(
                        case.flat, flat_actual, "expected", "actual", lineterm="")]
            elif kind == "reduced":
                reduced_actual = normalize_output(out)
                if rc == 0 and reduced_actual != case.reduced and not update:
                    ok = False
                    report.append(f"{shown}: reduced output differs (--- expected, +++ actual):")
                    report += ["  " + ln.rstrip("\n") for ln in difflib.unified_diff(
                        case.reduced, reduced_actual, "expected", "actual", lineterm="")]
            elif kind == "check":
                counts_actual = parse_counts(out)
                if case.counts is not None and rc == 0 and not update:
                    for k, v in case.counts.items():
                        if counts_actual.get(k) != v:
                            ok = False
                            report.append(f"{shown}: {k} = {counts_actual.get(k)}, expected {v}"
                                          f" (output: {out.strip()!r})")
        for s in case.stdout_has:
            if s not in last_stdout:
                ok = False
                report.append(f"stdout lacks `{s}`; stdout was:")
                report += ["  | " + ln for ln in last_stdout.splitlines()[:30]]
        for s in case.stdout_lacks:
            if s in last_stdout:
                ok = False
                report.append(f"stdout contains `{s}`")
        for s in case.stderr_has:
            if s not in last_stderr:
                ok = False
                report.append(f"stderr lacks `{s}`; stderr was:")
                report += ["  | " + ln for ln in last_stderr.splitlines()[:30]]
        for s in case.stderr_lacks:
            if s in last_stderr:
                ok = False
                report.append(f"stderr contains `{s}`")

        new_text = None
        if update:
            lines = list(case.lines)
            # counts first (a later line), then the flat block, so indices stay valid
            edits = []
            if case.counts is not None and counts_actual:
                keys = list(case.counts.keys()) or ["unknowns", "equations", "states",
                                                    "parameters"]
                body = " ".join(f"{k}={counts_actual[k]}" for k in keys if k in counts_actual)
                edits.append((case.counts_line, case.counts_line + 1,
                              [f"// expect counts: {body}"]))
            if case.flat is not None and flat_actual is not None:
                a, b = case.flat_span
                block = [f"// {ln}" if ln else "//" for ln in flat_actual]
                edits.append((a, b, block))
            if case.reduced is not None and reduced_actual is not None:
                a, b = case.reduced_span
                block = [f"// {ln}" if ln else "//" for ln in reduced_actual]
                edits.append((a, b, block))
            for a, b, repl in sorted(edits, key=lambda e: -e[0]):
                lines[a:b] = repl
            new_text = "\n".join(lines)
            if new_text == case.text:
                new_text = None
        return ok, report, new_text
    finally:
        if tmpdir:
            for name in os.listdir(tmpdir):
                os.unlink(os.path.join(tmpdir, name))
            os.rmdir(tmpdir)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lbrm", required=True, help="path of the lbrm binary")
    ap.add_argument("--update", action="store_true",
                    help="rewrite expect flat/counts blocks from the actual output")
    ap.add_argument("--quiet", action="store_true", help="print failures only")
    ap.add_argument("cases", nargs="+")
    args = ap.parse_args()
    lbrm = os.path.abspath(args.lbrm)
    failed = 0
    for path in args.cases:
        case = Case(path)
        ok, report, new_text = evaluate(case, lbrm, args.update)
        if new_text is not None:
            with open(path, "wb") as f:
                f.write(new_text.encode("utf-8", errors="surrogateescape"))
            print(f"UPDATED {path}")
        if ok:
            if not args.quiet:
                print(f"PASS {path}")
        else:
            failed += 1
            print(f"FAIL {path}")
            for ln in report:
                print("  " + ln)
    if len(args.cases) > 1:
        print(f"{len(args.cases) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
