#!/usr/bin/env python3
"""`lbrm parts` and `lbrm assemble`: the LBR 3 assembled from its parts list has the description
table of the stdlib's Lbr3 (both families), runs, and its forward kinematics agree everywhere
(test_fk_consistency.py); parts lists that do not fit are refused with errors that name the
parts and the mismatch; a parts file's errors point at its lines.

usage: test_assemble.py LBRM"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
LBRM = os.path.abspath(sys.argv[1])
SYMMETRIC = ["DriveLarge", "SymmetricL1", "DriveLarge", "SymmetricL2", "DriveMedium",
             "SymmetricL3", "DriveMedium", "SymmetricL4", "DriveSmall", "SymmetricL5",
             "DriveSmall", "GimbalBracket", "DriveSmall", "Flange"]
ASYMMETRIC = ["DriveLarge", "AsymmetricL1", "DriveLarge", "AsymmetricS2", "DriveMedium",
              "AsymmetricL3", "DriveMedium", "AsymmetricS4", "DriveSmall", "AsymmetricL5",
              "DriveSmall", "GimbalBracket", "DriveSmall", "Flange"]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def lbrm(*args, cwd=None):
    return subprocess.run([LBRM, *args], capture_output=True, text=True, cwd=cwd, timeout=600)


def assemble(name, parts, cwd):
    args = ["assemble", "--name", name, "-o", f"{name}.lbr"]
    for p in parts:
        args += ["--part", p]
    return lbrm(*args, cwd=cwd)


def table(path):
    r = lbrm("export", path, "--format", "ik-json")
    if r.returncode != 0:
        sys.exit(f"export of {path} failed:\n{r.stderr}")
    return json.loads(r.stdout)


def largest_difference(a, b):
    """The largest difference of geometry and mass properties of two IK tables."""
    worst = 0.0

    def walk(x, y):
        nonlocal worst
        if isinstance(x, list):
            for u, v in zip(x, y):
                walk(u, v)
        else:
            worst = max(worst, abs(x - y))
    walk(a["base"]["r"], b["base"]["r"])
    walk(a["base"]["R"], b["base"]["R"])
    for ja, jb in zip(a["joints"], b["joints"]):
        for key in ("r", "R", "mass", "r_cm", "inertia"):
            walk(ja[key], jb[key])
    return worst


def main():
    with tempfile.TemporaryDirectory() as work:
        # the LBR 3 of both families, from their parts
        for name, parts, example, kg in [
                ("KitLbr3", SYMMETRIC, "lbr3/Lbr3Symmetric.lbr", "13.85"),
                ("KitLbr3Asym", ASYMMETRIC, "lbr3/Lbr3Asymmetric.lbr", "14.1")]:
            r = assemble(name, parts, work)
            check(r.returncode == 0 and f"7 joints from 14 parts, {kg} kg" in r.stdout,
                  f"{name}: assembled ({r.stdout.strip() or r.stderr.strip()})")
            path = os.path.join(work, f"{name}.lbr")
            ours, stdlib = table(path), table(os.path.join(ROOT, "examples", example))
            d = largest_difference(ours, stdlib)
            check(ours["n"] == 7 and d <= 1e-12,
                  f"{name}: the description table of the stdlib's arm of {example} "
                  f"(largest difference {d:.1e})")
            fk = subprocess.run([sys.executable, os.path.join(HERE, "test_fk_consistency.py"),
                                 LBRM, path, "--samples", "2"], capture_output=True, text=True)
            check(fk.returncode == 0, f"{name}: forward kinematics agree: {fk.stdout.strip()}"
                  + fk.stderr[-300:])
        r = lbrm("run", "KitLbr3.lbr", "--stop-time", "0.5", "-o", "kit.csv", cwd=work)
        check(r.returncode == 0 and "finished" in r.stdout, "the assembled model runs")

        # the README's path: a parts file, a run, a glTF animated along it
        parts_file = os.path.join(ROOT, "examples", "assembly", "lbr3_symmetric.parts")
        r = lbrm("assemble", "--name", "MyLbr", "--parts", parts_file, cwd=work)
        check(r.returncode == 0 and "7 joints from 14 parts, 13.85 kg" in r.stdout,
              "examples/assembly/lbr3_symmetric.parts assembles")
        r = lbrm("run", "MyLbr.lbr", "--stop-time", "1", "-o", "MyLbr_res.mat", cwd=work)
        check(r.returncode == 0, "MyLbr runs")
        r = lbrm("export", "MyLbr.lbr", "--format", "gltf", "--result", "MyLbr_res.mat",
                 "-o", "MyLbr.gltf", cwd=work)
        ok = r.returncode == 0
        if ok:
            with open(os.path.join(work, "MyLbr.gltf")) as f:
                gltf = json.load(f)
            channels = gltf.get("animations", [{}])[0].get("channels", [])
            ok = len(channels) == 7
        check(ok, "its glTF is animated along the run: a channel per joint" + r.stderr)

        # parts that do not fit
        cases = [
            ("a link first", ["SymmetricL1", "DriveLarge", "Flange"], "L091",
             "part 1 `SymmetricL1` (link) cannot be first"),
            ("two links in a row", ["DriveLarge", "SymmetricL1", "SymmetricL2", "DriveSmall",
                                     "Flange"], "L091",
             "part 3 `SymmetricL2` (link) cannot follow part 2 `SymmetricL1` (link)"),
            ("no flange", ["DriveLarge", "SymmetricL1", "DriveSmall"], "L091",
             "must end with a flange"),
            ("families mixed", ["DriveLarge", "SymmetricL1", "DriveLarge", "AsymmetricL3",
                                 "DriveSmall", "Flange"], "L092",
             "part 4 `AsymmetricL3` (link) is of the Asymmetric family, part 2 `SymmetricL1` "
             "(link) of the Symmetric family"),
            ("an S-link without an offset to take back",
             ["DriveLarge", "AsymmetricL5", "DriveLarge", "AsymmetricS2", "DriveSmall",
              "Flange"], "L093", "part 4 `AsymmetricS2` (link) takes back a side offset"),
            ("the Wrist composite", ["DriveLarge", "SymmetricL1", "Wrist", "Flange"], "L091",
             "is a composite"),
            ("an unknown part", ["DriveLarge", "SymetricL1", "DriveSmall", "Flange"], "L090",
             "did you mean `SymmetricL1`?"),
        ]
        for what, parts, code, text in cases:
            r = assemble("Bad", parts, work)
            check(r.returncode == 65 and f"[{code}]" in r.stderr and text in r.stderr,
                  f"refused: {what} ({code})" + ("" if r.returncode == 65 else r.stderr))
        check(not os.path.exists(os.path.join(work, "Bad.lbr")), "a refused list writes nothing")
        # a stronger drive carried by a weaker one: a warning, the model is written
        r = assemble("Odd", ["DriveSmall", "SymmetricL1", "DriveLarge", "Flange"], work)
        check(r.returncode == 0 and "warning" in r.stderr and "[L094]" in r.stderr,
              "a stronger drive further out is a warning (L094)")
        # a parts file: its errors point at the line
        with open(os.path.join(work, "arm.parts"), "w") as f:
            f.write("# a small arm\nDriveLarge\nSymmetricL1   // the shoulder\nDriveSmal\nFlange\n")
        r = lbrm("assemble", "--name", "Small", "--parts", "arm.parts", cwd=work)
        check(r.returncode == 65 and "arm.parts:4:1: error: part 3: `DriveSmal`" in r.stderr,
              "a parts file's unknown part is reported at its line")
        with open(os.path.join(work, "arm.parts"), "w") as f:
            f.write("# a small arm\nDriveLarge\nSymmetricL1   // the shoulder\nDriveSmall\nFlange\n")
        r = lbrm("assemble", "--name", "Small", "--parts", "arm.parts", cwd=work)
        check(r.returncode == 0 and os.path.exists(os.path.join(work, "Small.lbr")),
              "a parts file assembles")
        r = lbrm("check", "Small.lbr", cwd=work)
        check(r.returncode == 0, "the two-joint arm checks")
        # the catalog
        r = lbrm("parts", "--kind", "drive")
        drives = [l.split()[0] for l in r.stdout.splitlines()[1:] if l and not l.startswith(" ")]
        check(drives == ["DriveLarge", "DriveMedium", "DriveSmall"],
              f"lbrm parts --kind drive lists the three drive units ({drives})")
        r = lbrm("parts", "--kind", "drives")
        check(r.returncode == 64 and "did you mean `drive`?" in r.stderr,
              "an unknown kind is a usage error")
    if failures:
        sys.exit(f"{len(failures)} checks failed")
    print("all checks passed")


if __name__ == "__main__":
    main()
