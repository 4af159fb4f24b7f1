"""lbrm's side of the IK benchmark (ik_bench.py): runs `lbrm ik MODEL --sample N`, reads its
--dump-results file and checks it against the peer's targets (ik_peer --dump-targets) and
against forward kinematics of the URDF chain computed here with numpy (not lbrm's, not KDL's).

--dump-results, one line per target (runtime/cli/ik_report.cpp): the q drawn (n), the target
x y z and its rotation row by row (9), the solution q (n), converged, within limits, the pose
error (6: position, rotation vector; target minus reached), integration steps, Newton
iterations, attempts. ik_peer --dump-targets: q (n), x y z, rotation row by row.
"""
import math
import os
import re
import subprocess

import numpy as np

import urdf_chain  # tests/robot, on the path set by ik_bench.py

NUMBER = r"[-+0-9.eE]+|nan|inf"
LINE = re.compile(rf"^ik-benchmark: success=(?P<success>{NUMBER}) mean_ms=(?P<mean_ms>{NUMBER}) "
                  rf"median_ms=(?P<median_ms>{NUMBER}) p95_ms=(?P<p95_ms>{NUMBER}) "
                  rf"mean_iter=(?P<mean_iter>{NUMBER}) "
                  r"limit_violations=(?P<limit_violations>\d+)$")
LEFT = re.compile(rf"distance left to the target \(mean\): (?P<left>{NUMBER}) m; lower bound "
                  rf"[^:]*: (?P<bound>{NUMBER}) m")


class LbrmError(Exception):
    pass


def run(lbrm, model, set_name, arguments, samples, seed, backend, dump):
    """lbrm's figures as a dict (the `ik-benchmark:` line, for the unreachable set also the
    distance left and its lower bound), `rows` from its --dump-results file and `text`."""
    command = [lbrm, "ik", model, "--sample", str(samples), "--random-seed", str(seed),
               "--set", set_name, "--backend", backend, "--dump-results", dump] + arguments
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise LbrmError(f"{' '.join(command)}: exit {done.returncode}\n{done.stdout}{done.stderr}")
    lines = done.stdout.strip().splitlines()
    marked = [line for line in lines if line.startswith("ik-benchmark:")]
    match = LINE.match(lines[-1]) if lines else None
    if len(marked) != 1 or not match:
        raise LbrmError(f"{' '.join(command)}: expected one `ik-benchmark:` line at the end, "
                        f"got:\n{done.stdout}")
    figures = {k: float(v) for k, v in match.groupdict().items()}
    if set_name == "unreachable":
        left = LEFT.search(done.stdout)
        if not left:
            raise LbrmError(f"{' '.join(command)}: no `distance left` line:\n{done.stdout}")
        figures.update({k: float(v) for k, v in left.groupdict().items()})
    figures["text"] = done.stdout
    figures["command"] = command
    return figures


def _numbers(path):
    with open(path, encoding="utf-8") as f:
        return [[float(v) for v in line.split()] for line in f
                if line.strip() and not line.startswith("#")]


def read_results(path, n):
    rows = []
    for i, v in enumerate(_numbers(path)):
        if len(v) != 2 * n + 23:
            raise LbrmError(f"{path}: line {i + 1} of the data has {len(v)} numbers, expected "
                            f"{2 * n + 23} for {n} joints")
        k = 2 * n + 12
        rows.append({"q": v[:n], "target": v[n:n + 12], "solution": np.array(v[n + 12:k]),
                     "converged": v[k] == 1, "within": v[k + 1] == 1,
                     "error": np.array(v[k + 2:k + 8]), "steps": v[k + 8],
                     "newton": v[k + 9], "attempts": v[k + 10]})
    return rows


def compare_targets(peer_dump, rows, n, tolerance=1e-12):
    """Failures (strings) where lbrm's targets (q drawn and pose) differ from the peer's."""
    peer = _numbers(peer_dump)
    if len(peer) != len(rows):
        return [f"{len(rows)} lbrm targets, {len(peer)} in {peer_dump}"]
    worst, where = 0.0, None
    for i, (p, r) in enumerate(zip(peer, rows)):
        if len(p) != n + 12:
            return [f"{peer_dump}: target {i + 1} has {len(p)} numbers, expected {n + 12}"]
        d = max(abs(a - b) for a, b in zip(p, r["q"] + r["target"]))
        if d > worst:
            worst, where = d, i + 1
    if worst > tolerance:
        return [f"lbrm's targets are not the peer's: they differ by {worst:.3g} (target {where}; "
                f"tolerance {tolerance:g})"]
    return []


def _axis_rotation(axis, angle):
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def forward(chain, q):
    """(position, rotation) of the chain's tip in its base frame at q, from the URDF's origins
    and axes (revolute joints only, like lbrm's IK)."""
    p, rotation, j = np.zeros(3), np.eye(3), 0
    for s in chain["segments"]:
        p = p + rotation @ np.array(s["xyz"])
        rotation = rotation @ urdf_chain.rpy_matrix(*s["rpy"])
        if s["type"] in urdf_chain.MOVABLE:
            if s["type"] == "prismatic":
                raise LbrmError(f"joint `{s['joint']}`: prismatic, not handled here")
            rotation = rotation @ _axis_rotation(s["axis"], q[j])
            j += 1
    return p, rotation


def shoulder_bound(chain, q, target_p):
    """A lower bound on the distance any q leaves to the position target_p: the distance from
    target_p to the nearest shoulder position less the reach (at least 0). The shoulder is the
    origin of movable joint 2, the reach the sum of the distances between successive joint
    origins after it and to the tip (URDF origins). The shoulder turns with joint 1 on a circle
    about its axis (the iiwa's is 0.44 mm off that axis; the Panda's on it, a circle of radius
    0), so the nearest point of that circle is used, not the shoulder at the drawn q (which
    ik_peer prints, and which can exceed the distance left by up to the circle's diameter).
    lbrm ik prints the mean of this bound (ik::unreachable_bound), computed from its model, not
    from the URDF; ik_bench.py checks the two agree. The circle, hence the bound, does not
    depend on q."""
    p, rotation, movable, shoulder, reach, axis1 = np.zeros(3), np.eye(3), 0, None, 0.0, None
    for s in chain["segments"]:
        if shoulder is not None:
            reach += float(np.linalg.norm(s["xyz"]))
        p = p + rotation @ np.array(s["xyz"])
        rotation = rotation @ urdf_chain.rpy_matrix(*s["rpy"])
        if s["type"] in urdf_chain.MOVABLE:
            movable += 1
            if movable == 1:
                a = rotation @ np.asarray(s["axis"], dtype=float)
                axis1 = (p.copy(), a / np.linalg.norm(a))
            if movable == 2:
                shoulder = p.copy()
            rotation = rotation @ _axis_rotation(s["axis"], q[movable - 1])
    if shoulder is None:
        raise LbrmError("the chain has no joint 2 (its shoulder)")
    origin, a = axis1
    center = origin + a * float(a @ (shoulder - origin))
    radius = float(np.linalg.norm(shoulder - center))
    t = np.asarray(target_p) - center
    along = float(a @ t)
    across = float(np.linalg.norm(t - a * along))
    nearest = math.hypot(along, across - radius)
    return max(0.0, nearest - reach)


def check_rows(chain, rows, tolerance, limits):
    """Failures (strings) where the dumped results disagree with forward kinematics of the URDF
    chain: the position error (every row), a converged row whose pose misses the tolerance or
    whose q breaks a limit, a row whose `within limits` flag is wrong (also the seed returned
    when every attempt failed: lbrm judges its limits too since 6e9a04f)."""
    failures = []
    for i, r in enumerate(rows):
        position, rotation = forward(chain, r["solution"])
        target_p = np.array(r["target"][:3])
        target_rotation = np.array(r["target"][3:]).reshape(3, 3)
        e = target_p - position
        if np.max(np.abs(e - r["error"][:3])) > 1e-9:
            failures.append(f"target {i + 1}: position error {e} by the URDF's kinematics, "
                            f"{r['error'][:3]} in the results file")
        within = all(lo <= x <= hi for x, (lo, hi) in zip(r["solution"], limits))
        if within != r["within"]:
            failures.append(f"target {i + 1}: `within limits` is {int(r['within'])}, the limits "
                            f"say {int(within)}")
        if r["converged"]:
            d = target_rotation @ rotation.T  # rotation left, base frame
            sin_angle = 0.5 * np.linalg.norm([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0],
                                              d[1, 0] - d[0, 1]])
            if (np.max(np.abs(e)) > tolerance * (1 + 1e-6) or not within or np.trace(d) < 1
                    or sin_angle > math.sqrt(3) * tolerance * (1 + 1e-6)):
                failures.append(f"target {i + 1}: marked converged, but the URDF's kinematics "
                                f"leave {e} m and a rotation of {sin_angle:.3g} rad "
                                f"(within limits: {within})")
    return failures


def limits_of(chain):
    return [tuple(s["limit"]) for s in chain["segments"] if s["type"] in urdf_chain.MOVABLE]


def distances(rows):
    return [float(np.linalg.norm(r["error"][:3])) for r in rows]


def same_file(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def dump_path(workdir, robot, set_name, variant, tag=""):
    return os.path.join(workdir, f"lbrm-{robot}-{set_name}-{variant}{tag}.txt")
