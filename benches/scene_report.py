"""Obstacle benchmarks (issue 16): planted scenes and paths, with SciPy SLSQP beside.

    python benches/scene_report.py           # full sizes, a few minutes on an idle machine
    python benches/scene_report.py --quick   # small sizes, well under a minute

1. planted scenes (benches/planted.py: unit links, 8 obstacles, half of them bare segments and
   half capsules of radius 0.05 kept 0.02 apart), n = 8 and 20, seeds zeros: the share solved
   collision-free with ``starts=1`` and ``starts=8``, and the cost per target against the plain
   solve without ``scene=`` on the same targets;
2. SciPy SLSQP (benches/slsqp_scene.py) on the first of those scenes (30 and 10; 3 and 2 with
   --quick: about a second each), started from the plain sweep's answer (on the target,
   colliding; from the straight arm, a singular pose, SLSQP's first subproblem fails): its share
   and time per target against planarik's ``starts=8``;
3. planted paths (a smooth collision-free motion, 50 points, 8 obstacles clear of it), n = 8
   and 20: ``plan_batch(..., scene=, seeding="graph")`` against ``"previous"``, the share of
   paths with every point status 0 and every transition certified, and the cost per point
   against the plan without a scene with ``Objective("link")``;
4. self-collision: the 12-link circle (``examples/circle_12_links.py``, 5 loops, "previous"):
   poses whose links cross, without and with ``scene=Scene()``.

A pose counts as solved when its status is 0 and, checked here, it is on its target (to 1e-9 x
reach) and ``planarik.clearance`` finds it at least ``scene.clearance`` from everything
(``slsqp_scene.on_target_and_clear``, the same rule as SLSQP's). Each scene has its own target,
so every call solves one target (or plans one path), planarik's and the plain solve's alike;
calls run on one thread, interleaved, best of a few rounds. Each row prints its target from
:data:`GOALS` and PASS or MISS ("-" for a baseline). Where the issue's own numbers were not
at hand, the targets are the project's (planted scenes: >= 90% collision-free with one start,
>= 99% with 8; cost <= 100x the plain solve; >= 100x faster than SLSQP at its success or better;
planted paths: >= 95% all clear and certified with "graph", at <= 20x the optimised plan's cost
per point; the 12-link circle: 0 crossing poses), set in :data:`GOALS` alone.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from cases import machine  # noqa: E402
from planted import path_cases, scene_cases  # noqa: E402
from slsqp_scene import on_target_and_clear, slsqp_solve  # noqa: E402

import planarik  # noqa: E402
from planarik import paths  # noqa: E402
from planarik.compare import repeat_loop  # noqa: E402

#: No obstacles, only the links kept from each other.
SELF = planarik.Scene(self_collision=True)
#: Every row's goal: ``{name: (shown, test of the measured value)}``, in one place.
GOALS = {
    "solved, starts=1": (">= 90%", lambda share: share >= 0.90),
    "solved, starts=8": (">= 99%", lambda share: share >= 0.99),
    "false status 0": ("= 0", lambda count: count == 0),
    "cost, starts=1": ("<= 100x", lambda ratio: ratio <= 100),
    "cost, starts=8": ("<= 100x", lambda ratio: ratio <= 100),
    "vs SLSQP, solved": (">= SLSQP", lambda shares: shares[0] >= shares[1]),
    "vs SLSQP, speed": (">= 100x", lambda ratio: ratio >= 100),
    "paths, graph": (">= 95%", lambda share: share >= 0.95),
    "refuted transitions": ("= 0", lambda count: count == 0),
    "path cost, graph": ("<= 20x", lambda ratio: ratio <= 20),
    "path cost, previous": ("-", lambda ratio: True),
    "crossing poses, scene": ("= 0", lambda count: count == 0),
    "drift, objective": ("< 1e-6 rad", lambda drift: drift < 1e-6),
}
#: A certified transition is sampled at this many points to try to refute it.
REFUTE_SAMPLES = 32


@dataclass(frozen=True)
class Sizes:
    scenes: dict  # n -> planted scenes
    slsqp: dict  # n -> scenes SLSQP solves (the first of table 1's)
    paths: dict  # n -> planted paths
    rounds: int


QUICK = Sizes(scenes={8: 20, 20: 10}, slsqp={8: 3, 20: 2}, paths={8: 3, 20: 2}, rounds=1)
FULL = Sizes(scenes={8: 500, 20: 200}, slsqp={8: 30, 20: 10}, paths={8: 40, 20: 15}, rounds=3)


def check(goals, label, measured, goal=None, value=None):
    """Print one row: what was measured, its goal and PASS/MISS, and record the outcome; a row
    without a goal (a baseline) prints "-" and is not recorded."""
    if goal is None:
        print(f"  {label:<48} {measured:<42} target -")
        return
    shown, test = GOALS[goal]
    passed = bool(test(value))
    goals.append((label, passed))
    print(f"  {label:<48} {measured:<42} target {shown:<9} {'PASS' if passed else 'MISS'}")


def timed(contenders, rounds):
    """``{name: (best seconds of one pass over its calls, that pass's results)}``; the
    contenders' passes interleaved round by round."""
    best = {name: (math.inf, None) for name in contenders}
    for _ in range(rounds):
        for name, calls in contenders.items():
            t0 = time.perf_counter()
            out = [call() for call in calls]
            seconds = time.perf_counter() - t0
            if seconds < best[name][0]:
                best[name] = (seconds, out)
    return best


def share(mask):
    return f"{np.mean(mask):.1%} of {len(mask)}"


# --- 1 and 2: planted scenes, and SLSQP on them --------------------------------------------


def solve_calls(cases, with_scene, starts=1):
    """One call per planted case: its target from straight (seeds zeros), one thread, with the
    case's scene and ``starts`` or without either."""

    def call(case):
        lengths, _, target, scene = case
        extra = {"scene": scene, "starts": starts} if with_scene else {}
        return planarik.solve_batch(
            lengths, np.zeros(len(lengths)), target[None], threads=1, **extra
        )

    return [lambda c=c: call(c) for c in cases]


def judged(cases, results):
    """(solved, false status 0): per case, status 0 and checked; status 0 but not."""
    status = np.array([int(r.status[0]) for r in results])
    ok = np.array(
        [
            bool(on_target_and_clear(c[0], r.link_angles[0], c[2], c[3]))
            for c, r in zip(cases, results)
        ]
    )
    return (status == 0) & ok, (status == 0) & ~ok


def table_scenes(n, cases, rounds, goals):
    print(f"\n1. planted scenes, n={n}: {len(cases)} scenes, seeds zeros, one target per call")
    contenders = {"plain": solve_calls(cases, with_scene=False)}
    for k in (1, 8):
        contenders[f"starts={k}"] = solve_calls(cases, with_scene=True, starts=k)
    best = timed(contenders, rounds)
    plain_s, plain = best["plain"]
    collides = [
        float(planarik.clearance(c[0], r.link_angles[0], c[3]).distance) < c[3].clearance
        for c, r in zip(cases, plain)
    ]
    print(f"  the plain sweep's answer collides on {share(collides)} (planted so)")
    per_plain = plain_s / len(cases) * 1e6
    for k in (1, 8):
        seconds, results = best[f"starts={k}"]
        solved, false0 = judged(cases, results)
        status4 = sum(int(r.status[0]) == planarik.STATUS_COLLISION for r in results)
        check(
            goals,
            f"n={n} starts={k}: solved collision-free",
            f"{share(solved)} ({status4} status 4)",
            f"solved, starts={k}",
            float(np.mean(solved)),
        )
        check(
            goals,
            f"n={n} starts={k}: false status 0",
            f"{int(false0.sum())}",
            "false status 0",
            int(false0.sum()),
        )
        per = seconds / len(cases) * 1e6
        check(
            goals,
            f"n={n} starts={k}: cost per target",
            f"{per:.1f} vs plain {per_plain:.2f} us = {per / per_plain:.1f}x",
            f"cost, starts={k}",
            per / per_plain,
        )


def table_slsqp(n, cases, rounds, goals):
    print(
        f"\n2. SciPy SLSQP, n={n}, the first {len(cases)} scenes of table 1, from the plain "
        "sweep's answer, least motion"
    )
    try:
        import scipy
    except ImportError:
        print("  scipy is not installed (the bench extra): skipped")
        return
    runs = []
    for lengths, _, target, scene in cases:
        start = planarik.solve_batch(lengths, np.zeros(n), target[None]).link_angles[0]
        runs.append(slsqp_solve(lengths, start, target, scene))
    slsqp_share = float(np.mean([r.success for r in runs]))
    slsqp_s = sum(r.seconds for r in runs) / len(runs)
    exits = sorted(Counter((r.status, r.message) for r in runs).items())
    print(
        f"  scipy {scipy.__version__}, SLSQP's exits: "
        + "; ".join(f"{count} x {status} {message!r}" for (status, message), count in exits)
    )
    check(goals, f"n={n}: SLSQP solved", f"{slsqp_share:.1%}, {slsqp_s * 1e3:.1f} ms per target")
    calls = solve_calls(cases, with_scene=True, starts=8)
    seconds, results = timed({"starts=8": calls}, rounds)["starts=8"]
    solved, _ = judged(cases, results)
    ours = float(np.mean(solved))
    check(
        goals,
        f"n={n}: planarik starts=8 vs SLSQP, solved",
        f"{ours:.1%} vs {slsqp_share:.1%} of {len(cases)}",
        "vs SLSQP, solved",
        (ours, slsqp_share),
    )
    per = seconds / len(cases)
    check(
        goals,
        f"n={n}: planarik starts=8 vs SLSQP, speed",
        f"{per * 1e6:.0f} us vs {slsqp_s * 1e3:.1f} ms = {slsqp_s / per:.0f}x",
        "vs SLSQP, speed",
        slsqp_s / per,
    )


# --- 3: planted paths -----------------------------------------------------------------------


OBJECTIVE = planarik.Objective("link")


def plan_calls(cases, seeding, with_scene=False, objective=None):
    """One call per planted path from its motion's first pose, one thread, in the case's scene
    or none."""

    def call(case):
        lengths, q_motion, path, scene = case
        extra = {"scene": scene} if with_scene else {}
        return planarik.plan_batch(
            lengths, q_motion[0], path, seeding=seeding, objective=objective, threads=1, **extra
        )

    return [lambda c=c: call(c) for c in cases]


def refuted(lengths, q0, q, certified, scene):
    """How many certified transitions have a sampled pose closer than ``scene.clearance``: the
    straight motion in link angles into each point, from the previous one (``q0`` for the
    first), each angle the short way round (the core returns angles wrapped)."""
    before = np.vstack([q0[None], q[:-1]])
    step = np.pi - np.mod(np.pi - (q - before), 2.0 * np.pi)  # wrapped to (-pi, pi]
    s = (np.arange(1, REFUTE_SAMPLES) / REFUTE_SAMPLES)[:, None, None]
    samples = before + s * step  # (samples, M, n)
    collides = (planarik.clearance(lengths, samples, scene).distance < scene.clearance).any(axis=0)
    return int(np.count_nonzero(collides & certified))


def table_paths(n, cases, rounds, goals):
    points = len(cases[0][2])
    print(f"\n3. planted paths, n={n}: {len(cases)} paths of {points} points, from the first pose")
    contenders = {"objective": plan_calls(cases, seeding="previous", objective=OBJECTIVE)}
    seedings = ("graph", "previous")
    for seeding in seedings:
        contenders[seeding] = plan_calls(cases, seeding=seeding, with_scene=True)
    best = timed(contenders, rounds)
    per_objective = best["objective"][0] / (len(cases) * points) * 1e6
    for seeding in seedings:
        seconds, plans = best[seeding]
        whole, wrong = [], 0
        for (lengths, q_motion, path, scene), plan in zip(cases, plans):
            q, certified = plan.link_angles[0], np.asarray(plan.transition_clear)[0]
            ok = on_target_and_clear(lengths, q, path, scene)
            whole.append(bool((plan.status[0] == 0).all() and certified.all() and ok.all()))
            wrong += refuted(lengths, q_motion[0], q, certified, scene)
        label = f"n={n} {seeding}: all points 0, all moves certified"
        if seeding == "graph":
            check(goals, label, share(whole), "paths, graph", float(np.mean(whole)))
        else:
            check(goals, label, share(whole))
        check(
            goals,
            f"n={n} {seeding}: certified moves refuted by samples",
            f"{wrong}",
            "refuted transitions",
            wrong,
        )
        per = seconds / (len(cases) * points) * 1e6
        check(
            goals,
            f"n={n} {seeding}: cost per point",
            f"{per:.1f} vs objective {per_objective:.2f} us = {per / per_objective:.1f}x",
            f"path cost, {seeding}",
            per / per_objective,
        )


# --- 4: self-collision on the 12-link circle --------------------------------------------------


def table_self_collision(goals):
    lengths = np.linspace(1.4, 0.6, 12)  # as examples/circle_12_links.py
    q0 = np.radians(np.linspace(120, -60, 12))
    start = planarik.PlanarArm(lengths).end_effector(q0)
    looped = repeat_loop(paths.circle(start - (0.0, 2.0), 2.0, 72, start_angle=math.pi / 2), 5)
    print(f"\n4. self-collision: the 12-link circle (r=2, 72 steps, 5 loops), {len(looped)} points")
    plain = planarik.plan_batch(lengths, q0, looped, seeding="previous", threads=1).link_angles[0]
    crossing = int(np.count_nonzero(planarik.clearance(lengths, plain, SELF).distance < 0))
    print(f"  without scene=: {crossing} of {len(looped)} poses cross themselves")
    plan = planarik.plan_batch(lengths, q0, looped, seeding="previous", scene=SELF, threads=1)
    q = plan.link_angles[0]
    crossing = int(np.count_nonzero(planarik.clearance(lengths, q, SELF).distance < 0))
    status4 = np.count_nonzero(plan.status[0] == planarik.STATUS_COLLISION)
    measured = f"{crossing} of {len(looped)} ({status4} status 4, "
    measured += f"{np.mean(plan.transition_clear[0]):.1%} moves certified)"
    check(goals, "with scene=Scene(): crossing poses", measured, "crossing poses, scene", crossing)
    # With an objective breaking the self-motion's ties, the loops come back (drift).
    arm, m = planarik.PlanarArm(lengths), len(looped) // 5 + 1
    for measure in ("link", "joint"):
        objective = planarik.Objective(measure)
        plan = arm.plan(q0, looped, "previous", objective=objective, scene=SELF)
        theta = plan.joint_angles
        ends = theta[(m - 1) * np.arange(1, 6)]
        drift = float(np.max(np.abs(planarik.wrap(ends - theta[0]))))
        crossing = int(
            np.count_nonzero(planarik.clearance(lengths, plan.link_angles, SELF).distance < 0)
        )
        measured = f"{drift:.2e} rad after 5 loops, {crossing} crossing poses"
        check(goals, f"with Objective({measure!r}): drift", measured, "drift, objective", drift)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    args = parser.parse_args(argv)
    sizes = QUICK if args.quick else FULL
    print("machine: " + machine(("numpy", "scipy")))
    goals = []
    for n, count in sizes.scenes.items():
        cases = scene_cases(n, count, seed=1600 + n)
        table_scenes(n, cases, sizes.rounds, goals)
        table_slsqp(n, cases[: sizes.slsqp[n]], sizes.rounds, goals)
    for n, count in sizes.paths.items():
        table_paths(n, path_cases(n, count, seed=1650 + n), sizes.rounds, goals)
    table_self_collision(goals)
    passed = sum(p for _, p in goals)
    print(
        f"\n{passed} PASS, {len(goals) - passed} MISS"
        + (" (--quick: small sizes, the shares are coarse)" if args.quick else "")
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
