#!/usr/bin/python3
"""Runs an lbrm model of MSL's RobotR3 and compares it with Dymola's reference result the way the
MSL regression tests do (MA's csv-compare, operation CsvTreeCompare, tolerance 2e-3).

The tube (our reading of csv-compare's rectangle algorithm, written from its description):
  - per signal, base_x = max(t_max - t_min, |t_min|) of the reference time axis and
    base_y = max(y_max - y_min, |y_min|, 1e-3) of the reference values (csv-compare's
    "former" base; 1e-3 is its nominal floor, so an identically zero signal gets a tube too);
  - a rectangle of half-width dx = tol * base_x and half-height dy = tol * base_y slides along
    the piecewise-linear reference (vertical segments at events, where the reference has two rows
    at one time); the tube is the area it sweeps: at time t it spans
        [min ref(s) - dy, max ref(s) + dy] over s in [t - dx, t + dx];
  - every point of the result inside the reference's time range must lie in the tube.
Discrete signals (bearingFriction.mode, startForward, startBackward, as 0/1/-1; --discrete) go
through the same tube, compared after events: only the result's rows at the output instants
(multiples of --output-interval, as the reference's grid) count, not the rows lbrm writes at an
event (its left limit and the values after it). A discrete value is thus compared once its events
are over, and an event of the result may lie dx away from the reference's; a pulse shorter than
the output interval (startForward for 1e-15 .. 2e-5 s while a stuck bearing breaks away and its
speed, a few 1e-8 off zero, crosses zero; Dymola's startBackward of 1.5e-7 s in OneAxis) is not
compared, in either direction: the tube around the reference covers its whole jump.
Printed per signal: the largest excursion relative to dy beyond the reference's window envelope
(<= 0 lies between the window's extremes, <= 1 is inside the tube), and where it is; and, for
information, the largest plain deviation |y(t) - ref(t)| / dy at equal times, away (dx) from the
reference's events (a shifted event makes it large without leaving the tube).
Exit status 1 if a signal leaves the tube, the state count differs, or a signal is missing.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import time

import numpy as np


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(x) if x != "" else np.nan for x in r] for r in rows[1:] if r])
    return header, data


def window_extremes(t_ref, y_ref, t, dx):
    """min and max over s in [t - dx, t + dx] of the piecewise-linear (t_ref, y_ref), per t."""
    lo_t, hi_t = t - dx, t + dx
    # the curve at the window ends (np.interp takes the last of equal times: fine, the vertex
    # values inside the window cover both limits of a jump)
    a = np.interp(lo_t, t_ref, y_ref)
    b = np.interp(hi_t, t_ref, y_ref)
    vmin = np.minimum(a, b)
    vmax = np.maximum(a, b)
    # the vertices strictly inside: a sparse table for range min/max
    n = len(y_ref)
    levels_min = [y_ref.copy()]
    levels_max = [y_ref.copy()]
    k = 1
    while (1 << k) <= n:
        pm, px = levels_min[-1], levels_max[-1]
        h = 1 << (k - 1)
        levels_min.append(np.minimum(pm[:-h], pm[h:]))
        levels_max.append(np.maximum(px[:-h], px[h:]))
        k += 1
    i0 = np.searchsorted(t_ref, lo_t, side="left")
    i1 = np.searchsorted(t_ref, hi_t, side="right")  # vertices i0 .. i1 - 1
    has = i1 > i0
    length = np.where(has, i1 - i0, 1)
    lev = np.floor(np.log2(length)).astype(int)
    for L in np.unique(lev[has]):
        sel = has & (lev == L)
        lm, lx = levels_min[L], levels_max[L]
        j0 = i0[sel]
        j1 = i1[sel] - (1 << L)
        vmin[sel] = np.minimum(vmin[sel], np.minimum(lm[j0], lm[j1]))
        vmax[sel] = np.maximum(vmax[sel], np.maximum(lx[j0], lx[j1]))
    return vmin, vmax


def compare_signal(t_ref, y_ref, t_res, y_res, tol):
    base_x = max(t_ref.max() - t_ref.min(), abs(t_ref.min()), 1e-12)
    base_y = max(y_ref.max() - y_ref.min(), abs(y_ref.min()), 1e-3)
    dx, dy = tol * base_x, tol * base_y
    inside = (t_res >= t_ref.min()) & (t_res <= t_ref.max())
    t, y = t_res[inside], y_res[inside]
    vmin, vmax = window_extremes(t_ref, y_ref, t, dx)
    excursion = np.maximum(y - vmax, vmin - y) / dy
    i = int(np.argmax(excursion))
    # the plain deviation from the reference at the same time, away from the reference's jumps
    jumps = t_ref[1:][np.diff(t_ref) == 0]
    away = np.all(np.abs(t[:, None] - jumps[None, :]) > dx, axis=1) if len(jumps) else np.ones(len(t), bool)
    plain = np.max(np.abs(y[away] - np.interp(t[away], t_ref, y_ref))) / dy if np.any(away) else 0.0
    return excursion[i], t[i], int(np.sum(excursion > 1.0)), dx, dy, plain


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lbrm", required=True)
    ap.add_argument("--model", required=True, help="the .lbr file")
    ap.add_argument("--lib", action="append", default=[])
    ap.add_argument("--reference", required=True, help="folder with NAME.csv, comparisonSignals.txt")
    ap.add_argument("--states", type=int, required=True, help="Dymola's number of states")
    ap.add_argument("--output-interval", type=float, required=True)
    ap.add_argument("--tolerance", type=float, default=2e-3, help="relative tube size")
    ap.add_argument("--map", action="append", default=[],
                    help="REFNAME=OURNAME where the lbr structure names a signal differently")
    ap.add_argument("--discrete", default=r".*\.(mode|startForward|startBackward|locked)$",
                    help="signals compared after events (regex on the reference name)")
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--result", help="compare this result CSV instead of running lbrm")
    args = ap.parse_args()

    name = os.path.basename(os.path.normpath(args.reference))
    ref_header, ref = read_csv(os.path.join(args.reference, name + ".csv"))
    with open(os.path.join(args.reference, "comparisonSignals.txt")) as f:
        signals = [s.strip() for s in f if s.strip() and s.strip() != "time"]
    mapping = dict(m.split("=", 1) for m in args.map)
    libs = sum((["--lib", d] for d in args.lib), [])
    failures = []

    check = subprocess.run([args.lbrm, "check", args.model, "--json"] + libs,
                           capture_output=True, text=True, timeout=600)
    if check.returncode != 0:
        print(check.stdout + check.stderr)
        return 1
    info = json.loads(check.stdout)
    states = info["states"]
    print(f"{name}: {len(states)} states (Dymola {args.states}): {', '.join(states)}")
    if len(states) != args.states:
        failures.append(f"{len(states)} states, Dymola has {args.states}")

    result = args.result
    if result is None:
        result = os.path.join(args.workdir, name + "_lbrm.csv")
        cmd = [args.lbrm, "run", args.model, "--output-interval", str(args.output_interval),
               "--tolerance", "1e-6", "-o", result] + libs
        for s in signals:
            cmd += ["--output-variable", mapping.get(s, s).replace(".", r"\.")
                    .replace("[", r"\[").replace("]", r"\]")]
        t0 = time.monotonic()
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        wall = time.monotonic() - t0
        print(run.stdout.rstrip())
        if run.returncode != 0:
            print(run.stderr)
            return 1
        print(f"  wall time of lbrm run: {wall:.3f} s")
    res_header, res = read_csv(result)

    t_ref, t_res = ref[:, 0], res[:, 0]
    end_ref, end_res = t_ref[-1], t_res[-1]
    print(f"  end time: lbrm {end_res:.9g} s, Dymola {end_ref:.9g} s")
    if abs(end_res - end_ref) > args.tolerance * end_ref:
        failures.append(f"end time {end_res} vs {end_ref}")
    print(f"  {'signal':44s} {'max excursion/dy':>16s} {'at t':>9s} {'points out':>10s} {'dy':>10s} {'max |y-ref|/dy':>14s}")
    for s in signals:
        ours = mapping.get(s, s)
        if s not in ref_header or ours not in res_header:
            failures.append(f"{s}: missing ({'reference' if s not in ref_header else 'lbrm'})")
            print(f"  {s:44s} missing")
            continue
        y_ref = ref[:, ref_header.index(s)]
        y_res = res[:, res_header.index(ours)]
        t_sig = t_res
        if re.fullmatch(args.discrete, s):
            k = t_res / args.output_interval
            grid = np.abs(k - np.round(k)) < 1e-6
            grid &= np.append(True, np.diff(t_res) != 0) & np.append(np.diff(t_res) != 0, True)
            t_sig, y_res = t_res[grid], y_res[grid]
        exc, at, n_out, dx, dy, plain = compare_signal(t_ref, y_ref, t_sig, y_res, args.tolerance)
        label = s if ours == s else f"{s} (lbrm {ours})"
        flag = "" if n_out == 0 else "  OUT"
        print(f"  {label:44s} {exc:16.3f} {at:9.4f} {n_out:10d} {dy:10.3g} {plain:14.3f}{flag}")
        if n_out:
            failures.append(f"{s}: {n_out} points outside the tube (max {exc:.2f} dy at t = {at:.5f})")
    print(f"  (tube: dx = {args.tolerance} * time span = {args.tolerance * max(t_ref.max() - t_ref.min(), abs(t_ref.min())):.4g} s, "
          f"dy = {args.tolerance} * max(range, |min|, 1e-3) per signal)")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print(f"{name}: all {len(signals)} signals inside the tube")
    return 0


if __name__ == "__main__":
    sys.exit(main())
