#!/usr/bin/env python3
"""Writes pose_command.csv: a 6D flange pose command for Lbr3OnlineIK.lbr, a row every 10 ms
for 4 s (the model samples it at 1 kHz). The flange starts where the LBR 3's q_begin puts it
(position 0.21034 0 1.00908 m, pitch 0.3 rad: `lbrm fk examples/lbr3/Lbr3Symmetric.lbr
--q 0,0.3,0,-1.2,0,0.6,0`), runs a circle of radius 8 cm in the y-z plane below that point with a period of 2 s
(ramped up over the first second, so the command starts at rest) and nods and turns the flange
by up to 0.2 rad.

Usage: make_pose_command.py [OUT.csv]"""
import math
import sys

P0 = (0.21033998820976718, 0.0, 1.0090787294275987)
PITCH0 = 0.3
RADIUS, PERIOD, RAMP, STOP, STEP = 0.08, 2.0, 1.0, 4.0, 0.01


def phase(t):
    """the circle's angle: w t^2 / (2 RAMP) while ramping up, then w (t - RAMP / 2)"""
    w = 2 * math.pi / PERIOD
    return w * t * t / (2 * RAMP) if t < RAMP else w * (t - RAMP / 2)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "pose_command.csv"
    with open(out, "w") as f:
        f.write("# time (s), x, y, z (m), roll, pitch, yaw (rad; R = Rz(yaw) Ry(pitch) Rx(roll)); "
                "written by make_pose_command.py\n")
        for k in range(int(round(STOP / STEP)) + 1):
            t = k * STEP
            a = phase(t)
            pose = (P0[0], P0[1] + RADIUS * math.sin(a), P0[2] - RADIUS * (1 - math.cos(a)),
                    0.0, PITCH0 + 0.2 * (1 - math.cos(a)) / 2, 0.2 * math.sin(a))
            f.write(",".join("%.10g" % v for v in (t,) + pose) + "\n")


if __name__ == "__main__":
    main()
