#!/usr/bin/env python3
"""`lbrm import` of a URDF robot against Orocos KDL built from the same file.

For one URDF (and its tip link):
  1. `lbrm import` of the file as it is succeeds, with the L074 warning exactly when a body of
     the arm (a joint's child link with the links fixed to it) has no mass; then links without
     <inertial> get a synthetic one (urdf_chain.py's --fill-inertia rule, written into a copy
     of the URDF), since a massless arm cannot be simulated, and that copy is what the rest
     uses;
  2. the written model passes `lbrm check`;
  3. forward kinematics of the imported RobotDescription (urdf_import_fk) against KDL's
     ChainFkSolverPos_recursive on urdf_chain.py's chain file (kdl_forward_kinematics) at 100
     random joint vectors within the limits: every joint frame's origin and the flange pose,
     position error <= 1e-12 m, rotation error max |R1 - R2| <= 1e-12;
  4. the description written back as URDF (urdf_export) and read by urdf_chain.py into KDL:
     its flange pose at the same joint vectors against the original KDL chain's, to 1e-12,
     and its inverse dynamics (kdl_inverse_dynamics: recursive Newton-Euler with gravity) at
     random q, qd, qdd against the original's, to 1e-11 relative: the mass properties as
     imported (fixed links merged, inertias turned into the joint frames) are the URDF's;
  5. `lbrm fk` on the written model (the description read back from its parameters) against
     KDL at 10 of the joint vectors, to 1e-12;
  6. the model itself: `lbrm run` for a nanosecond with q_start set, the flange frame
     (arm.frame_b.r_0, arm.frame_b.R.T) of the first result row, which the Mechanics equations
     compute, against KDL at q_start to 1e-9, for a few of the joint vectors.

Usage: test_urdf_import.py --lbrm LBRM --kdl-fk KDL_FK --kdl-id KDL_ID --import-fk IMPORT_FK
                           --urdf URDF [--tip LINK] --workdir DIR [--runs N]
"""
import argparse
import csv
import math
import os
import random
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import urdf_chain  # noqa: E402

FK_TOL = 1e-12
MODEL_TOL = 1e-9


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def fill_inertials(urdf, out, links, seed):
    """A copy of urdf in which the given links without <inertial> get a synthetic one."""
    tree = ET.parse(urdf)
    filled = []
    for link in tree.getroot().findall("link"):
        if link.get("name") in links and link.find("inertial") is None:
            i = urdf_chain._synthetic_inertial(seed, link.get("name"))
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "origin", xyz=" ".join(map(repr, i["xyz"])),
                          rpy=" ".join(map(repr, i["rpy"])))
            ET.SubElement(inertial, "mass", value=repr(i["mass"]))
            ET.SubElement(inertial, "inertia", **{k: repr(v) for k, v in zip(
                ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), i["inertia"])})
            filled.append(link.get("name"))
    tree.write(out)
    return filled


def rows_of(text):
    return [list(map(float, line.split())) for line in text.splitlines() if line.strip()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lbrm", required=True)
    ap.add_argument("--kdl-fk", required=True)
    ap.add_argument("--kdl-id", required=True)
    ap.add_argument("--import-fk", required=True)
    ap.add_argument("--urdf", required=True)
    ap.add_argument("--tip")
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(args.urdf))[0]
    model = urdf_chain.class_name("Imported_" + stem)
    lbr = os.path.join(args.workdir, model + ".lbr")
    tip = ["--tip", args.tip] if args.tip else []

    # 1. the file as it is, then with inertials where it has none
    chain = urdf_chain.read_chain(args.urdf, tip=args.tip)
    massless = [s["child"] for s in chain["segments"] if s["inertial"]["mass"] == 0]
    # the bodies of the arm: each movable joint's child with the links fixed to it
    bodies = []
    for s in chain["segments"]:
        if s["type"] in urdf_chain.MOVABLE:
            bodies.append(0.0)
        if bodies:
            bodies[-1] += s["inertial"]["mass"]
    warn = any(m == 0 for m in bodies)
    p = run([args.lbrm, "import", args.urdf, *tip, "-o", lbr])
    if p.returncode != 0:
        fail(f"lbrm import {args.urdf}: exit {p.returncode}\n{p.stderr}")
    if warn != ("[L074]" in p.stderr):
        fail(f"bodies' masses {bodies}: expected {'an' if warn else 'no'} L074 warning:\n"
             f"{p.stderr}")
    urdf = args.urdf
    if warn:
        urdf = os.path.join(args.workdir, stem + "_filled.urdf")
        fill_inertials(args.urdf, urdf, set(massless), "urdf_import")
        chain = urdf_chain.read_chain(urdf, tip=args.tip)
        p = run([args.lbrm, "import", urdf, *tip, "-o", lbr])
        if p.returncode != 0 or p.stderr:
            fail(f"lbrm import {urdf}: exit {p.returncode}\n{p.stderr}")
    print(f"{stem}: {urdf_chain.dof(chain)} joints, {chain['base']} -> {chain['tip']}"
          f"{', synthetic inertials for ' + str(len(massless)) + ' links' if warn else ''}")

    # 2. the model checks
    p = run([args.lbrm, "check", lbr])
    if p.returncode != 0:
        fail(f"lbrm check {lbr}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")

    # 3. forward kinematics against KDL
    chain_path = os.path.join(args.workdir, stem + ".chain")
    with open(chain_path, "w", encoding="utf-8") as f:
        f.write(urdf_chain.chain_text(chain))
    rng = random.Random(8)
    limits = [s.get("limit", [-math.pi, math.pi]) for s in chain["segments"]
              if s["type"] in urdf_chain.MOVABLE]
    qs = [[rng.uniform(lo, hi) for lo, hi in limits] for _ in range(100)]
    rows_path = os.path.join(args.workdir, stem + ".q")
    with open(rows_path, "w", encoding="utf-8") as f:
        f.write("".join(" ".join(map(repr, q)) + "\n" for q in qs))
    kdl = run([args.kdl_fk, chain_path, rows_path])
    exported = os.path.join(args.workdir, stem + "_exported.urdf")
    ours = run([args.import_fk, urdf, *tip, "--export-urdf", exported, rows_path])
    for name, p in (("kdl_forward_kinematics", kdl), ("urdf_import_fk", ours)):
        if p.returncode != 0:
            fail(f"{name}: exit {p.returncode}\n{p.stderr}")
    kdl_rows, our_rows = rows_of(kdl.stdout), rows_of(ours.stdout)
    n = len(limits)
    if len(kdl_rows) != len(qs) or len(our_rows) != len(qs) or any(
            len(r) != 3 * n + 12 for r in kdl_rows + our_rows):
        fail(f"expected {len(qs)} rows of {3 * n + 12} numbers from both")
    a, b = np.array(kdl_rows), np.array(our_rows)
    position = np.abs(a[:, :3 * n + 3] - b[:, :3 * n + 3]).max()
    rotation = np.abs(a[:, 3 * n + 3:] - b[:, 3 * n + 3:]).max()
    print(f"{stem}: FK against KDL at {len(qs)} joint vectors: max position error {position:.3g} m "
          f"(every joint frame and the flange), max rotation error {rotation:.3g}")
    if not (position <= FK_TOL and rotation <= FK_TOL):
        fail(f"FK differs from KDL by more than {FK_TOL}")

    # 4. the exported URDF, read independently
    chain_back = urdf_chain.read_chain(exported, base="base_link", tip="flange")
    back_path = os.path.join(args.workdir, stem + "_exported.chain")
    with open(back_path, "w", encoding="utf-8") as f:
        f.write(urdf_chain.chain_text(chain_back))
    back = run([args.kdl_fk, back_path, rows_path])
    if back.returncode != 0:
        fail(f"kdl_forward_kinematics on the exported URDF: exit {back.returncode}\n{back.stderr}")
    c = np.array(rows_of(back.stdout))
    if c.shape != a.shape:
        fail(f"the exported URDF gives rows of shape {c.shape}, the original {a.shape}")
    export_error = np.abs(c[:, 3 * n:] - a[:, 3 * n:]).max()
    joints_error = np.abs(c[:, :3 * n] - a[:, :3 * n]).max()
    print(f"{stem}: exported URDF in KDL against the original: max flange error {export_error:.3g}, "
          f"max joint origin error {joints_error:.3g}")
    if not (export_error <= FK_TOL and joints_error <= FK_TOL):
        fail(f"the exported URDF differs from the original by more than {FK_TOL}")

    id_rows = [q + [rng.uniform(-1, 1) for _ in range(2 * n)] for q in qs]
    id_path = os.path.join(args.workdir, stem + ".qqdqdd")
    with open(id_path, "w", encoding="utf-8") as f:
        f.write("".join(" ".join(map(repr, r)) + "\n" for r in id_rows))
    tau = [run([args.kdl_id, path, id_path]) for path in (chain_path, back_path)]
    for p in tau:
        if p.returncode != 0:
            fail(f"kdl_inverse_dynamics: exit {p.returncode}\n{p.stderr}")
    t_orig, t_back = np.array(rows_of(tau[0].stdout)), np.array(rows_of(tau[1].stdout))
    if t_orig.shape != (len(qs), n) or t_back.shape != t_orig.shape:
        fail(f"inverse dynamics rows of shapes {t_orig.shape}, {t_back.shape}")
    scale = max(1.0, np.abs(t_orig).max())
    tau_error = np.abs(t_orig - t_back).max()
    print(f"{stem}: inverse dynamics (KDL) of the exported URDF against the original: max torque "
          f"error {tau_error:.3g} N.m (largest torque {scale:.3g} N.m)")
    if not tau_error <= 1e-11 * scale:
        fail("the exported URDF's mass properties differ from the original's")

    # 5. lbrm fk on the written model
    fk_error = 0.0
    for k in range(10):
        p = run([args.lbrm, "fk", lbr, "--q", ",".join(map(repr, qs[k]))])
        if p.returncode != 0:
            fail(f"lbrm fk {lbr}: exit {p.returncode}\n{p.stderr}")
        values = {}
        for line in p.stdout.splitlines():
            label, _, numbers = line.partition(":")
            if label.startswith("flange "):
                values[label] = list(map(float, numbers.split()))
        try:
            pose = values["flange position"] + sum(
                (values[f"flange rotation row {i}"] for i in (1, 2, 3)), [])
        except KeyError as e:
            fail(f"lbrm fk printed no {e}:\n{p.stdout}")
        fk_error = max(fk_error, np.abs(np.array(pose) - a[k, 3 * n:]).max())
    print(f"{stem}: lbrm fk of the written model against KDL at 10 joint vectors: max error "
          f"{fk_error:.3g}")
    if not fk_error <= FK_TOL:
        fail(f"lbrm fk differs from KDL by more than {FK_TOL}")

    # 6. the model's own equations at t = 0
    worst = 0.0
    for k in range(args.runs):
        q = qs[k]
        csv_path = os.path.join(args.workdir, f"{stem}_run{k}.csv")
        cmd = [args.lbrm, "run", lbr, "--stop-time", "1e-9", "--intervals", "1", "-o", csv_path,
               "--output-variable", r"arm\.frame_b\.(r_0|R\.T)\[.*"]
        for i, v in enumerate(q, start=1):
            cmd += ["--start-value", f"q_start[{i}]={v!r}"]
        p = run(cmd)
        if p.returncode != 0:
            fail(f"lbrm run {lbr} (q = {q}): exit {p.returncode}\n{p.stdout}\n{p.stderr}")
        with open(csv_path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader)
            first = dict(zip(header, map(float, next(reader))))
        r0 = np.array([first[f"arm.frame_b.r_0[{i}]"] for i in (1, 2, 3)])
        T = np.array([[first[f"arm.frame_b.R.T[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
        ref = a[k, 3 * n:]
        err = max(np.abs(r0 - ref[:3]).max(), np.abs(T.T - ref[3:].reshape(3, 3)).max())
        worst = max(worst, err)
    print(f"{stem}: the model's flange (lbrm run, first row) against KDL at {args.runs} joint "
          f"vectors: max error {worst:.3g}")
    if not worst <= MODEL_TOL:
        fail(f"the model's flange differs from KDL by more than {MODEL_TOL}")
    print("ok")


if __name__ == "__main__":
    main()
