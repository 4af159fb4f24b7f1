#!/usr/bin/env python3
"""`lbrm import` on the command line: where the model goes and what it is called, and each
refusal with its exit code and diagnostic code (L070 unreadable or not URDF, L071 the chain
cannot be chosen, L072 a joint that cannot be imported, L073 a prismatic joint for SerialArm,
L040 an output that cannot be written, L031 a bad option).

Usage: test_import_cli.py --lbrm LBRM --robots DIR --workdir DIR
"""
import argparse
import os
import subprocess
import sys

failures = []


def check(label, cond, detail=""):
    if not cond:
        failures.append(f"{label}: {detail}")
        print(f"FAIL {label}\n{detail}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lbrm", required=True)
    ap.add_argument("--robots", required=True)
    ap.add_argument("--workdir", required=True)
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    gen3 = os.path.join(args.robots, "kinova_gen3_7dof_GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf")
    iiwa = os.path.join(args.robots, "lbr_iiwa_14_r820.urdf")
    panda = os.path.join(args.robots, "panda_from_pardi_trac_ik_standalone.urdf")

    def lbrm(*words):
        return subprocess.run([args.lbrm, "import", *words], capture_output=True, text=True)

    p = lbrm(gen3)
    check("stdout by default", p.returncode == 0 and
          "model GEN3_7DOF_NOVISION_FOR_URDF_ARM_V12 \"imported from kinova_gen3" in p.stdout,
          p.stdout[:300] + p.stderr)
    out = os.path.join(args.workdir, "Gen3Arm.lbr")
    p = lbrm(gen3, "-o", out)
    text = open(out, encoding="utf-8").read() if os.path.exists(out) else ""
    check("-o names the model", p.returncode == 0 and p.stdout == "" and
          "model Gen3Arm " in text and text.endswith("end Gen3Arm;\n"), p.stderr)
    p = lbrm(gen3, "-o", out, "--name", "Other")
    check("--name", p.returncode == 0 and "model Other " in open(out, encoding="utf-8").read(),
          p.stderr)

    bad = os.path.join(args.workdir, "not_urdf.urdf")
    with open(bad, "w", encoding="utf-8") as f:
        f.write("model M\nend M;\n")
    floating = os.path.join(args.workdir, "floating.urdf")
    with open(floating, "w", encoding="utf-8") as f:
        f.write('<robot name="f"><link name="a"/><link name="b"/><joint name="free" '
                'type="floating"><parent link="a"/><child link="b"/></joint></robot>\n')
    cases = [
        ("missing file", [os.path.join(args.workdir, "none.urdf")], 65,
         ["none.urdf`: No such file or directory [L070]"]),
        ("not URDF", [bad], 65, ["not_urdf.urdf: not a URDF robot", "[L070]"]),
        ("branching tree", [iiwa], 65,
         ["branches into the leaves `base`, `tool0`; choose the tip link [L071]",
          "note: name the tip with `--tip LINK`"]),
        ("unknown tip", [iiwa, "--tip", "tool1"], 65, ["no link `tool1` [L071]"]),
        ("floating joint", [floating], 65, ["unsupported: floating joint `free` [L072]"]),
        ("prismatic joint", [panda, "--tip", "panda_leftfinger"], 65,
         ["unsupported: prismatic joint `panda_finger_joint1` (Lbrm.Robots.Arms.SerialArm has "
          "revolute joints only) [L073]"]),
        ("massless warning", [iiwa, "--tip", "tool0", "-o", os.path.join(args.workdir, "I.lbr")],
         0, ["warning: ", "have mass 0", "[L074]"]),
        ("unwritable output", [gen3, "-o", os.path.join(args.workdir, "no", "dir", "x.lbr")], 74,
         ["[L040]"]),
        ("bad --name", [gen3, "--name", "7up"], 64, ["`--name 7up` is not a model name", "[L031]"]),
        ("no file", [], 64, ["[L031]"]),
    ]
    for label, words, code, parts in cases:
        p = lbrm(*words)
        check(label, p.returncode == code and all(s in p.stderr for s in parts),
              f"exit {p.returncode} (expected {code}), stderr:\n{p.stderr}")
    p = lbrm("--help")
    check("--help", p.returncode == 0 and "usage: lbrm import FILE.urdf" in p.stdout, p.stdout)
    if failures:
        sys.exit(1)
    print(f"ok: {3 + len(cases) + 1} cases")


if __name__ == "__main__":
    main()
