#!/usr/bin/env python3
"""Real-time factor of the 7-DOF LBR 3 example, and its residual evaluation against hand-coded
rigid-body dynamics of the same arm.

1. `lbrm run examples/lbr3/Lbr3Symmetric.lbr` (the kit's symmetric LBR 3: seven drives with
   motors, elastic harmonic drives, P / PI joint controllers with feed-forward; a point-to-point
   move with a 3 kg payload) to --stop-time, in lbrm run's default (tiered) mode and with
   --backend vm and jit: simulated seconds per wall second of the simulation (goal of issue 5:
   at least 100), steps and residual evaluations.
2. lbr3_rtf_bench (tests/bench/CMakeLists.txt, -O2): ns per evaluation of the example's
   compiled residual F(t, y, y') (vm, jit) and of the hand-coded recursive Newton-Euler
   algorithm (robot_dynamics_peer.hpp, Featherstone's RNEA with Eigen) on the same arm's rigid
   dynamics (a chain file written here from the model's parameters: the distance vectors,
   rotation matrices, segment masses, centers of mass and inertias as the kit composes them,
   with the payload), and their ratio. The model's residual holds more than the rigid dynamics
   (motors, gears, controllers, the kinematics of every frame): the ratio is for scale.
3. Correctness (also in --smoke, which ctest runs): tests/bench/lbr3_hold.lbr holds a general
   pose; once settled, its joint torques (the gears' elastic torques) must equal the peer's
   gravity torques RNEA(q, 0, 0) at the measured angles to 1e-3 of the largest. Exit 1 if not.

Usage: lbr3_rtf.py [--lbrm PATH] [--bench PATH] [--stop-time T] [--evals N] [--smoke]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.spatial.transform import Rotation

from sim_speed import read_mat  # the result file as name -> values (the same folder)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EXAMPLE = os.path.join(ROOT, "examples", "lbr3", "Lbr3Symmetric.lbr")
HOLD = os.path.join(HERE, "lbr3_hold.lbr")
LOAD = (3.0, [0, 0, 0.05], [0.005, 0, 0, 0.005, 0, 0.004])  # both models' payload


def summary(text):
    def number(pattern):
        found = re.search(pattern, text)
        return float(found.group(1)) if found else None
    return {"steps": number(r"steps:\s+(\d+)"), "residuals": number(r"residual evaluations:\s+(\d+)"),
            "simulation": number(r"simulation time:\s+([\d.]+) s"),
            "init": number(r"\(initialization ([\d.]+) s\)"),
            "finished": "finished" in text}


def write_chain(s, path):
    """The arm of a result file as a chain file (tests/robot/urdf_chain.py's format)."""
    p = lambda name: s[name][-1]
    vec = lambda name: [p(f"{name}[{k}]") for k in range(1, 4)]
    mat = lambda name: np.array([[p(f"{name}[{a},{b}]") for b in range(1, 4)] for a in range(1, 4)])
    rpy = lambda R: Rotation.from_matrix(R).as_euler("xyz")
    lines = ["chain lbr3 base flange"]
    origin_r, origin_R = vec("arm.r_base"), mat("arm.R_base")
    for i in range(1, 8):
        lines.append(f"segment joint{i} revolute link{i}")
        lines.append("origin " + " ".join(repr(float(x)) for x in [*origin_r, *rpy(origin_R)]))
        lines.append("axis 0 0 1")
        lines.append("limit -3.2 3.2")
        c = [p(f"arm.r_CM[{i},{k}]") for k in range(1, 4)]
        I = np.array([[p(f"arm.I[{i},{a},{b}]") for b in range(1, 4)] for a in range(1, 4)])
        lines.append("inertial " + " ".join(repr(float(x)) for x in [*c, 0, 0, 0, p(f"arm.m[{i}]"),
                     I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]]))
        origin_r = [p(f"arm.r[{i},{k}]") for k in range(1, 4)]
        origin_R = np.array([[p(f"arm.R[{i},{a},{b}]") for b in range(1, 4)] for a in range(1, 4)])
    lines.append("segment flange fixed load")
    lines.append("origin " + " ".join(repr(float(x)) for x in [*origin_r, *rpy(origin_R)]))
    m, c, I = LOAD
    lines.append("inertial " + " ".join(repr(float(x)) for x in [*c, 0, 0, 0, m, *I]))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lbrm", default=os.path.join(ROOT, "build", "release", "lbrm"))
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "release", "tests", "bench", "lbr3_rtf_bench"))
    ap.add_argument("--stop-time", type=float, default=4.0)
    ap.add_argument("--evals", type=int, default=200_000)
    ap.add_argument("--smoke", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        # 3. correctness first: it also gives the chain file
        hold_mat = os.path.join(tmp, "hold.mat")
        proc = subprocess.run([args.lbrm, "run", HOLD, "-o", hold_mat], capture_output=True, text=True)
        if proc.returncode != 0:
            print(proc.stdout + proc.stderr)
            print("lbr3_rtf: FAILED (the hold model did not run)")
            return 1
        s = read_mat(hold_mat)
        chain = os.path.join(tmp, "lbr3.chain")
        write_chain(s, chain)
        q = [s[f"arm.q[{i}]"][-1] for i in range(1, 8)]
        tau = np.array([s[f"arm.tau[{i}]"][-1] for i in range(1, 8)])
        out = subprocess.run([args.bench, EXAMPLE, chain, "--evals", "2000" if args.smoke else str(args.evals),
                              "--gravity", *[repr(x) for x in q]], capture_output=True, text=True)
        values = dict(line.split(" ", 1) for line in out.stdout.splitlines() if " " in line)
        if out.returncode != 0 or "rnea_ns" not in values:
            print(out.stdout + out.stderr)
            print("lbr3_rtf: FAILED (lbr3_rtf_bench)")
            return 1
        peer = np.array([float(values[f"gravity_tau[{i}]"]) for i in range(1, 8)])
        err = np.max(np.abs(tau - peer)) / np.max(np.abs(peer))
        print("holding q = [" + ", ".join(f"{x:.4f}" for x in q) + "] rad:")
        print("  lbrm joint torques  [" + ", ".join(f"{x:9.4f}" for x in tau) + "] N m")
        print("  RNEA gravity (peer) [" + ", ".join(f"{x:9.4f}" for x in peer) + "] N m")
        print(f"  largest difference {err:.2e} of the largest torque (limit 1e-3)")
        ok = err <= 1e-3
        # 1. real-time factor
        stop = 0.5 if args.smoke else args.stop_time
        rows = []
        for backend in (["vm"] if args.smoke else ["tiered", "vm", "jit"]):
            cmd = [args.lbrm, "run", EXAMPLE, "--stop-time", str(stop), "-o", os.path.join(tmp, "ptp.mat")]
            if backend != "tiered":
                cmd += ["--backend", backend]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            r = summary(proc.stdout)
            if proc.returncode != 0 or not r["finished"]:
                print(proc.stdout + proc.stderr)
                print("lbr3_rtf: FAILED (the example did not finish)")
                return 1
            integ = r["simulation"] - (r["init"] or 0)
            rows.append((backend, r["simulation"], integ, stop / r["simulation"], r["steps"], r["residuals"]))
        print(f"\n{os.path.relpath(EXAMPLE, ROOT)}, 0 .. {stop:g} s, {values['solver_unknowns']} solver "
              f"unknowns, {values['instructions']} residual instructions, translation {float(values['translate_seconds']):.3f} s")
        print("(real-time x: simulated s / simulation s; the integration alone leaves out the "
              "initialization, which holds the native compilation of --backend jit)")
        print(f"{'backend':8} {'simulation s':>13} {'integration s':>14} {'real-time x':>12} "
              f"{'(integration)':>14} {'steps':>7} {'residuals':>10}")
        for b, sim, integ, rtf, steps, res in rows:
            print(f"{b:8} {sim:13.3f} {integ:14.3f} {rtf:12.1f} {stop / max(integ, 1e-9):14.1f} "
                  f"{steps:7.0f} {res:10.0f}")
        # 2. residual vs RNEA
        print(f"\nhand-coded RNEA (Eigen, -O2), same arm rigid: {values['rnea_ns']} ns per call")
        for b in ("vm", "jit"):
            if f"{b}_residual_ns" in values:
                print(f"{b:4} residual of the example: {values[b + '_residual_ns']} ns, ratio to RNEA {values[b + '_ratio']}x")
            elif f"{b}_unavailable" in values:
                print(f"{b:4} unavailable ({values[b + '_unavailable']})")
        if args.smoke:
            print("(smoke run: timings are not meaningful)")
    if not ok:
        print("lbr3_rtf: FAILED (joint torques at rest differ from the RNEA gravity torques)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
