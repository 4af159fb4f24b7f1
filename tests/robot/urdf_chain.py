#!/usr/bin/env python3
"""The serial chain of a URDF robot, from a base link to a tip link, as data for the robot
cross-checks: a plain text chain file that the C++ programs read (kdl_inverse_dynamics,
robot_dynamics_peer) and an lbr model built from Lbrm.Mechanics.

A chain is a list of segments, one per URDF joint on the path base -> tip. A segment holds the
joint (name, type, origin xyz/rpy in the parent link's frame, axis in the joint frame, limits)
and the child link's inertial (origin xyz/rpy in the link frame, mass, inertia about the centre
of mass in the inertial frame). Both are kept as the URDF states them; each consumer applies the
rpy rotations itself, so the C++ side (KDL, Eigen) and the lbr side (rotated here with numpy)
do not share that code.

Chain file, one record a line, `#` starts a comment:

    chain NAME BASE TIP
    segment JOINT TYPE CHILD          TYPE: revolute, continuous, prismatic, fixed
    origin X Y Z ROLL PITCH YAW       the joint frame in the parent link frame (m, rad)
    axis AX AY AZ                     in the joint frame (movable joints)
    limit LOWER UPPER                 (revolute, prismatic)
    inertial X Y Z ROLL PITCH YAW M IXX IXY IXZ IYY IYZ IZZ

Numbers are written as the shortest text that reads back as the same double. A link without an
<inertial> has mass 0; `--fill-inertia SEED` gives such links a synthetic inertial instead
(random but reproducible, principal moments of a box, rotated by a random rpy), since the iiwa
and Panda descriptions carry no mass data.

Usage: urdf_chain.py URDF [--base LINK] [--tip LINK] [--fill-inertia SEED]
                          [--chain FILE] [--lbr FILE [--class NAME]]
"""
import argparse
import math
import random
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np

MOVABLE = ("revolute", "continuous", "prismatic")


class ChainError(Exception):
    pass


def _floats(text, count, what):
    values = [float(v) for v in (text or "").split()] if text is not None else [0.0] * count
    if len(values) != count:
        raise ChainError(f"{what}: expected {count} numbers, got `{text}`")
    return values


def _origin(element, what):
    """(xyz, rpy) of an <origin> child of element (zeros when absent)."""
    origin = element.find("origin")
    if origin is None:
        return [0.0] * 3, [0.0] * 3
    return (_floats(origin.get("xyz", "0 0 0"), 3, what + " origin xyz"),
            _floats(origin.get("rpy", "0 0 0"), 3, what + " origin rpy"))


def _inertial(link):
    """The link's inertial as a dict, or None when the URDF gives none."""
    inertial = link.find("inertial")
    if inertial is None:
        return None
    name = link.get("name")
    xyz, rpy = _origin(inertial, f"link `{name}` inertial")
    mass = inertial.find("mass")
    inertia = inertial.find("inertia")
    if mass is None or inertia is None:
        raise ChainError(f"link `{name}`: <inertial> without <mass> or <inertia>")
    tensor = [float(inertia.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")]
    return {"xyz": xyz, "rpy": rpy, "mass": float(mass.get("value")), "inertia": tensor}


def _synthetic_inertial(seed, link_name):
    """A plausible inertial for a link without one: a box of random size and density."""
    rng = random.Random(f"{seed}:{link_name}")
    a, b, c = (rng.uniform(0.05, 0.3) for _ in range(3))
    mass = rng.uniform(0.5, 4.0)
    return {"xyz": [rng.uniform(-0.1, 0.1) for _ in range(3)],
            "rpy": [rng.uniform(-math.pi, math.pi) for _ in range(3)],
            "mass": mass,
            "inertia": [mass * (b * b + c * c) / 12, 0.0, 0.0,
                        mass * (a * a + c * c) / 12, 0.0, mass * (a * a + b * b) / 12]}


def _link_of(joint, tag, path):
    """The link named by a joint's <parent> or <child>."""
    element = joint.find(tag)
    if element is None or element.get("link") is None:
        raise ChainError(f"{path}: joint `{joint.get('name')}` without <{tag} link=...>")
    return element.get("link")


def read_chain(path, base=None, tip=None, fill_inertia=None):
    """The chain base -> tip of the URDF at path: {name, base, tip, segments}."""
    try:
        robot = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise ChainError(f"{path}: {e}")
    links = {link.get("name"): link for link in robot.findall("link")}
    parent_joint = {}  # child link -> joint element
    for joint in robot.findall("joint"):
        child = _link_of(joint, "child", path)
        if child in parent_joint:
            raise ChainError(f"{path}: link `{child}` has two parent joints (not a tree)")
        parent_joint[child] = joint
    roots = [name for name in links if name not in parent_joint]
    if base is None:
        if len(roots) != 1:
            raise ChainError(f"{path}: {len(roots)} root links; name one with --base")
        base = roots[0]
    if tip is None:
        parents = {_link_of(j, "parent", path) for j in parent_joint.values()}
        leaves = sorted(name for name in links if name not in parents)
        if len(leaves) != 1:
            raise ChainError(f"{path}: several leaf links ({', '.join(leaves)}); name one with --tip")
        tip = leaves[0]
    for name in (base, tip):
        if name not in links:
            raise ChainError(f"{path}: no link `{name}`")
    joints = []
    link = tip
    while link != base:
        if link not in parent_joint:
            raise ChainError(f"{path}: `{tip}` is not below `{base}`")
        joints.append(parent_joint[link])
        link = _link_of(parent_joint[link], "parent", path)
    segments = []
    for joint in reversed(joints):
        name, kind = joint.get("name"), joint.get("type")
        if kind not in MOVABLE + ("fixed",):
            raise ChainError(f"{path}: joint `{name}`: unsupported type `{kind}`")
        child = _link_of(joint, "child", path)
        xyz, rpy = _origin(joint, f"joint `{name}`")
        axis = joint.find("axis")
        segment = {"joint": name, "type": kind, "child": child, "xyz": xyz, "rpy": rpy,
                   "axis": _floats(axis.get("xyz") if axis is not None else "1 0 0", 3,
                                   f"joint `{name}` axis")}
        if kind in ("revolute", "prismatic"):
            limit = joint.find("limit")
            if limit is None:
                raise ChainError(f"{path}: joint `{name}` ({kind}) without <limit>")
            segment["limit"] = [float(limit.get("lower", "0")), float(limit.get("upper", "0"))]
        inertial = _inertial(links[child])
        if inertial is None and fill_inertia is not None:
            inertial = _synthetic_inertial(fill_inertia, child)
        segment["inertial"] = inertial or {"xyz": [0.0] * 3, "rpy": [0.0] * 3, "mass": 0.0,
                                           "inertia": [0.0] * 6}
        segments.append(segment)
    return {"name": robot.get("name", "robot"), "base": base, "tip": tip, "segments": segments}


def dof(chain):
    return sum(1 for s in chain["segments"] if s["type"] in MOVABLE)


def _num(x):
    return repr(float(x))  # the shortest text that reads back as the same double


def chain_text(chain):
    """The chain file (format in the module docstring)."""
    out = ["# lbrm chain file, written by tests/robot/urdf_chain.py",
           f"chain {chain['name']} {chain['base']} {chain['tip']}"]
    for s in chain["segments"]:
        out.append(f"segment {s['joint']} {s['type']} {s['child']}")
        out.append("origin " + " ".join(map(_num, s["xyz"] + s["rpy"])))
        if s["type"] in MOVABLE:
            out.append("axis " + " ".join(map(_num, s["axis"])))
        if "limit" in s:
            out.append("limit " + " ".join(map(_num, s["limit"])))
        i = s["inertial"]
        out.append("inertial " + " ".join(map(_num, i["xyz"] + i["rpy"] + [i["mass"]] +
                                              i["inertia"])))
    return "\n".join(out) + "\n"


def rpy_matrix(roll, pitch, yaw):
    """URDF's rpy: the rotation Rz(yaw) Ry(pitch) Rx(roll) (columns: rotated axes)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def link_frame_inertia(inertial):
    """(r_CM, I) of an inertial in its link's frame: I = R I_inertial R^T with R its rpy."""
    xx, xy, xz, yy, yz, zz = inertial["inertia"]
    tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    rotation = rpy_matrix(*inertial["rpy"])
    return inertial["xyz"], rotation @ tensor @ rotation.T


def class_name(robot_name):
    name = re.sub(r"\W+", "_", robot_name).strip("_") or "Robot"
    return name if not name[0].isdigit() else "R" + name


def _vec(values):
    return "{" + ", ".join(_num(v) for v in values) + "}"


def lbr_model(chain, name=None, prescribed=None):
    """An lbr model of the chain: a World (gravity 9.81 along -z), per segment a FixedRotation
    for the joint origin (rpy as the planar sequence z, y', x'' in degrees), a Revolute with its
    axis flange and a Body for the child link (left out when massless).

    prescribed = (q, qd, qdd): each joint is driven by a Torque source `drive<k>` whose input
    is left free, and its angle follows q + qd*time + qdd*time^2/2, so the drives' torques are
    the inverse dynamics of the chain at t = 0."""
    name = name or class_name(chain["name"])
    decl, eqs = [], []
    decl.append("  inner Lbrm.Mechanics.World world(n = {0, 0, -1}, g = 9.81);")
    previous = "world.frame_b"
    k = 0
    for index, s in enumerate(chain["segments"], start=1):
        roll, pitch, yaw = (math.degrees(a) for a in s["rpy"])
        decl.append(f"  Lbrm.Mechanics.Parts.FixedRotation origin{index}(r = {_vec(s['xyz'])}, "
                    "rotationType = Lbrm.Mechanics.Types.RotationType.PlanarRotationSequence, "
                    f"sequence = {{3, 2, 1}}, angles = {_vec([yaw, pitch, roll])}) "
                    f"\"origin of {s['joint']}\";")
        eqs.append(f"  connect({previous}, origin{index}.frame_a);")
        previous = f"origin{index}.frame_b"
        if s["type"] == "prismatic":
            raise ChainError(f"joint `{s['joint']}`: unsupported: prismatic joints in the lbr "
                             "emitter")
        if s["type"] in MOVABLE:
            k += 1
            decl.append(f"  Lbrm.Mechanics.Joints.Revolute joint{k}(n = {_vec(s['axis'])}, "
                        f"useAxisFlange = true) \"{s['joint']}\";")
            eqs.append(f"  connect({previous}, joint{k}.frame_a);")
            previous = f"joint{k}.frame_b"
            if prescribed is not None:
                decl.append(f"  Lbrm.Rotational.Torque drive{k};")
                eqs.append(f"  connect(drive{k}.flange, joint{k}.axis);")
                eqs.append(f"  joint{k}.phi = q0[{k}] + qd0[{k}] * time + "
                           f"0.5 * qdd0[{k}] * time ^ 2;")
        inertial = s["inertial"]
        if inertial["mass"] > 0 or any(inertial["inertia"]):
            r_cm, tensor = link_frame_inertia(inertial)
            decl.append(f"  Lbrm.Mechanics.Parts.Body body{index}(m = {_num(inertial['mass'])}, "
                        f"r_CM = {_vec(r_cm)}, I_11 = {_num(tensor[0, 0])}, "
                        f"I_22 = {_num(tensor[1, 1])}, I_33 = {_num(tensor[2, 2])}, "
                        f"I_21 = {_num(tensor[1, 0])}, I_31 = {_num(tensor[2, 0])}, "
                        f"I_32 = {_num(tensor[2, 1])}) \"{s['child']}\";")
            eqs.append(f"  connect({previous}, body{index}.frame_a);")
    if prescribed is not None:
        for label, values in zip(("q0", "qd0", "qdd0"), prescribed):
            if len(values) != k:
                raise ChainError(f"{label}: {len(values)} values for {k} joints")
            decl.insert(0, f"  parameter Real {label}[{k}] = {_vec(values)};")
    header = (f"model {name} \"{chain['name']}: {chain['base']} -> {chain['tip']}, "
              "generated by tests/robot/urdf_chain.py\"")
    return "\n".join([header] + decl + ["equation"] + eqs + [f"end {name};"]) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("urdf")
    ap.add_argument("--base")
    ap.add_argument("--tip")
    ap.add_argument("--fill-inertia", metavar="SEED")
    ap.add_argument("--chain", metavar="FILE", help="write the chain file ('-': stdout)")
    ap.add_argument("--lbr", metavar="FILE", help="write the lbr model ('-': stdout)")
    ap.add_argument("--class", dest="class_name", help="the lbr model's name")
    args = ap.parse_args()
    try:
        chain = read_chain(args.urdf, args.base, args.tip, args.fill_inertia)
        outputs = [(args.chain, lambda: chain_text(chain)),
                   (args.lbr, lambda: lbr_model(chain, args.class_name))]
        if not args.chain and not args.lbr:
            outputs = [("-", lambda: chain_text(chain))]
        for path, make in outputs:
            if path == "-":
                sys.stdout.write(make())
            elif path:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(make())
    except ChainError as e:
        sys.exit(f"urdf_chain.py: error: {e}")
    except ValueError as e:  # a number that is not one
        sys.exit(f"urdf_chain.py: error: {args.urdf}: {e}")


if __name__ == "__main__":
    main()
