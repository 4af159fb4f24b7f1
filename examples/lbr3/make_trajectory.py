#!/usr/bin/env python3
"""Writes test_trajectory.csv: a smooth test trajectory of the 7 joints (rows every 0.05 s,
columns time, q1..q7, qd1..qd7, qdd1..qdd7): q = q0 + A (1 - cos(2 pi t / T)) / 2, starting
and ending at rest in the start pose. Rerun after changing the amplitudes."""
import numpy as np

T = 4.0
q0 = np.array([0, 0.3, 0, -1.2, 0, 0.6, 0])
A = np.array([0.8, 0.4, 0.6, 0.5, 0.9, 0.6, 1.2])
t = np.arange(0, T + 1e-9, 0.05)
w = 2 * np.pi / T
# q = q0 + A (1 - cos(w t)) / 2: at rest at t = 0 and t = T, back at q0 at T
q = q0 + np.outer((1 - np.cos(w * t)) / 2, A)
qd = np.outer(w * np.sin(w * t) / 2, A)
qdd = np.outer(w * w * np.cos(w * t) / 2, A)
with open("test_trajectory.csv", "w") as f:
    f.write("# time, q1..q7 (rad), qd1..qd7 (rad/s), qdd1..qdd7 (rad/s2); written by make_trajectory.py\n")
    for k in range(len(t)):
        f.write(",".join(f"{x:.10g}" for x in [t[k], *q[k], *qd[k], *qdd[k]]) + "\n")
