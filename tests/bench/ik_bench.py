#!/usr/bin/env python3
"""Issue 6's IK benchmark: lbrm's own IK (`lbrm ik MODEL --sample N`, the Lagrange and the
passive-chain methods) beside its KDL peer ik_peer (KDL's NR_JL and LMA) on the random, singular
and unreachable target sets of the KUKA iiwa 14 and the Franka Panda (../shared/robots), with
the published TRAC-IK table beside it. lbrm runs only with --lbrm, on the robots with an lbr
model (LBRM_MODELS: examples/robots/iiwa14.lbr and panda.lbr, imported from the same URDFs).

The chain files are written from the URDFs by tests/robot/urdf_chain.py (limits included).
Solvers run: nr_jl (TRAC-IK's loop of KDL, no restarts), nr_jl_rr (TRAC-IK's KDL-RR rule:
restart when stuck), nr_jl_rr100 (the same, also restarting after 100 steps) and lma.

lbrm runs: lagrange, passive, passive_bodies (the chain of the arm's own bodies) and, on the
unreachable set, passive with `--modify L=0.1` (rotation weighed less, so the chain goes for
the closest position), all with --backend
(default jit). Every lbrm run writes --dump-results; its target columns must equal the peer's
--dump-targets for the same robot, set and seed to 1e-12, and its solutions are checked with
forward kinematics of the URDF chain (ik_lbrm.py); a mismatch is a failure (exit status 1,
after the tables). The tables: every solver's figures, lbrm's ratios to each KDL solver
(success, mean time, mean_iter: lbrm's integration steps against KDL's Newton or LMA
iterations), and on the unreachable set the distance left against the lower bound (the
distance from the shoulder's circle less the reach; lbrm's printed figure must equal
ik_lbrm.shoulder_bound's from the URDF) and against KDL LMA's.

--smoke checks the harness and the results, not the time, on 20 iiwa targets per set. Without
--lbrm (the ctest bench.ik_peer_smoke), KDL's: each run ends with one parsable `ik-benchmark:`
line, success reaches a floor measured with a margin, a second run gives the same figures, and
on the unreachable set no solver ends closer to a target than the lower bound allows. With
--lbrm (bench.ik_smoke), lbrm's with --backend vm (no JIT compile time) on 20 targets a set of
both robots (LBRM_SMOKE; fewer for the chain of bodies): the targets are the peer's, the results agree with the URDF's
kinematics, success floors, a second run writes a bit-identical results file, mean_iter under a
generous bound, on the unreachable set no result closer to its target than the lower bound and
the passive chain with L = 0.1 within LBRM_SMOKE_LEFT_RATIO of it.

Usage: ik_bench.py --peer PATH [--lbrm PATH] [--backend vm|jit|tiered] [--robots DIR]
                   [--workdir DIR] [--smoke] [--random N] [--others N] [--seed S]
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "robot"))
import urdf_chain  # noqa: E402  (tests/robot)
import ik_lbrm  # noqa: E402  (beside this file)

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

# lbrm's own IK: the robots with an lbr model, and the runs (name: lbrm ik arguments, sets).
LBRM_MODELS = {name: os.path.join(HERE, "..", "..", "examples", "robots", name + ".lbr")
               for name in ("iiwa14", "panda")}
ALL_SETS = ("random", "singular", "unreachable")
LBRM_RUNS = {
    "lagrange": (["--method", "lagrange"], ALL_SETS),
    "passive": (["--method", "passive"], ALL_SETS),
    "passive_L0.1": (["--method", "passive", "--modify", "L=0.1"], ("unreachable",)),
    "passive_bodies": (["--method", "passive-bodies"], ALL_SETS),
}
LBRM_TOLERANCE = 1e-5  # lbrm ik's default --tolerance, the peer's eps
LBRM_STEP_BUDGET, LBRM_MAX_ATTEMPTS = 20000, 50  # lbrm ik's defaults, per query
# lbrm smoke (--backend vm, seed 1): 20 targets a set and robot, fewer for the Lagrange on the
# unreachable set (each of those spends its whole budget, ~0.8 s a target on the vm). The same
# floors and bounds for both robots, measured 2026-12-25 at 13b17d1: success (iiwa random:
# lagrange 20/20, passive 20; singular 20, 18; Panda random 20, 20) lowered by about 2 targets;
# mean_iter (integration steps; iiwa random 298, 354, singular 1781, 1246 (302 at b0b1583,
# before 6e9a04f's run-on rule of the passive chain); Panda random 305, 177) bounded at 3x or
# more, and on the unreachable set by the step budget.
# (the chain of bodies: a few targets a set, its steps cost more on the vm)
BODIES_SMOKE = {("random", "passive_bodies"): 5, ("singular", "passive_bodies"): 5,
                ("unreachable", "passive_bodies"): 2}
LBRM_SMOKE = {"iiwa14": {("unreachable", "lagrange"): 8, **BODIES_SMOKE},
              "panda": {("unreachable", "lagrange"): 4, **BODIES_SMOKE}}
# (the chain of bodies, measured 2026-12-25 on its 5 targets: iiwa random 5, singular 5, Panda
# random 5; mean_iter 478, 521, 970: floors one target lower, bounds about 3x)
LBRM_SMOKE_FLOORS = {("random", "lagrange"): 90.0, ("singular", "lagrange"): 90.0,
                     ("random", "passive"): 85.0, ("singular", "passive"): 80.0,
                     ("random", "passive_bodies"): 80.0, ("singular", "passive_bodies"): 80.0}
LBRM_SMOKE_MAX_ITER = {("random", "lagrange"): 1500, ("singular", "lagrange"): 6000,
                       ("random", "passive"): 1000, ("singular", "passive"): 4000,
                       ("random", "passive_bodies"): 3000, ("singular", "passive_bodies"): 3000}
# the passive chain with L = 0.1 on the unreachable set: mean distance left within this factor
# of the closest KDL's peer found (ik_peer's `at most`: bound-constrained Gauss-Newton from
# several starts; measured iiwa 1.066, Panda 1.034)
LBRM_SMOKE_LEFT_RATIO = 1.10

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


def run(peer, chain, set_name, solver, samples, seed, dump_targets=None):
    """ik_peer's figures as a dict, from its output's last line (which must be the only
    `ik-benchmark:` line)."""
    command = [peer, chain, "--set", set_name, "--samples", str(samples),
               "--random-seed", str(seed)] + SOLVERS[solver]
    if dump_targets:
        command += ["--dump-targets", dump_targets]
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


def lbrm_case(lbrm, robot, chain, set_name, variant, count, seed, backend, workdir, peer_dump,
              tag=""):
    """One lbrm ik benchmark run: (figures, failures). Its results file is read and checked
    (ik_lbrm.py): the targets against the peer's dump, the solutions against the URDF's
    kinematics, the summary line against the rows, and on the unreachable set every distance
    left against the lower bound and the printed bound against the URDF's."""
    arguments, _ = LBRM_RUNS[variant]
    dump = ik_lbrm.dump_path(workdir, robot, set_name, variant, tag)
    f = ik_lbrm.run(lbrm, LBRM_MODELS[robot], set_name, arguments, count, seed, backend, dump)
    n = urdf_chain.dof(chain)
    rows = ik_lbrm.read_results(dump, n)
    failures = ik_lbrm.compare_targets(peer_dump, rows, n)
    limits = ik_lbrm.limits_of(chain)
    failures += ik_lbrm.check_rows(chain, rows, LBRM_TOLERANCE, limits)
    if len(rows) != count:
        failures.append(f"{len(rows)} result lines for {count} targets")
    converged = sum(r["converged"] for r in rows)
    if rows and abs(100.0 * converged / len(rows) - f["success"]) > 0.006:
        failures.append(f"success {f['success']} % printed, {converged} of {len(rows)} converged "
                        f"in the results file")
    if sum(not r["within"] for r in rows) != f["limit_violations"]:
        failures.append(f"{int(f['limit_violations'])} limit violations printed, "
                        f"{sum(not r['within'] for r in rows)} in the results file")
    over = [i + 1 for i, r in enumerate(rows)
            if r["steps"] > LBRM_STEP_BUDGET or not 1 <= r["attempts"] <= LBRM_MAX_ATTEMPTS]
    if over:
        failures.append(f"targets {over[:10]} spent more than the budget of {LBRM_STEP_BUDGET} "
                        f"steps or {LBRM_MAX_ATTEMPTS} attempts")
    f["dump"] = dump
    f["newton"] = sum(r["newton"] for r in rows) / max(len(rows), 1)
    f["attempts"] = sum(r["attempts"] for r in rows) / max(len(rows), 1)
    if set_name == "unreachable":
        bounds = [ik_lbrm.shoulder_bound(chain, r["q"], r["target"][:3]) for r in rows]
        left = ik_lbrm.distances(rows)
        f["bound_exact"] = sum(bounds) / len(bounds)
        f["left_rows"] = sum(left) / len(left)
        if converged:
            failures.append(f"{converged} unreachable targets converged")
        closer = [i + 1 for i, (d, b) in enumerate(zip(left, bounds)) if d < b - 1e-9]
        if closer:
            failures.append(f"targets {closer[:10]} left closer than the lower bound allows")
        if abs(f["left_rows"] - f["left"]) > 1e-4:
            failures.append(f"distance left {f['left']} m printed, {f['left_rows']} m from the "
                            f"results file")
        if abs(f["bound_exact"] - f["bound"]) > 1e-4:  # printed to 4 decimals
            failures.append(f"lower bound {f['bound']} m printed, {f['bound_exact']:.6f} m over "
                            f"the shoulder's circle of the URDF")
    return f, [f"lbrm {robot} {set_name} {variant}: " + x for x in failures]


def lbrm_smoke(lbrm, peer, robots, workdir):
    """The ctest bench.ik_smoke (module docstring), on the vm back end."""
    failures = []
    for robot, counts in LBRM_SMOKE.items():
        chain_path = write_chain(robots, workdir, robot)
        urdf, tip, robot_sets = ROBOTS[robot]
        chain = urdf_chain.read_chain(os.path.join(robots, urdf), tip=tip)
        for set_name in robot_sets:
            for variant, (_, sets) in LBRM_RUNS.items():
                if set_name not in sets:
                    continue
                count = counts.get((set_name, variant), 20)
                peer_dump = os.path.join(workdir, f"peer-{robot}-{set_name}-{count}.txt")
                kdl = run(peer, chain_path, set_name, "lma", count, 1, dump_targets=peer_dump)
                first, fails = lbrm_case(lbrm, robot, chain, set_name, variant, count, 1, "vm",
                                         workdir, peer_dump)
                again, fails2 = lbrm_case(lbrm, robot, chain, set_name, variant, count, 1, "vm",
                                          workdir, peer_dump, tag="-again")
                failures += fails + [x for x in fails2 if x not in fails]
                left = (f" left {first['left']:.4f} m (bound {first['bound']:.4f} m, KDL's best "
                        f"{kdl['best']:.4f} m)" if set_name == "unreachable" else "")
                print(f"{robot:7} {set_name:12} {variant:13} {count:3} targets: success "
                      f"{first['success']:6.2f} % mean_iter {first['mean_iter']:7.1f} newton "
                      f"{first['newton']:7.1f} violations {int(first['limit_violations'])}{left}")
                where = f"lbrm {robot} {set_name} {variant}: "
                if not ik_lbrm.same_file(first["dump"], again["dump"]):
                    failures.append(where + f"a second run wrote a different results file "
                                    f"({first['dump']}, {again['dump']})")
                floor = LBRM_SMOKE_FLOORS.get((set_name, variant))
                if floor is not None and first["success"] < floor:
                    failures.append(where + f"success {first['success']} % below the floor "
                                    f"{floor} %")
                bound = LBRM_SMOKE_MAX_ITER.get((set_name, variant), LBRM_STEP_BUDGET)
                if not first["mean_iter"] <= bound:
                    failures.append(where + f"mean_iter {first['mean_iter']} above {bound}")
                if variant == "passive_L0.1":
                    ratio = first["left"] / kdl["best"]
                    if not ratio <= LBRM_SMOKE_LEFT_RATIO:
                        failures.append(where + f"{first['left']} m left, {ratio:.3f} times the "
                                        f"closest KDL's peer found, {kdl['best']} m (at most "
                                        f"{LBRM_SMOKE_LEFT_RATIO})")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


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


def ratio(a, b, digits=2):
    return f"{a / b:.{digits}f}" if b else "-"


def full(peer, robots, workdir, random_count, other_count, seed, lbrm, backend):
    rows, failures = [], []
    for name in ROBOTS:
        chain_path = write_chain(robots, workdir, name)
        chain = urdf_chain.read_chain(os.path.join(robots, ROBOTS[name][0]), tip=ROBOTS[name][1])
        for set_name in ROBOTS[name][2]:
            count = random_count if set_name == "random" else other_count
            peer_dump = os.path.join(workdir, f"peer-{name}-{set_name}-{count}.txt")
            for solver in SOLVERS:
                figures = run(peer, chain_path, set_name, solver, count, seed,
                              dump_targets=peer_dump if solver == "nr_jl" else None)
                sys.stdout.write(figures["text"])
                rows.append((name, set_name, count, solver, figures))
            if not lbrm or name not in LBRM_MODELS:
                continue
            for variant, (_, sets) in LBRM_RUNS.items():
                if set_name not in sets:
                    continue
                figures, fails = lbrm_case(lbrm, name, chain, set_name, variant, count, seed,
                                           backend, workdir, peer_dump)
                sys.stdout.write(figures["text"])
                failures += fails
                rows.append((name, set_name, count, "lbrm " + variant, figures))
    print("\n| robot | set | targets | solver | success % | mean ms | median ms | p95 ms | "
          "mean iter | limit viol. | left m (best, bound m) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, set_name, count, solver, f in rows:
        if "best" in f:
            left = f"{f['left']:.3f} ({f['best']:.3f}, {f['bound']:.3f})"
        elif "left" in f:
            left = f"{f['left']:.3f} (-, {f['bound']:.3f})"
        else:
            left = ""
        iterations = (f"{f['mean_iter']:.1f} ({f['newton']:.0f} Newton)" if "newton" in f
                      else f"{f['mean_iter']:.1f}")
        print(f"| {name} | {set_name} | {count} | {solver} | {f['success']:.2f} | "
              f"{f['mean_ms']:.3f} | {f['median_ms']:.3f} | {f['p95_ms']:.3f} | "
              f"{iterations} | {int(f['limit_violations'])} | {left} |")
    lbrm_rows = [r for r in rows if r[3].startswith("lbrm ")]
    if lbrm_rows:
        print(f"\nlbrm (--backend {backend}) / KDL, per KDL solver: success ratio / mean time "
              "ratio / mean_iter ratio (lbrm's integration steps against KDL's iterations):")
        print("\n| robot | set | lbrm | " + " | ".join(SOLVERS) + " |")
        print("|---|---|---|" + "---|" * len(SOLVERS))
        for name, set_name, _, solver, f in lbrm_rows:
            cells = []
            for kdl in SOLVERS:
                k = next(r[4] for r in rows if r[:2] == (name, set_name) and r[3] == kdl)
                cells.append(f"{ratio(f['success'], k['success'])} / "
                             f"{ratio(f['mean_ms'], k['mean_ms'], 1)} / "
                             f"{ratio(f['mean_iter'], k['mean_iter'])}")
            print(f"| {name} | {set_name} | {solver[5:]} | " + " | ".join(cells) + " |")
        unreachable = [r for r in lbrm_rows if r[1] == "unreachable"]
        if unreachable:
            print("\nunreachable set, mean distance left (m) against the lower bound (distance "
                  "from the shoulder's circle less the reach, as lbrm prints it and "
                  "ik_lbrm.shoulder_bound computes it from the URDF), against the closest KDL's "
                  "peer found within the limits (best) and against KDL LMA's:")
            print("\n| robot | lbrm | left | lower bound | left / bound | best (KDL) | "
                  "left / best | KDL LMA left | left / LMA's |")
            print("|---|---|---|---|---|---|---|---|---|")
            for name, _, _, solver, f in unreachable:
                k = next(r[4] for r in rows if r[:2] == (name, "unreachable") and r[3] == "lma")
                print(f"| {name} | {solver[5:]} | {f['left']:.4f} | {f['bound_exact']:.4f} | "
                      f"{ratio(f['left'], f['bound_exact'], 3)} | {k['best']:.4f} | "
                      f"{ratio(f['left'], k['best'], 3)} | {k['left']:.4f} | "
                      f"{ratio(f['left'], k['left'], 3)} |")
    print("\npublished (TRAC-IK v1.4.6, 10,000 random targets, 5 ms wall time per query):")
    for name, table in PUBLISHED.items():
        print(f"  {name}: " + ", ".join(f"{k} {v:.2f} %" for k, v in table.items()))
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--peer", required=True, help="the ik_peer executable")
    ap.add_argument("--lbrm", help="the lbrm executable: also run lbrm's own IK")
    ap.add_argument("--backend", default="jit", choices=("vm", "jit", "tiered"),
                    help="lbrm ik's back end in the full run (the smoke uses vm)")
    ap.add_argument("--robots", default=os.path.join(HERE, "..", "..", "..", "shared", "robots"))
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--random", type=int, default=1000, help="targets of the random set")
    ap.add_argument("--others", type=int, default=200, help="targets of the other sets")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    try:
        if args.smoke and args.lbrm:
            return lbrm_smoke(args.lbrm, args.peer, args.robots, args.workdir)
        if args.smoke:
            return smoke(args.peer, write_chain(args.robots, args.workdir, "iiwa14"))
        return full(args.peer, args.robots, args.workdir, args.random, args.others, args.seed,
                    args.lbrm, args.backend)
    except (BenchError, ik_lbrm.LbrmError, urdf_chain.ChainError, OSError) as e:
        print(f"ik_bench.py: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
