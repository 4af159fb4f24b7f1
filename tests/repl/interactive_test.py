#!/usr/bin/env python3
"""`lbrm repl` at a terminal, driven through tmux as a person would type: Tab completion,
Ctrl-C at the prompt and during a simulation (the rows computed are kept), history saved
between sessions and recalled with the Up key, Ctrl-D to end.

usage: interactive_test.py LBRM"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

LBRM = os.path.abspath(sys.argv[1])
SESSION = f"lbrm_repl_test_{os.getpid()}"

OSCILLATOR = """model Osc "a fast oscillator: long runs take many steps"
  Real x(start = 1, fixed = true), y(start = 0, fixed = true);
equation
  der(x) = 100 * y;
  der(y) = -100 * x;
end Osc;
"""

PENDULUM = """model Pendulum
  import Lbrm.Rotational;
  Rotational.Fixed fixed;
  Rotational.SpringDamper spring(c = 50, d = 0.2);
  Rotational.Inertia arm(J = 0.1, phi(start = 0.5, fixed = true), w(start = 0, fixed = true));
equation
  connect(fixed.flange, spring.flange_a);
  connect(spring.flange_b, arm.flange_a);
end Pendulum;
"""


def tmux(*args, check=True):
    return subprocess.run(["tmux", *args], check=check, capture_output=True, text=True).stdout


def screen():
    # without the blank rows below the text, so a length marks where new output starts
    return tmux("capture-pane", "-t", SESSION, "-p", "-S", "-200").rstrip()


def wait_for(text, timeout=20.0, after=0):
    """Waits until the screen shows `text` (past character `after`); returns the screen.
    tmux drops the blanks at the ends of lines, so `text` should not end in one."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        s = screen()
        if text in s[after:]:
            return s
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {text!r}; the screen:\n{screen()}")


def alive():
    return subprocess.run(["tmux", "has-session", "-t", SESSION],
                          capture_output=True).returncode == 0


def keys(*k):
    tmux("send-keys", "-t", SESSION, *k)


def start(workdir, history):
    env = f"cd {workdir} && LBRM_HISTORY={history} LANG=C.UTF-8 exec {LBRM} repl"
    tmux("new-session", "-d", "-s", SESSION, "-x", "120", "-y", "50", env)
    wait_for("Ctrl-D ends")


def main():
    if shutil.which("tmux") is None:
        sys.exit("tmux is not installed (CI installs it: .ci/run)")
    failures = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            failures.append(what)

    with tempfile.TemporaryDirectory() as work:
        with open(os.path.join(work, "osc.lbr"), "w") as f:
            f.write(OSCILLATOR)
        with open(os.path.join(work, "pendulum.lbr"), "w") as f:
            f.write(PENDULUM)
        history = os.path.join(work, "history")
        try:
            start(work, history)
            # Tab completes a command, then a file name
            keys("loa", "Tab")
            wait_for("lbrm> load")
            keys("pend", "Tab")
            wait_for("lbrm> load pendulum.lbr")
            check(True, "Tab completes the command and the file name")
            keys("Enter")
            wait_for("lbrm Pendulum>")
            # a component path, one part at a time
            keys("set ar", "Tab")
            wait_for("set arm.")
            keys("J", "Tab", " = 0.2", "Enter")
            s = wait_for("arm.J = 0.2\n")
            check(True, "Tab completes component paths part by part (set arm.J)")
            # Ctrl-C at the prompt discards the line and the session goes on
            mark = len(screen())
            keys("this line is discarded", "C-c")
            wait_for("^C", after=mark)
            keys("1 + 1", "Enter")
            s = wait_for("\n2\n", after=mark)
            check("discarded" not in s[s.find("^C"):], "Ctrl-C at the prompt discards the line")
            # Ctrl-C stops a long simulation; the rows computed stay
            keys("load osc.lbr", "Enter")
            wait_for("lbrm Osc>")
            keys("simulate --stop-time 1e6 --intervals 1000000 --tolerance 1e-10", "Enter")
            time.sleep(2.0)
            keys("C-c")
            s = wait_for("simulation interrupted at t = ", timeout=30)
            check(": interrupted" in s, "Ctrl-C stops the simulation")
            mark = len(s)
            keys("print time", "Enter")
            s = wait_for("time = ", after=mark)
            t_end = float(s[mark:].split("time = ")[1].split()[0])
            check(0 < t_end < 1e6, f"the interrupted run kept its rows (up to t = {t_end})")
            keys("print x", "Enter")
            s = wait_for("x = ", after=mark)
            check("error" not in s[mark:], "values of the interrupted run can be printed")
            # an error does not end the session
            keys("print nothing", "Enter")
            wait_for("is not in the results", after=mark)
            keys("C-d")
            deadline = time.time() + 10
            while alive() and time.time() < deadline:
                time.sleep(0.05)
            ended = not alive()
            check(ended, "Ctrl-D ends the session")
            with open(history) as f:
                saved = f.read()
            check("load\\040osc.lbr" in saved or "load osc.lbr" in saved,
                  "the history is saved")
            check("discarded" not in saved, "a discarded line is not in the history")
            # a new session recalls the history with the Up key
            start(work, history)
            keys("Up", "Up")
            s = wait_for("lbrm> print x")
            check(True, "the Up key recalls the previous session's lines")
            keys("C-d")
        finally:
            tmux("kill-session", "-t", SESSION, check=False)
    if failures:
        print(f"{len(failures)} checks failed")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
