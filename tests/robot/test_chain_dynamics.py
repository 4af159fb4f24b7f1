#!/usr/bin/env python3
"""Lbrm.IK.ChainDynamics (the IK's inverse dynamics, recursive Newton-Euler as equations) against
Orocos KDL's ChainIdSolver_RNE (ctest robot.ik_chain_dynamics).

For each robot example, the description table (`lbrm export --format ik-json`) becomes a model
with an Lbrm.IK.ChainDynamics whose joints follow q0 + qd0 t + qdd0 t^2 / 2 (random, fixed
seed); `lbrm run` writes tau and F_0 at 11 instants. KDL gets the same robot as a chain file
(`lbrm export --format urdf`, then urdf_chain.py) with six massless virtual joints in front of
it at the base (slides along x, y, z, hinges about x, y, z, all at rest at zero): their
generalized forces are the force and torque (about the base origin) the base exerts on the arm,
which is -F_0. Every torque and F_0 component must agree to TOL * max(1, |kdl|).

Usage: test_chain_dynamics.py --lbrm PATH --kdl PATH [--tol TOL] [--keep DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
ROBOTS = ["lbr3/Lbr3Symmetric", "lbr3/Lbr3Asymmetric", "robots/iiwa14", "robots/panda",
          "rokviss/Rokviss"]
TIMES = np.linspace(0, 1, 11)
VIRTUAL = [("slide_x", "prismatic", (1, 0, 0)), ("slide_y", "prismatic", (0, 1, 0)),
           ("slide_z", "prismatic", (0, 0, 1)), ("hinge_x", "revolute", (1, 0, 0)),
           ("hinge_y", "revolute", (0, 1, 0)), ("hinge_z", "revolute", (0, 0, 1))]


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def lbr(x):
    """A number, vector or matrix as lbr text."""
    if isinstance(x, (list, tuple, np.ndarray)):
        return "{" + ", ".join(lbr(v) for v in x) + "}"
    return repr(float(x))


def check_model(d, q0, qd0, qdd0):
    n = d["n"]
    joints = d["joints"]
    mods = [f"n = {n}", f"r_base = {lbr(d['base']['r'])}", f"R_base = {lbr(d['base']['R'])}",
            f"r = {lbr([j['r'] for j in joints])}", f"R = {lbr([j['R'] for j in joints])}",
            f"m = {lbr([j['mass'] for j in joints])}", f"r_CM = {lbr([j['r_cm'] for j in joints])}",
            f"I = {lbr([j['inertia'] for j in joints])}"]
    mods += [f"q = {lbr(q0)} + {lbr(qd0)} * time + {lbr(qdd0)} * time ^ 2 / 2",
             f"qd = {lbr(qd0)} + {lbr(qdd0)} * time", f"qdd = {lbr(qdd0)}"]
    return ("model ChainDynamicsCheck\n"
            "  Lbrm.IK.ChainDynamics arm(\n    " + ",\n    ".join(mods) + ");\n"
            "end ChainDynamicsCheck;\n")


def with_virtual_base(chain_text):
    """The chain file with the six virtual base joints before its first segment."""
    lines = chain_text.splitlines()
    at = next(i for i, l in enumerate(lines) if l.startswith("segment "))
    virtual = []
    for k, (name, kind, axis) in enumerate(VIRTUAL):
        virtual += [f"segment {name} {kind} virtual{k}", "origin 0 0 0 0 0 0",
                    "axis {} {} {}".format(*axis), "inertial 0 0 0 0 0 0 0 0 0 0 0 0 0"]
    return "\n".join(lines[:at] + virtual + lines[at:]) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lbrm", required=True)
    ap.add_argument("--kdl", required=True)
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--keep")
    args = ap.parse_args()
    rng = np.random.default_rng(7)
    failures = 0
    work = args.keep or tempfile.mkdtemp(prefix="chain_dynamics_")
    os.makedirs(work, exist_ok=True)
    sys.path.insert(0, os.path.join(ROOT, "tests", "sim"))
    from run_sim import read_mat  # lbrm's MAT v4 layout

    for robot in ROBOTS:
        name = os.path.basename(robot)
        path = os.path.join(ROOT, "examples", robot + ".lbr")
        d = json.loads(run([args.lbrm, "export", path, "--format", "ik-json"]))
        n = d["n"]
        urdf = os.path.join(work, name + ".urdf")
        run([args.lbrm, "export", path, "--format", "urdf", "-o", urdf])
        chain = run([sys.executable, os.path.join(HERE, "urdf_chain.py"), urdf, "--chain", "-"])
        chain_file = os.path.join(work, name + "_virtual_base.chain")
        with open(chain_file, "w", encoding="utf-8") as f:
            f.write(with_virtual_base(chain))
        q0, qd0, qdd0 = rng.uniform(-1.5, 1.5, n), rng.uniform(-2, 2, n), rng.uniform(-5, 5, n)
        model = os.path.join(work, name + "_dynamics.lbr")
        with open(model, "w", encoding="utf-8") as f:
            f.write(check_model(d, q0, qd0, qdd0))
        result = os.path.join(work, name + "_dynamics.mat")
        run([args.lbrm, "run", model, "--stop-time", "1", "--intervals", str(len(TIMES) - 1),
             "-o", result])
        res = read_mat(result)
        t = res["time"]
        rows = []
        for tk in TIMES:
            q = q0 + qd0 * tk + qdd0 * tk ** 2 / 2
            qd = qd0 + qdd0 * tk
            rows.append(" ".join(repr(v) for v in np.concatenate(
                [np.zeros(6), q, np.zeros(6), qd, np.zeros(6), qdd0])))
        kdl = np.array([[float(v) for v in line.split()] for line in
                        run([args.kdl, chain_file], input="\n".join(rows) + "\n").splitlines()])
        worst, largest = 0.0, 0.0
        for k, tk in enumerate(TIMES):
            row = int(np.argmin(abs(t - tk)))
            ours = np.array([res[f"arm.tau[{i + 1}]"][row] for i in range(n)] +
                            [res[f"arm.F_0[{i + 1}]"][row] for i in range(6)])
            theirs = np.concatenate([kdl[k, 6:], -kdl[k, :6]])
            err = np.max(np.abs(ours - theirs) / np.maximum(1, np.abs(theirs)))
            worst = max(worst, err)
            largest = max(largest, np.max(np.abs(theirs[n:])))
        ok = worst <= args.tol
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {len(TIMES)} states, worst relative error of "
              f"tau and F_0 against KDL {worst:.2e} (tolerance {args.tol:g}; KDL's largest |F_0| "
              f"component {largest:.3g})")
    if failures:
        sys.exit(f"{failures} robot(s) disagree with KDL")


if __name__ == "__main__":
    main()
