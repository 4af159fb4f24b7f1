#!/usr/bin/env python3
"""Inverse dynamics of real 7-DOF arms, lbrm against Orocos KDL (ctest robot.inverse_dynamics).

For random joint states (q, qd, qdd) with a fixed seed, each URDF chain (urdf_chain.py) is
turned into an lbr model whose joints follow q + qd*time + qdd*time^2/2, driven by torque
sources whose inputs are left free; `lbrm run` to 1 ms gives the drives' torques at t = 0,
which must equal KDL's recursive Newton-Euler torques (kdl_inverse_dynamics) to
|lbrm - kdl| <= TOL * max(1, |kdl|). The tip frame of the model (the last frame's r_0 and the
orientation R.T, world to tip) is compared with KDL's forward kinematics the same way.

A second, lbrm-independent half checks the data the lbr emitter writes: a small numpy
Newton-Euler on exactly that data (origins as rpy rotation matrices, link inertias rotated into
the link frame in Python) must give KDL's torques too, so a disagreement of the first half
points at lbrm, not at the conversion. While stdlib/Lbrm/Mechanics does not exist the first
half is skipped (said on stdout).

known_failures.txt lists `ROBOT CHECK` pairs (CHECK: lbrm, tip, numpy) whose expectation is right
and lbrm not yet: their failures are printed as XFAIL and not counted, and a listed pair that
passes on every sample fails the test until it is taken off the list.

Usage: test_inverse_dynamics.py --kdl PATH [--lbrm PATH] [--samples N] [--seed S] [--tol TOL]
                                [--keep DIR]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import urdf_chain  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
ROBOTS = os.path.normpath(os.path.join(ROOT, "..", "shared", "robots"))
GRAVITY = np.array([0.0, 0.0, -9.81])

# (label, URDF, tip link, synthetic inertia seed for links without <inertial>)
CASES = [
    ("iiwa14", "lbr_iiwa_14_r820.urdf", "tool0", "1"),
    ("iiwa14_link7", "lbr_iiwa_14_r820.urdf", "link_7", "1"),
    ("gen3", "kinova_gen3_7dof_GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf", "end_effector_link",
     None),
]

sys.path.insert(0, os.path.join(ROOT, "tests", "sim"))
from run_sim import read_mat  # noqa: E402  (lbrm's MAT v4 layout, read with scipy)


def axis_rotation(axis, angle):
    """Rotation by angle about the unit vector axis (Rodrigues)."""
    k = np.asarray(axis) / np.linalg.norm(axis)
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * skew + (1 - np.cos(angle)) * skew @ skew


def numpy_rnea(chain, q, qd, qdd, gravity=GRAVITY):
    """Joint torques by Newton-Euler on the lbr emitter's data, in link frames (Craig's form)."""
    links = []  # per segment: rotation parent->link, origin in parent, axis or None
    w, wd, a = np.zeros(3), np.zeros(3), -gravity  # base: free fall as an upward acceleration
    k = 0
    forces = []
    for s in chain["segments"]:
        if s["type"] == "prismatic":
            raise urdf_chain.ChainError("prismatic joints are not in numpy_rnea")
        rotation = urdf_chain.rpy_matrix(*s["rpy"])
        axis = None
        if s["type"] in urdf_chain.MOVABLE:
            axis = np.asarray(s["axis"]) / np.linalg.norm(s["axis"])
            rotation = rotation @ axis_rotation(axis, q[k])
        p = np.asarray(s["xyz"])
        a = rotation.T @ (a + np.cross(wd, p) + np.cross(w, np.cross(w, p)))
        w_parent = rotation.T @ w
        wd = rotation.T @ wd
        w = w_parent
        if axis is not None:
            wd = wd + np.cross(w_parent, axis * qd[k]) + axis * qdd[k]
            w = w + axis * qd[k]
            k += 1
        r_cm, inertia = urdf_chain.link_frame_inertia(s["inertial"])
        r_cm = np.asarray(r_cm)
        mass = s["inertial"]["mass"]
        force = mass * (a + np.cross(wd, r_cm) + np.cross(w, np.cross(w, r_cm)))
        moment = inertia @ wd + np.cross(w, inertia @ w)
        links.append((rotation, p, axis))
        forces.append((force, moment, r_cm))
    tau = []
    f, n = np.zeros(3), np.zeros(3)
    child = None  # (rotation, p) of the next segment
    for (rotation, p, axis), (force, moment, r_cm) in zip(reversed(links), reversed(forces)):
        if child is None:
            f_child, n_child = np.zeros(3), np.zeros(3)
        else:
            rc, pc = child
            f_child, n_child = rc @ f, rc @ n + np.cross(pc, rc @ f)
        f = force + f_child
        n = moment + np.cross(r_cm, force) + n_child
        if axis is not None:
            tau.append(float(n @ axis))
        child = (rotation, p)
    return np.array(tau[::-1])


def within(a, b, tol):
    """(ok, worst relative error) of |a - b| <= tol * max(1, |b|), elementwise."""
    err = np.abs(np.asarray(a) - np.asarray(b)) / np.maximum(1.0, np.abs(b))
    return bool(np.all(err <= tol)), float(np.max(err))


def sample_states(chain, rng, count):
    """count rows (q, qd, qdd): q uniform within the limits (continuous joints: +-pi)."""
    rows = []
    movable = [s for s in chain["segments"] if s["type"] in urdf_chain.MOVABLE]
    for _ in range(count):
        q = [rng.uniform(*s.get("limit", (-np.pi, np.pi))) for s in movable]
        qd = list(rng.uniform(-1.5, 1.5, len(movable)))
        qdd = list(rng.uniform(-3.0, 3.0, len(movable)))
        rows.append((q, qd, qdd))
    return rows


def kdl(kdl_path, chain_file, rows, *flags):
    text = "".join(" ".join(repr(float(v)) for v in sum(map(list, row), [])) + "\n"
                   for row in rows)
    out = subprocess.run([kdl_path, chain_file, *flags], input=text, capture_output=True,
                         text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"kdl_inverse_dynamics failed ({out.returncode}): {out.stderr}")
    return [np.array([float(v) for v in line.split()]) for line in out.stdout.splitlines()]


def lbrm_torques(lbrm, chain, row, workdir, label, index):
    """(torques at t = 0, tip frame at t = 0 as x y z and R.T row by row) of the
    prescribed-motion model."""
    name = f"{label.capitalize()}Id{index}"
    model = os.path.join(workdir, name + ".lbr")
    mat = os.path.join(workdir, name + ".mat")
    with open(model, "w", encoding="utf-8") as f:
        f.write(urdf_chain.lbr_model(chain, name, prescribed=row))
    n = len(row[0])
    last = chain["segments"][-1]
    frame = (f"joint{n}" if last["type"] in urdf_chain.MOVABLE
             else f"origin{len(chain['segments'])}") + ".frame_b"
    cmd = [lbrm, "run", model, "--stop-time", "1e-3", "--intervals", "1", "-o", mat,
           "--output-variable", r"drive[0-9]+\.tau",
           "--output-variable", re.escape(frame) + r"\.(r_0|R\.T)\[.*"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {out.returncode}\n{out.stderr}{out.stdout}")
    signals = read_mat(mat)
    tau = np.array([signals[f"drive{k}.tau"][0] for k in range(1, n + 1)])
    names = ([f"{frame}.r_0[{i}]" for i in (1, 2, 3)] +
             [f"{frame}.R.T[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)])
    missing = [v for v in names if v not in signals]
    if missing:
        raise RuntimeError(f"{mat}: no {', '.join(missing)}")
    return tau, np.array([signals[v][0] for v in names])


def known_failures():
    path = os.path.join(HERE, "known_failures.txt")
    pairs = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            fields = line.split("#", 1)[0].split()
            if fields:
                pairs.add(tuple(fields[:2]))
    return pairs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kdl", required=True, help="the kdl_inverse_dynamics program")
    ap.add_argument("--lbrm", help="the lbrm program (the lbr half is skipped without it)")
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--seed", type=int, default=20260613)
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--keep", metavar="DIR", help="keep the generated files in DIR")
    args = ap.parse_args()

    mechanics = os.path.isdir(os.path.join(ROOT, "stdlib", "Lbrm", "Mechanics"))
    run_lbrm = bool(args.lbrm) and mechanics
    if not run_lbrm:
        why = "no --lbrm" if not args.lbrm else "stdlib/Lbrm/Mechanics does not exist yet"
        print(f"lbr half skipped: {why}")
    rng = np.random.default_rng(args.seed)
    passed = failed = 0
    known = known_failures()
    workdir = args.keep or tempfile.mkdtemp(prefix="lbrm_robot_")
    os.makedirs(workdir, exist_ok=True)
    for label, urdf, tip, fill in CASES:
        chain = urdf_chain.read_chain(os.path.join(ROBOTS, urdf), tip=tip, fill_inertia=fill)
        chain_file = os.path.join(workdir, label + ".chain")
        with open(chain_file, "w", encoding="utf-8") as f:
            f.write(urdf_chain.chain_text(chain))
        rows = sample_states(chain, rng, args.samples)
        ref = kdl(args.kdl, chain_file, rows)
        ref_tip = kdl(args.kdl, chain_file, rows, "--fk")
        worst = {"numpy": 0.0, "lbrm": 0.0, "tip": 0.0}
        xfailed = {}
        for index, (row, tau_kdl, tip_kdl) in enumerate(zip(rows, ref, ref_tip)):
            checks = [("numpy", numpy_rnea(chain, *row), tau_kdl)]
            if run_lbrm:
                try:
                    tau, tip_lbrm = lbrm_torques(args.lbrm, chain, row, workdir, label, index)
                except RuntimeError as e:
                    print(f"FAIL {label}[{index}] lbrm: {e}")
                    failed += 1
                    continue
                checks.append(("lbrm", tau, tau_kdl))
                # KDL gives the rotation tip -> base, R.T is its transpose
                kdl_T = tip_kdl[3:].reshape(3, 3).T.ravel()
                checks.append(("tip", tip_lbrm, np.concatenate([tip_kdl[:3], kdl_T])))
            for what, got, want in checks:
                ok, err = within(got, want, args.tol)
                worst[what] = max(worst[what], err)
                if (label, what) in known:
                    xfailed[what] = xfailed.get(what, 0) + (not ok)
                    if not ok:
                        print(f"XFAIL {label}[{index}] {what}: worst relative error {err:.3g}")
                elif ok:
                    passed += 1
                else:
                    failed += 1
                    print(f"FAIL {label}[{index}] {what}: worst relative error {err:.3g} > "
                          f"{args.tol:g}\n  got  {list(got)}\n  want {list(want)}")
        for what, count in xfailed.items():
            if count == 0:
                failed += 1
                print(f"XPASS {label} {what}: passes on every sample; take it off "
                      "tests/robot/known_failures.txt")
        print(f"{label}: {len(rows)} samples; worst relative error vs KDL: numpy "
              f"{worst['numpy']:.2g}" + (f", lbrm {worst['lbrm']:.2g}, tip {worst['tip']:.2g}"
                                          if run_lbrm else ""))
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
