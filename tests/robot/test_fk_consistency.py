#!/usr/bin/env python3
"""Forward kinematics of a robot model, six ways that must agree to 1e-12 for random joint
angles: (1) the model itself: its Mechanics equations at t = 0, simulated through `lbrm repl`
with `set arm.q_start = {...}`, frame_b relative to frame_a; (2) `lbrm fk`; the exports, each
composed here with numpy: (3) the IK table `lbrm export --format ik-json`, (4) `--format
ik-csv`, (5) `--format urdf` (joint origins xyz/rpy and axes, fixed joints to the flange), and
(6) the node transforms of `--format gltf --q ...` (translation and quaternion per node, from
frame_a down to the flange's node).

usage: test_fk_consistency.py LBRM MODEL.lbr [--samples N] [--seed S] [--tolerance TOL]"""
import argparse
import csv
import io
import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np


def run(cmd, stdin=None):
    r = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        sys.exit(f"`{' '.join(cmd)}` failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r.stdout


def rot_z(q):
    c, s = np.cos(q), np.sin(q)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def compose(base_r, base_R, joints, q):
    """The flange pose from a description table: base, then per joint Rz(q) and (r, R)."""
    R, p = np.array(base_R), np.array(base_r)
    for (kind, r, Rj), qi in zip(joints, q):
        if kind == "revolute":
            R = R @ rot_z(qi)
        else:
            p = p + R @ np.array([0, 0, qi])
        p = p + R @ np.array(r)
        R = R @ np.array(Rj)
    return p, R


def table_from_json(text):
    t = json.loads(text)
    joints = [(j["type"], j["r"], j["R"]) for j in t["joints"]]
    limits = [(j["limits"].get("q_min", -np.pi), j["limits"].get("q_max", np.pi))
              for j in t["joints"]]
    return t["base"]["r"], t["base"]["R"], joints, limits, t["arm"]


def table_from_csv(text):
    rows = list(csv.DictReader(io.StringIO(text)))
    geometry = lambda row: ([float(row[f"r_{a}"]) for a in "xyz"],
                            [[float(row[f"R_{a}{b}"]) for b in "123"] for a in "123"])
    base_r, base_R = geometry(rows[0])
    joints = [(row["type"],) + geometry(row) for row in rows[1:]]
    return base_r, base_R, joints


def rpy_matrix(rpy):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_rotation(axis, angle):
    a = np.array(axis) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def urdf_chain(text):
    """The joints from the root link to the leaf: (type, origin p, origin R, axis)."""
    root = ET.fromstring(text)
    by_parent = {}
    children = set()
    for j in root.findall("joint"):
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        by_parent.setdefault(parent, []).append(j)
        children.add(child)
    link = next(l.get("name") for l in root.findall("link") if l.get("name") not in children)
    chain = []
    while link in by_parent:
        (j,) = by_parent[link]  # a serial chain: one joint below each link
        o = j.find("origin")
        xyz = [float(x) for x in o.get("xyz", "0 0 0").split()]
        rpy = [float(x) for x in o.get("rpy", "0 0 0").split()]
        axis = j.find("axis")
        chain.append((j.get("type"), np.array(xyz), rpy_matrix(rpy),
                      [float(x) for x in axis.get("xyz").split()] if axis is not None else None))
        link = j.find("child").get("link")
    return chain


def urdf_fk(chain, q):
    R, p, k = np.eye(3), np.zeros(3), 0
    for kind, xyz, Ro, axis in chain:
        p, R = p + R @ xyz, R @ Ro
        if kind in ("revolute", "continuous"):
            R, k = R @ axis_rotation(axis, q[k]), k + 1
        elif kind == "prismatic":
            p, k = p + R @ (np.array(axis) * q[k]), k + 1
    return p, R


def quaternion_matrix(x, y, z, w):
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def gltf_fk(text, n):
    """The flange's node (`joint<n>_link`) in the frame of node `frame_a`."""
    nodes = json.loads(text)["nodes"]
    index = {node.get("name"): i for i, node in enumerate(nodes)}
    parent = {c: i for i, node in enumerate(nodes) for c in node.get("children", [])}
    path, at = [], index[f"joint{n}_link"]
    while at != index["frame_a"]:
        path.append(nodes[at])
        at = parent[at]
    R, p = np.eye(3), np.zeros(3)
    for node in reversed(path):
        if "matrix" in node:
            m = np.array(node["matrix"]).reshape(4, 4).T
            Rn, pn = m[:3, :3], m[:3, 3]
        else:
            Rn = quaternion_matrix(*node.get("rotation", [0, 0, 0, 1]))
            pn = np.array(node.get("translation", [0, 0, 0]))
        p, R = p + R @ pn, R @ Rn
    return p, R


def lbrm_fk(lbrm, model, q):
    out = run([lbrm, "fk", model, "--q", ",".join(repr(float(x)) for x in q)])
    values = {}
    for line in out.splitlines():
        if line.startswith("flange "):
            key, _, nums = line.partition(": ")
            values[key] = [float(x) for x in nums.split()]
    p = np.array(values["flange position"])
    R = np.array([values[f"flange rotation row {i}"] for i in (1, 2, 3)])
    return p, R


def model_fk(lbrm, model, arm, q):
    """frame_b relative to frame_a in the simulated model at t = 0."""
    names = [f"{arm}.frame_{f}.r_0[{i}]" for f in "ab" for i in (1, 2, 3)]
    names += [f"{arm}.frame_{f}.R.T[{i},{j}]" for f in "ab" for i in (1, 2, 3) for j in (1, 2, 3)]
    script = (f"load \"{model}\"\n"
              f"set {arm}.q_start = {{{', '.join(repr(float(x)) for x in q)}}}\n"
              "simulate --stop-time 1e-6 --intervals 1\n"
              f"print {' '.join(names)} at 0\n")
    out = run([lbrm, "repl"], stdin=script)
    v = {}
    for line in out.splitlines():
        name, eq, value = line.partition(" = ")
        if eq and name.strip() in names:
            v[name.strip()] = float(value)
    missing = [n for n in names if n not in v]
    if missing:
        sys.exit(f"the REPL printed no value for {missing[:3]}...:\n{out}")
    r = {f: np.array([v[f"{arm}.frame_{f}.r_0[{i}]"] for i in (1, 2, 3)]) for f in "ab"}
    T = {f: np.array([[v[f"{arm}.frame_{f}.R.T[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
         for f in "ab"}
    # T maps world to frame coordinates: the frame's axes are the rows of T
    return T["a"] @ (r["b"] - r["a"]), T["a"] @ T["b"].T


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lbrm")
    ap.add_argument("model")
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tolerance", type=float, default=1e-12)
    a = ap.parse_args()
    base_r, base_R, joints, limits, arm = table_from_json(
        run([a.lbrm, "export", a.model, "--format", "ik-json"]))
    csv_table = table_from_csv(run([a.lbrm, "export", a.model, "--format", "ik-csv"]))
    urdf = urdf_chain(run([a.lbrm, "export", a.model, "--format", "urdf"]))
    rng = np.random.default_rng(a.seed)
    worst = {"model": 0.0, "ik-json": 0.0, "ik-csv": 0.0, "urdf": 0.0, "gltf": 0.0}
    samples = [np.zeros(len(joints))] + [
        np.array([rng.uniform(lo, hi) for lo, hi in limits]) for _ in range(a.samples)]
    for q in samples:
        p_fk, R_fk = lbrm_fk(a.lbrm, a.model, q)
        gltf = run([a.lbrm, "export", a.model, "--format", "gltf", "--q",
                    ",".join(repr(float(x)) for x in q)])
        for name, (p, R) in [("model", model_fk(a.lbrm, a.model, arm, q)),
                             ("ik-json", compose(base_r, base_R, joints, q)),
                             ("ik-csv", compose(*csv_table, q)),
                             ("urdf", urdf_fk(urdf, q)),
                             ("gltf", gltf_fk(gltf, len(joints)))]:
            err = max(np.abs(p - p_fk).max(), np.abs(R - R_fk).max())
            worst[name] = max(worst[name], err)
    print(f"{a.model}: {len(samples)} joint vectors, largest difference from `lbrm fk`: " +
          ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
    bad = {k: v for k, v in worst.items() if not v <= a.tolerance}
    if bad:
        sys.exit(f"FAIL: above {a.tolerance}: {bad}")


if __name__ == "__main__":
    main()
