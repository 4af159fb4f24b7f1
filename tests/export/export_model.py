#!/usr/bin/env python3
"""The exports of a real model along a real run, for the validators: simulates
examples/lbr3/Lbr3Symmetric.lbr for 2 s and writes lbr3.gltf, lbr3.glb and lbr3.wrl, animated
along the result, with `lbrm export` into OUT_DIR.

usage: export_model.py LBRM OUT_DIR"""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
lbrm, out = os.path.abspath(sys.argv[1]), sys.argv[2]
os.makedirs(out, exist_ok=True)
model = os.path.join(ROOT, "examples", "lbr3", "Lbr3Symmetric.lbr")
result = os.path.join(out, "lbr3_res.mat")
steps = [["run", model, "--stop-time", "2", "-o", result]]
steps += [["export", model, "--format", fmt, "--result", result, "-o", os.path.join(out, name)]
          for fmt, name in (("gltf", "lbr3.gltf"), ("glb", "lbr3.glb"), ("vrml", "lbr3.wrl"))]
for args in steps:
    r = subprocess.run([lbrm, *args], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        sys.exit(f"lbrm {' '.join(args)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
print(f"wrote lbr3.gltf, lbr3.glb and lbr3.wrl of {model} along a 2 s run into {out}")
