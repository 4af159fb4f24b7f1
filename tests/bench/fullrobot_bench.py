#!/usr/bin/python3
"""MSL 4.1's RobotR3.FullRobot in lbr (examples/robotr3/FullRobot.lbr): translation time,
simulation time, steps and states of `lbrm run`, printed beside Dymola 2020x's logged figures
for the same model and experiment (simulate_passed.log of the MSL reference results: 0.501 s of
integration CPU time, 3899 steps, 36 states, on the reference's Windows laptop; another machine,
so the ratio is for scale only).

Each back end (`tiered`, lbrm run's default; `vm`; `jit`) is run --repeat times; the best wall
figures are printed. The experiment is the reference's: 0 .. 2 s (the path planning terminates the
run at 1.856 s), output interval 0.0004 s, tolerance 1e-6.

Correctness, checked in every mode (exit status 1 otherwise): 36 states, the run ends where
Dymola's does (the terminate() of the path planning), and the six joint angles at the end lie
within 2e-3 of their range of the reference's last row. The tube comparison of all signals is
tests/robot/robotr3_compare.py (ctest robot.robotr3_fullrobot).

Usage: fullrobot_bench.py --lbrm PATH [--backends tiered,vm,jit] [--repeat N] [--smoke]
  --smoke: one tiered run, correctness and step count only (ctest bench.fullrobot_smoke); wall
           times are printed but never asserted.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MODEL = os.path.join(ROOT, "examples", "robotr3", "FullRobot.lbr")
LIB = os.path.join(ROOT, "examples", "robotr3")
REF = os.path.normpath(os.path.join(ROOT, "..", "shared", "reference", "msl", "results", "FullRobot"))
JOINTS = [f"mechanics.r{i}.phi" for i in range(1, 7)]


def dymola_figures():
    text = open(os.path.join(REF, "simulate_passed.log"), encoding="utf-8", errors="replace").read()
    cpu = float(re.search(r"CPU-time for integration\s*:\s*([0-9.eE+-]+)", text).group(1))
    steps = int(re.search(r"Number of accepted steps\s*:\s*(\d+)", text).group(1))
    end = float(re.search(r"terminated successfully at T = ([0-9.eE+-]+)", text).group(1))
    log = open(os.path.join(REF, "translate_passed.log"), encoding="utf-8", errors="replace").read()
    states = int(re.search(r"Continuous time states:\s*(\d+)", log).group(1))
    return cpu, steps, end, states


def reference_last_row():
    with open(os.path.join(REF, "FullRobot.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, last = rows[0], rows[-1]
    lo = {n: min(float(r[header.index(n)]) for r in rows[1:]) for n in JOINTS}
    hi = {n: max(float(r[header.index(n)]) for r in rows[1:]) for n in JOINTS}
    return {n: float(last[header.index(n)]) for n in JOINTS}, lo, hi


def run_once(lbrm, backend, out):
    cmd = [lbrm, "run", MODEL, "--lib", LIB, "--output-interval", "0.0004", "--tolerance", "1e-6",
           "-o", out, "--timings"]
    for n in JOINTS:
        cmd += ["--output-variable", re.escape(n)]
    if backend != "tiered":
        cmd += ["--backend", backend]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise RuntimeError(f"lbrm run failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    fig = {}
    fig["end"] = float(re.search(r"simulated \S+ \.\. (\S+) s", p.stdout).group(1))
    fig["steps"] = int(re.search(r"steps:\s+(\d+)", p.stdout).group(1))
    fig["events"] = int(re.search(r"events:\s+(\d+) state", p.stdout).group(1))
    fig["translation"] = float(re.search(r"translation time:\s+([0-9.]+)", p.stdout).group(1))
    fig["simulation"] = float(re.search(r"simulation time:\s+([0-9.]+)", p.stdout).group(1))
    fig["total"] = float(re.search(r"time total\s+([0-9.]+)", p.stderr).group(1))
    fig["ran_on"] = re.search(r"programs run on:\s+(.*)", p.stdout).group(1).strip()
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    fig["last"] = {n: float(rows[-1][rows[0].index(n)]) for n in JOINTS}
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lbrm", required=True)
    ap.add_argument("--backends", default="tiered,vm,jit")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--smoke", action="store_true")
    args = ap.parse_args()
    backends = ["tiered"] if args.smoke else args.backends.split(",")
    repeat = 1 if args.smoke else args.repeat

    d_cpu, d_steps, d_end, d_states = dymola_figures()
    ref_last, lo, hi = reference_last_row()
    failures = []

    check = subprocess.run([args.lbrm, "check", MODEL, "--lib", LIB, "--json"],
                           capture_output=True, text=True, timeout=600)
    if check.returncode != 0:
        print(check.stdout + check.stderr)
        return 1
    info = json.loads(check.stdout)
    states = len(info["states"])
    if states != d_states:
        failures.append(f"{states} states, Dymola {d_states}")

    flat = info["passes"][0]["unknowns"] if info.get("passes") else info["unknowns"]
    print(f"FullRobot: {flat} unknowns (Dymola 4933 with its buses and animation), "
          f"{states} states (Dymola {d_states})")
    print(f"{'run':8s} {'translate s':>11s} {'simulate s':>10s} {'total s':>8s} {'steps':>6s} "
          f"{'events':>6s} {'end s':>9s} {'sim/Dymola':>10s}  programs")
    with tempfile.TemporaryDirectory() as tmp:
        for backend in backends:
            best = None
            for _ in range(repeat):
                try:
                    fig = run_once(args.lbrm, backend, os.path.join(tmp, "fr.csv"))
                except RuntimeError as e:
                    print(e)
                    return 1
                if best is None or fig["simulation"] < best["simulation"]:
                    best = fig
            print(f"{backend:8s} {best['translation']:11.3f} {best['simulation']:10.3f} "
                  f"{best['total']:8.3f} {best['steps']:6d} {best['events']:6d} {best['end']:9.6f} "
                  f"{best['simulation'] / d_cpu:10.2f}  {best['ran_on']}")
            if abs(best["end"] - d_end) > 2e-3 * d_end:
                failures.append(f"{backend}: run ends at {best['end']}, Dymola at {d_end}")
            if not 0 < best["steps"] < 20 * d_steps:
                failures.append(f"{backend}: {best['steps']} steps (Dymola {d_steps})")
            for n in JOINTS:
                if abs(best["last"][n] - ref_last[n]) > 2e-3 * max(hi[n] - lo[n], abs(lo[n])):
                    failures.append(f"{backend}: {n} ends at {best['last'][n]}, Dymola {ref_last[n]}")
    print(f"{'Dymola':8s} {'':11s} {d_cpu:10.3f} {'':8s} {d_steps:6d} {'':6s} {d_end:9.6f} {1:10.2f}  "
          f"DASSL, CPU time for integration (simulate_passed.log; another machine)")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print("ok: 36 states, the run ends as Dymola's, joint angles at the end within 2e-3 of range")
    return 0


if __name__ == "__main__":
    sys.exit(main())
