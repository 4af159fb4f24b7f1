#!/usr/bin/env python3
"""The KDL side of issue 6's IK benchmark: ik_peer (KDL's NR_JL and LMA) on the random, singular
and unreachable target sets of the KUKA iiwa 14 and the Franka Panda (../shared/robots), with
the published TRAC-IK table beside it.

The chain files are written from the URDFs by tests/robot/urdf_chain.py (limits included).
Solvers run: nr_jl (TRAC-IK's loop of KDL, no restarts), nr_jl_rr (TRAC-IK's KDL-RR rule:
restart when stuck), nr_jl_rr100 (the same, also restarting after 100 steps) and lma.

--smoke (the ctest bench.ik_peer_smoke) checks the harness, not the time: 20 iiwa targets per
set; each run ends with one parsable `ik-benchmark:` line, success reaches a floor measured with
a margin, a second run gives the same figures, and on the unreachable set no solver ends closer
to a target than the lower bound allows.

Usage: ik_bench.py --peer PATH [--robots DIR] [--workdir DIR] [--smoke]
                   [--random N] [--others N] [--seed S]
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "robot"))
import urdf_chain  # noqa: E402  (tests/robot)

ROBOTS = {  # name: (URDF, tip, sets)
    "iiwa14": ("lbr_iiwa_14_r820.urdf", "tool0", ("random", "singular", "unreachable")),
    # No elbow set for the Panda: q4 = 0 is its joint 4's upper limit and, with the 0.0825 m
    # offsets at its elbow, not a stretched (singular) arm.
    "panda": ("panda_from_pardi_trac_ik_standalone.urdf", "panda_link8",
              ("random", "unreachable")),
}
SOLVERS = {  # name: ik_peer arguments
    "nr_jl": ["--solver", "nr_jl"],
    "nr_jl_rr": ["--solver", "nr_jl_rr"],
    "nr_jl_rr100": ["--solver", "nr_jl_rr", "--attempt-iterations", "100"],
    "lma": ["--solver", "lma"],
}
# TRAC-IK v1.4.6 README (../shared/robots/README.md): 10,000 random targets, 5 ms per query.
PUBLISHED = {"iiwa14": {"nr_jl": 37.64, "KDL-RR": 93.70, "TRAC-IK": 99.84},
             "panda": {"nr_jl": 61.77, "KDL-RR": 92.67, "TRAC-IK": 99.70}}
# Smoke floors (percent of 20 iiwa targets, seed 1), measured 2026-12-22 (random: nr_jl 8/20,
# nr_jl_rr 19, nr_jl_rr100 20, lma 19; singular: 8, 14, 20, 18) and lowered by 3 targets.
SMOKE_FLOORS = {("random", "nr_jl"): 25.0, ("random", "nr_jl_rr"): 80.0,
                ("random", "nr_jl_rr100"): 85.0, ("random", "lma"): 80.0,
                ("singular", "nr_jl"): 25.0, ("singular", "nr_jl_rr"): 55.0,
                ("singular", "nr_jl_rr100"): 85.0, ("singular", "lma"): 75.0}

LINE = re.compile(r"^ik-benchmark: success=(?P<success>[0-9.]+) mean_ms=(?P<mean_ms>[0-9.]+) "
                  r"median_ms=(?P<median_ms>[0-9.]+) p95_ms=(?P<p95_ms>[0-9.]+) "
                  r"mean_iter=(?P<mean_iter>[0-9.]+) limit_violations=(?P<limit_violations>\d+)$")
LEFT = re.compile(r"distance left to the target: mean (?P<left>[0-9.]+) m.*\n"
                  r".*best possible: at most (?P<best>[0-9.]+) m .*at least (?P<bound>[0-9.]+) m")


class BenchError(Exception):
    pass


def write_chain(robots, workdir, name):
    urdf, tip, _ = ROBOTS[name]
    path = os.path.join(workdir, name + ".chain")
    chain = urdf_chain.read_chain(os.path.join(robots, urdf), tip=tip)
    with open(path, "w", encoding="utf-8") as f:
        f.write(urdf_chain.chain_text(chain))
    return path


def run(peer, chain, set_name, solver, samples, seed):
    """ik_peer's figures as a dict, from its output's last line (which must be the only
    `ik-benchmark:` line)."""
    command = [peer, chain, "--set", set_name, "--samples", str(samples),
               "--random-seed", str(seed)] + SOLVERS[solver]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise BenchError(f"{' '.join(command)}: exit {done.returncode}\n{done.stderr}")
    lines = done.stdout.strip().splitlines()
    marked = [line for line in lines if line.startswith("ik-benchmark:")]
    match = LINE.match(lines[-1]) if lines else None
    if len(marked) != 1 or not match:
        raise BenchError(f"{' '.join(command)}: expected one `ik-benchmark:` line at the end, "
                         f"got:\n{done.stdout}")
    figures = {k: float(v) for k, v in match.groupdict().items()}
    left = LEFT.search(done.stdout)
    if set_name == "unreachable":
        if not left:
            raise BenchError(f"{' '.join(command)}: no `distance left` line:\n{done.stdout}")
        figures.update({k: float(v) for k, v in left.groupdict().items()})
    figures["text"] = done.stdout
    return figures


def smoke(peer, chain):
    failures = []
    for set_name in ROBOTS["iiwa14"][2]:
        for solver in SOLVERS:
            first = run(peer, chain, set_name, solver, 20, 1)
            again = run(peer, chain, set_name, solver, 20, 1)
            left = (f" left {first['left']:.3f} m (best {first['best']:.3f} m, bound "
                    f"{first['bound']:.3f} m)" if "left" in first else "")
            print(f"{set_name:12} {solver:12} success {first['success']:6.2f} % "
                  f"mean_iter {first['mean_iter']:7.1f} violations "
                  f"{int(first['limit_violations'])}{left}")
            for key in ("success", "mean_iter", "limit_violations"):
                if first[key] != again[key]:
                    failures.append(f"{set_name} {solver}: {key} {first[key]} then "
                                    f"{again[key]} (not deterministic)")
            floor = SMOKE_FLOORS.get((set_name, solver))
            if floor is not None and first["success"] < floor:
                failures.append(f"{set_name} {solver}: success {first['success']} % below the "
                                f"floor {floor} %")
            if set_name == "unreachable":
                if first["success"] != 0:
                    failures.append(f"unreachable {solver}: {first['success']} % solved")
                if first["left"] < first["bound"] - 1e-9 or first["best"] < first["bound"] - 1e-9:
                    failures.append(f"unreachable {solver}: {first['left']} m left, best found "
                                    f"{first['best']} m, below the lower bound "
                                    f"{first['bound']} m")
            if solver != "lma" and first["limit_violations"] != 0:
                failures.append(f"{set_name} {solver}: NR_JL broke a joint limit")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


def full(peer, robots, workdir, random_count, other_count, seed):
    rows = []
    for name in ROBOTS:
        chain = write_chain(robots, workdir, name)
        for set_name in ROBOTS[name][2]:
            count = random_count if set_name == "random" else other_count
            for solver in SOLVERS:
                figures = run(peer, chain, set_name, solver, count, seed)
                sys.stdout.write(figures["text"])
                rows.append((name, set_name, count, solver, figures))
    print("\n| robot | set | targets | solver | success % | mean ms | median ms | p95 ms | "
          "mean iter | limit viol. | left m (best, bound m) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, set_name, count, solver, f in rows:
        left = (f"{f['left']:.3f} ({f['best']:.3f}, {f['bound']:.3f})" if "left" in f
                else "")
        print(f"| {name} | {set_name} | {count} | {solver} | {f['success']:.2f} | "
              f"{f['mean_ms']:.3f} | {f['median_ms']:.3f} | {f['p95_ms']:.3f} | "
              f"{f['mean_iter']:.1f} | {int(f['limit_violations'])} | {left} |")
    print("\npublished (TRAC-IK v1.4.6, 10,000 random targets, 5 ms wall time per query):")
    for name, table in PUBLISHED.items():
        print(f"  {name}: " + ", ".join(f"{k} {v:.2f} %" for k, v in table.items()))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--peer", required=True, help="the ik_peer executable")
    ap.add_argument("--robots", default=os.path.join(HERE, "..", "..", "..", "shared", "robots"))
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--random", type=int, default=1000, help="targets of the random set")
    ap.add_argument("--others", type=int, default=200, help="targets of the other sets")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    try:
        if args.smoke:
            return smoke(args.peer, write_chain(args.robots, args.workdir, "iiwa14"))
        return full(args.peer, args.robots, args.workdir, args.random, args.others, args.seed)
    except (BenchError, urdf_chain.ChainError, OSError) as e:
        print(f"ik_bench.py: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
