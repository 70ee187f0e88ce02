"""Redundancy-resolution benchmarks: the targets of issue 14 ("The optimiser at the sweep's
speed") against the peers, and those of issue 8 ("Targets").

    python benches/redundancy_report.py            # issue 14's table, under ~10 minutes idle
    python benches/redundancy_report.py --quick    # small sizes, well under a minute
    python benches/redundancy_report.py --issue 8  # issue 8's tables (quality, limits, speed,
                                                   # drift); --issue all prints both

Issue 14's rows, each with the measured number and PASS/MISS against its goal:

1. limits only (+-100 and +-45 deg on theta_2..n, theta_1 free), n = 5, 20, 100, targets the
   end effectors of random poses within the limits, random seeds, ``starts=1``: the share
   within the limits, the cost per target against the plain solve, and, on the same targets,
   Robotics Toolbox's C++ ``ik_LM(joint_limits=True)`` and a Pinocchio damped-least-squares
   loop clipped to the limits;
2. ``starts=8`` with limits only: its cost against ``starts=1`` on the rows ``starts=1``
   solved, and the share of those rows whose pose it changed;
3. objectives (link and joint manipulability), n = 5, no limits: cost against the plain solve,
   ``starts=8`` against multi-start SciPy SLSQP's best, and ``starts=8`` against ``starts=1``;
4. the paper's path, ``starts=8``, link measure, both seedings: every point within 0.1% of the
   best pose, and the largest joint step with "previous";
5. plans at n = 5: the optimised "previous" plan per point against the plain one, and plans
   with limits along paths traced by smooth motions within them (status 3, joint steps);
6. drift after 5 loops of the 12-link circle with "previous" and each measure;
7. false status 3 on targets planted inside +-100 deg, +-45 deg and arc limits crossing +-pi,
   n = 2, 3, 5, 20, and n = 1000 with every joint within +-0.01 rad;
8. thread scaling of the plain solve, planarik against the Numba sweep.

Contenders are timed interleaved in this process, on one thread, best of a few rounds. A peer
that is not installed is skipped with "not installed" (``pip install ".[bench]"`` brings
them all). Every check of a result (end effector, limits, manipulability, joint steps) is
recomputed here with NumPy from the returned angles.
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import numba_sweep  # noqa: E402
from cases import annulus_points, arm, machine, plan_case, solve_case  # noqa: E402

import planarik  # noqa: E402
from planarik import Objective, paths  # noqa: E402
from planarik.compare import compare, repeat_loop  # noqa: E402
from planarik.paper import example as paper_example  # noqa: E402

WITHIN = 1e-3  # "within 0.1% of the best pose"
LIMIT_DEG = 100.0
EXACT = 1e-12  # x reach: the end-effector contract
KEPT = 1e-9  # rad: a pose "within the limits" when its recomputed violation is at most this


# --- NumPy kinematics -------------------------------------------------------------------------


def end_effector(lengths, q):
    """(..., 2) end effector of link angles ``q`` (..., n)."""
    return np.stack([(lengths * np.cos(q)).sum(-1), (lengths * np.sin(q)).sum(-1)], axis=-1)


def joint_angles(q):
    return np.concatenate([q[..., :1], np.diff(q, axis=-1)], axis=-1)


def wrap(x):
    """Angles wrapped to ``(-pi, pi]``, any shape."""
    return np.pi - np.mod(np.pi - np.asarray(x, dtype=np.float64), 2.0 * np.pi)


def limit_violation(q, limits):
    """(...,) how far each pose's joint angles are beyond ``limits``, radians, as the core reads
    them: two finite bounds are the arc from ``lower`` counter-clockwise to ``upper`` (the
    distance is along the circle to the nearer end), one infinite bound leaves that side free
    and the other is compared with the angle wrapped to ``(-pi, pi]``."""
    theta = joint_angles(q)
    lower, upper = limits[:, 0], limits[:, 1]
    arc = np.isfinite(lower) & np.isfinite(upper)
    start = np.where(arc, lower, 0.0)
    past = np.mod(theta - start, 2.0 * np.pi)  # along the arc from its start, in [0, 2 pi)
    span = np.where(arc, upper - lower, 2.0 * np.pi)
    outside = np.where(past <= span, 0.0, np.minimum(past - span, 2.0 * np.pi - past))
    below = np.where(np.isfinite(lower), lower - wrap(theta), 0.0)
    above = np.where(np.isfinite(upper), wrap(theta) - upper, 0.0)
    one_sided = np.maximum(np.maximum(below, above), 0.0)
    return np.where(arc, outside, one_sided).max(-1)


def log_manipulability(lengths, q, wrt):
    """(...,) ``log sqrt(det(J J^T))`` from the 2 x n Jacobian itself."""
    q = np.asarray(q)
    jac = np.stack([-lengths * np.sin(q), lengths * np.cos(q)], axis=-2)  # (..., 2, n)
    if wrt == "joint":
        jac = np.cumsum(jac[..., ::-1], axis=-1)[..., ::-1]
    det = np.linalg.det(jac @ np.swapaxes(jac, -1, -2))
    with np.errstate(divide="ignore"):
        return 0.5 * np.log(np.maximum(det, 0.0))


def limits_of(n, degrees=LIMIT_DEG):
    """Joint 1 free, ``+-degrees`` on joints 2..n (radians)."""
    bound = math.radians(degrees)
    return np.array([[-np.inf, np.inf]] + [[-bound, bound]] * (n - 1))


def feasible_poses(n, count, rng, degrees=LIMIT_DEG):
    """(count, n) link angles of random poses within the limits of :func:`limits_of`."""
    bound = math.radians(degrees)
    theta = np.column_stack(
        [rng.uniform(-np.pi, np.pi, count), rng.uniform(-bound, bound, (count, n - 1))]
    )
    return np.cumsum(theta, axis=1)


def best_time(fn, rounds=3):
    """(best seconds of ``rounds`` calls, the last result)."""
    best, out = math.inf, None
    for _ in range(rounds):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


# --- (a) the SLSQP reference ------------------------------------------------------------------


def _objective_and_gradient(lengths, wrt):
    """``f(q) = -log m(q)`` and its gradient in link angles, for ``scipy.optimize.minimize``."""

    def fun(q):
        c = np.stack([-lengths * np.sin(q), lengths * np.cos(q)])  # (2, n): dp/dq_i
        d = np.stack([-lengths * np.cos(q), -lengths * np.sin(q)])  # dc_i/dq_i
        cols = np.cumsum(c[:, ::-1], axis=1)[:, ::-1] if wrt == "joint" else c
        a = cols @ cols.T
        det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
        if not det > 0.0:
            return 1e3, np.zeros_like(q)
        inv = np.array([[a[1, 1], -a[0, 1]], [-a[1, 0], a[0, 0]]]) / det
        # d(log m)/dq_j = P_j^T A^-1 d_j, with P_j = c_j (link) or sum_{k <= j} s_k (joint).
        p = np.cumsum(cols, axis=1) if wrt == "joint" else c
        grad = np.einsum("ij,ik,kj->j", p, inv, d)
        return -0.5 * math.log(det), -grad

    return fun


def slsqp_best(lengths, target, wrt, starts, rng):
    """Best ``log m`` over ``starts`` SLSQP runs from random link angles whose result is on
    the target (to 1e-9 x reach); -inf if none is. Also the number of runs that converged."""
    from scipy.optimize import minimize

    reach = float(lengths.sum())
    fun = _objective_and_gradient(lengths, wrt)
    constraint = {
        "type": "eq",
        "fun": lambda q: end_effector(lengths, q) - target,
        "jac": lambda q: np.stack([-lengths * np.sin(q), lengths * np.cos(q)]),
    }
    best, converged = -math.inf, 0
    for q0 in rng.uniform(-np.pi, np.pi, (starts, lengths.size)):
        res = minimize(
            fun,
            q0,
            jac=True,
            method="SLSQP",
            constraints=[constraint],
            options={"maxiter": 500, "ftol": 1e-13},
        )
        miss = float(np.hypot(*(end_effector(lengths, res.x) - target)))
        if miss <= 1e-9 * reach:
            converged += 1
            best = max(best, float(log_manipulability(lengths, res.x, wrt)))
    return best, converged


def quality_paper(slsqp_starts):
    """Rows per (measure, planarik run) on the paper's path: worst ratio to SLSQP's best."""
    ex = paper_example()
    lengths = ex.arm.lengths
    rng = np.random.default_rng(8)
    rows, detail = [], {}
    for wrt in ("link", "joint"):
        ref = np.array([slsqp_best(lengths, t, wrt, slsqp_starts, rng)[0] for t in ex.path])
        detail[wrt, "SLSQP best"] = np.exp(ref)
        runs = {
            "initial": ex.arm.plan(ex.q0, ex.path, objective=Objective(wrt)).link_angles,
            "previous": ex.arm.plan(
                ex.q0, ex.path, seeding="previous", objective=Objective(wrt)
            ).link_angles,
            "solve starts=8": planarik.solve_batch(
                lengths, ex.q0, ex.path, objective=Objective(wrt), starts=8
            ).link_angles,
        }
        for name, q in runs.items():
            # manipulability ratio = exp(log m - log m_ref)
            ratio = np.exp(log_manipulability(lengths, q, wrt) - ref)
            rows.append((wrt, name, len(ex.path), int((ratio >= 1 - WITHIN).sum()), ratio))
            detail[wrt, name] = np.exp(log_manipulability(lengths, q, wrt))
    return rows, detail


def quality_random(targets, slsqp_starts):
    """Rows per (measure, n): share of targets within 0.1% of SLSQP's best with starts=8."""
    rows = []
    for wrt in ("link", "joint"):
        for n in range(5, 13):
            rng = np.random.default_rng(100 + n)
            lengths = arm(n)
            points = annulus_points(lengths, targets, rng)
            seeds = rng.uniform(-np.pi, np.pi, (targets, n))
            t_pk, result = best_time(
                lambda lengths=lengths, seeds=seeds, points=points, wrt=wrt: planarik.solve_batch(
                    lengths, seeds, points, objective=Objective(wrt), starts=8, threads=1
                ),
                rounds=1,
            )
            q = result.link_angles
            exact = np.hypot(*(end_effector(lengths, q) - points).T).max() <= EXACT * lengths.sum()
            t0 = time.perf_counter()
            ref = np.array([slsqp_best(lengths, t, wrt, slsqp_starts, rng)[0] for t in points])
            t_ref = time.perf_counter() - t0
            ratio = np.exp(log_manipulability(lengths, q, wrt) - ref)
            rows.append(
                dict(
                    wrt=wrt,
                    n=n,
                    targets=targets,
                    within=int((ratio >= 1 - WITHIN).sum()),
                    better=int((ratio > 1 + WITHIN).sum()),
                    worst=float(ratio.min()),
                    exact=bool(exact) and bool((result.status == 0).all()),
                    us=t_pk / targets * 1e6,
                    ref_ms=t_ref / targets * 1e3,
                )
            )
    return rows


# --- (b) limits -------------------------------------------------------------------------------


def rtb_robot(lengths, limits):
    """Robotics Toolbox ETS of the planar arm with ``qlim`` (joint 1: [-2 pi, 2 pi])."""
    import roboticstoolbox as rtb

    # One ETS of the whole list: ETS * ETS products of two-element links do not renumber the
    # joints (every joint prints as q0 in roboticstoolbox 1.5.0).
    elements = []
    for k, length in enumerate(lengths):
        lo, hi = limits[k]
        qlim = [-2 * np.pi, 2 * np.pi] if not np.isfinite([lo, hi]).all() else [lo, hi]
        elements += [rtb.ET.Rz(qlim=qlim), rtb.ET.tx(float(length))]
    ets = rtb.ETS(elements)
    assert ets.n == len(lengths)
    return ets


def rtb_solve(ets, seeds_theta, targets, tol=1e-6):
    """``(joint angles (B, n), success (B,), seconds)`` of ``ik_LM`` with joint limits (``tol``
    bounds its residual ``E = e^T e / 2``: 1e-6, its default, allows a miss of 1.4e-3)."""
    mask = np.array([1.0, 1.0, 0.0, 0.0, 0.0, 0.0])  # position in the plane only
    poses = []
    for x, y in targets:
        pose = np.eye(4)
        pose[:2, 3] = x, y
        poses.append(pose)
    q = np.empty_like(seeds_theta)
    ok = np.zeros(len(targets), dtype=bool)
    t0 = time.perf_counter()
    for i, (pose, seed) in enumerate(zip(poses, seeds_theta)):
        sol = ets.ik_LM(pose, q0=seed, mask=mask, joint_limits=True, tol=tol)
        q[i], ok[i] = sol.q, sol.success
    return q, ok, time.perf_counter() - t0


def limits_case(n, count, rtb_count):
    """Rows for one arm size: planarik with starts=1 and 8 (and plain), rtb if installed."""
    rng = np.random.default_rng(500 + n)
    lengths = arm(n)
    limits = limits_of(n)
    targets = end_effector(lengths, feasible_poses(n, count, rng))
    seeds = feasible_poses(n, count, rng)  # a robot's current pose keeps its limits
    reach = float(lengths.sum())
    rows = []
    t_plain, plain = best_time(
        lambda: planarik.solve_batch(lengths, seeds, targets, threads=1), rounds=2
    )
    rows.append(_limits_row(n, "planarik plain (no limits)", lengths, targets, plain, t_plain))
    for starts in (1, 8):
        t, res = best_time(
            lambda starts=starts: planarik.solve_batch(
                lengths, seeds, targets, limits=limits, starts=starts, threads=1
            ),
            rounds=1,
        )
        rows.append(_limits_row(n, f"planarik limits starts={starts}", lengths, targets, res, t))
        rows[-1]["status3"] = int(np.count_nonzero(res.status == planarik.STATUS_OUTSIDE_LIMITS))
    if rtb_count:
        try:
            ets = rtb_robot(lengths, limits)
        except ImportError:
            return rows, None
        k = min(rtb_count, count)
        for tol in (1e-6, 1e-20):
            theta, ok, seconds = rtb_solve(ets, joint_angles(seeds[:k]), targets[:k], tol)
            q = np.cumsum(theta, axis=1)
            miss = np.hypot(*(end_effector(lengths, q) - targets[:k]).T)
            good = ok & (limit_violation(q, limits) <= 1e-9)
            rows.append(
                dict(
                    n=n,
                    impl=f"rtb ik_LM joint_limits tol={tol:g}",
                    targets=k,
                    within=int(good.sum()),
                    us=seconds / k * 1e6,
                    miss=float(miss[ok].max()) if ok.any() else math.nan,
                    status3=None,
                )
            )
    return rows, reach


def _limits_row(n, impl, lengths, targets, res, seconds):
    q = res.link_angles
    miss = np.hypot(*(end_effector(lengths, q) - targets).T)
    ok = (miss <= EXACT * lengths.sum()) & (limit_violation(q, limits_of(len(lengths))) <= 1e-12)
    return dict(
        n=n,
        impl=impl,
        targets=len(targets),
        within=int(ok.sum()),
        us=seconds / len(targets) * 1e6,
        miss=float(miss.max()),
        status3=None,
    )


# --- (c) speed --------------------------------------------------------------------------------


def speed(paths_count):
    """Rows: us per point of "previous" plans at n = 5 on one thread, plain and optimised."""
    lengths, q0, path = plan_case(5, paths_count, 101)
    points = path.shape[0] * path.shape[1]
    rows = {}
    for label, kwargs in (
        ("plain", {}),
        ("objective link", {"objective": Objective("link")}),
        ("objective joint", {"objective": Objective("joint")}),
        ("limits +-100 deg", {"limits": limits_of(5)}),
        ("objective link, limits", {"objective": Objective("link"), "limits": limits_of(5)}),
    ):
        for seeding in ("previous", "initial"):
            t, res = best_time(
                lambda seeding=seeding, kwargs=kwargs: planarik.plan_batch(
                    lengths, q0, path, seeding=seeding, threads=1, **kwargs
                ),
                rounds=3,
            )
            miss = np.hypot(*(end_effector(lengths, res.link_angles) - path).reshape(-1, 2).T)
            rows[label, seeding] = dict(
                us=t / points * 1e6,
                exact=bool(miss.max() <= EXACT * lengths.sum()),
                status=np.bincount(res.status.ravel(), minlength=4).tolist(),
            )
    return rows, points


# --- (d) drift --------------------------------------------------------------------------------


def drift_cases():
    """``{arm name: Comparison}`` of 5 loops of a circle, plain and with both objectives."""
    seedings = (
        "initial",
        "previous",
        "initial+link",
        "previous+link",
        "initial+joint",
        "previous+joint",
    )
    out = {}
    paper = planarik.PlanarArm([4.0, 3.5, 3.0, 2.5, 2.0])
    q0 = np.radians([150, 90, 80, 60, 40])
    start = paper.end_effector(q0)
    circle = paths.circle(start - (0.0, 2.0), 2.0, 36, start_angle=math.pi / 2)
    out["paper arm, circle r=2, 36 steps"] = compare(paper, q0, circle, seedings, loops=5)
    twelve = planarik.PlanarArm(np.linspace(1.4, 0.6, 12))
    q0 = np.radians(np.linspace(120, -60, 12))
    start = twelve.end_effector(q0)
    circle = paths.circle(start - (0.0, 2.0), 2.0, 72, start_angle=math.pi / 2)
    out["12 links, circle r=2, 72 steps"] = compare(twelve, q0, circle, seedings, loops=5)
    return out


# --- issue 8: the report's tables (a)-(d) --------------------------------------------------


def _issue8_quality(quick, goals):
    """(a): the manipulability of planarik's pose against SLSQP's best."""
    print("\n(a) quality: manipulability of planarik's pose / SLSQP's best (0.1% = within)")
    try:
        import scipy  # noqa: F401

        have_scipy = True
    except ImportError as exc:
        have_scipy = False
        print(f"  skipped: scipy is not installed ({exc})")
    if have_scipy:
        slsqp_starts = 8 if quick else 16
        print(f"  paper's path (11 points), SLSQP best of {slsqp_starts} random starts per point")
        print(f"  {'measure':<8} {'planarik run':<16} {'within':>8} {'worst ratio':>12}")
        worst_paper = {}
        paper_rows, detail = quality_paper(slsqp_starts)
        for wrt, name, total, within, ratio in paper_rows:
            print(f"  {wrt:<8} {name:<16} {within:>4}/{total:<3} {ratio.min():>12.6f}")
            worst_paper.setdefault(wrt, []).append((within == total, name, ratio.min()))
        print("  manipulability per path point:")
        for (wrt, name), values in detail.items():
            print(f"    {wrt:<6} {name:<15} " + " ".join(f"{v:8.4f}" for v in values))
        for wrt, runs in worst_paper.items():
            default = [r for r in runs if r[1] in ("initial", "previous")]
            ok = all(r[0] for r in default)
            detail = ", ".join(f"{r[1]} worst {r[2]:.6f}" for r in default)
            _goal(goals, f"paper's path, {wrt}: every point within 0.1% of SLSQP", ok, detail)
        targets = 10 if quick else 30
        rows = quality_random(targets, 6 if quick else 10)
        print(
            f"\n  random arms, {targets} targets each (uniform in the annulus, random seeds), "
            f"planarik starts=8, SLSQP best of {6 if quick else 10} starts"
        )
        print(
            f"  {'measure':<8} {'n':>3} {'within':>8} {'share':>7} {'pk better':>9} "
            f"{'worst':>9} {'exact':>6} {'pk us/target':>13} {'SLSQP ms/target':>16}"
        )
        for r in rows:
            print(
                f"  {r['wrt']:<8} {r['n']:>3} {r['within']:>4}/{r['targets']:<3} "
                f"{r['within'] / r['targets']:>7.1%} {r['better']:>9} {r['worst']:>9.5f} "
                f"{'yes' if r['exact'] else 'NO':>6} {r['us']:>13.1f} {r['ref_ms']:>16.1f}"
            )
        for wrt in ("link", "joint"):
            mine = [r for r in rows if r["wrt"] == wrt]
            share = sum(r["within"] for r in mine) / sum(r["targets"] for r in mine)
            worst_n = min(mine, key=lambda r: r["within"] / r["targets"])
            _goal(
                goals,
                f"random arms n=5..12, {wrt}, starts=8: >= 97% within 0.1% of SLSQP",
                share >= 0.97,
                f"{share:.1%} overall, lowest {worst_n['within'] / worst_n['targets']:.1%} "
                f"at n={worst_n['n']}",
            )


def _issue8_limits(quick, goals):
    """(b): feasible targets solved within +-100 deg, against rtb's ``ik_LM``."""
    sizes = {5: 300, 20: 150, 100: 30} if quick else {5: 2000, 20: 1000, 100: 200}
    rtb_sizes = {5: 100, 20: 50, 100: 0} if quick else {5: 500, 20: 300, 100: 0}
    try:
        import roboticstoolbox  # noqa: F401

        rtb_note = f"roboticstoolbox {roboticstoolbox.__version__}"
    except ImportError as exc:
        rtb_note = None
        print(f"\n  rtb skipped: {exc}")
        rtb_sizes = dict.fromkeys(sizes, 0)
    print(
        f"\n(b) limits +-{LIMIT_DEG:g} deg on joints 2..n (joint 1 free): targets are end "
        "effectors of random poses within them, seeds random poses within them; one thread"
    )
    if rtb_note:
        print(
            f"  rtb: {rtb_note}, C++ ik_LM(mask=x,y, joint_limits=True), tol 1e-6 (its default) "
            "and 1e-20; 'within' = its success flag and the limits"
        )
    print(
        f"  {'n':>4} {'solver':<30} {'targets':>7} {'within':>8} {'status 3':>8} "
        f"{'us/target':>10} {'worst miss':>10}"
    )
    by_n = {}
    for n, count in sizes.items():
        rows, _ = limits_case(n, count, rtb_sizes.get(n, 0))
        by_n[n] = {r["impl"]: r for r in rows}
        for r in rows:
            s3 = "-" if r["status3"] is None else str(r["status3"])
            print(
                f"  {n:>4} {r['impl']:<30} {r['targets']:>7} {r['within'] / r['targets']:>8.2%} "
                f"{s3:>8} {r['us']:>10.1f} {r['miss']:>10.1e}"
            )
    for starts in (1, 8):
        key = f"planarik limits starts={starts}"
        shares = {n: by_n[n][key]["within"] / by_n[n][key]["targets"] for n in by_n}
        _goal(
            goals,
            f"limits, starts={starts}: >= 99.9% of feasible targets within the limits, n=5,20,100",
            min(shares.values()) >= 0.999,
            ", ".join(f"n={n} {v:.2%}" for n, v in shares.items()),
        )
    for n in (5, 20):
        rtb_row = by_n[n].get("rtb ik_LM joint_limits tol=1e-06")
        for starts in (1, 8):
            pk = by_n[n][f"planarik limits starts={starts}"]
            if rtb_row is None:
                _goal(goals, f"n={n}: planarik (starts={starts}) >= 10x faster than rtb", None, "")
                continue
            ratio = rtb_row["us"] / pk["us"]
            _goal(
                goals,
                f"n={n}: planarik limits starts={starts} >= 10x faster than rtb ik_LM",
                ratio >= 10.0,
                f"{ratio:.2f}x ({pk['us']:.1f} us vs {rtb_row['us']:.1f} us; rtb within "
                f"{rtb_row['within'] / rtb_row['targets']:.1%})",
            )


def _issue8_speed(quick, goals):
    """(c): optimised plans per point at n = 5, against the plain plan."""
    count = 20 if quick else 200
    rows, points = speed(count)
    print(
        f"\n(c) speed: plan_batch at n=5 on one thread, {count} random paths x 101 points "
        f"({points} points), best of 3"
    )
    print(f"  {'options':<26} {'seeding':<9} {'us/point':>9} {'x plain':>8} {'exact':>6} status")
    for (label, seeding), r in rows.items():
        ratio = r["us"] / rows["plain", seeding]["us"]
        print(
            f"  {label:<26} {seeding:<9} {r['us']:>9.3f} {ratio:>8.1f} "
            f"{'yes' if r['exact'] else 'NO':>6} {r['status']}"
        )
    opt, plain = rows["objective link", "previous"], rows["plain", "previous"]
    _goal(
        goals,
        "optimised previous plan <= 5 us per point (n=5, 1 thread, link)",
        opt["us"] <= 5.0,
        f"{opt['us']:.2f} us",
    )
    _goal(
        goals,
        "optimised previous plan <= 50x the plain plan",
        opt["us"] / plain["us"] <= 50,
        f"{opt['us'] / plain['us']:.1f}x ({opt['us']:.2f} vs {plain['us']:.3f} us)",
    )
    joint = rows["objective joint", "previous"]
    _goal(
        goals,
        "(same, joint measure) <= 5 us per point and <= 50x plain",
        joint["us"] <= 5.0 and joint["us"] / plain["us"] <= 50,
        f"{joint['us']:.2f} us, {joint['us'] / plain['us']:.1f}x",
    )


def _issue8_drift(goals):
    """(d): drift after 5 loops of a circle with an objective."""
    print("\n(d) drift after 5 loops of a circle (max |delta theta_k| at the end, rad)")
    print(
        f"  {'arm':<32} {'seeding':<15} {'drift':>10} {'largest step':>13} "
        f"{'min m (link)':>13} {'min m (joint)':>14}"
    )
    for name, comparison in drift_cases().items():
        for seeding, row in comparison.summary.items():
            print(
                f"  {name:<32} {seeding:<15} {row.drift:>10.3g} {row.max_joint_step:>13.4f} "
                f"{row.manipulability_link_min:>13.4f} {row.manipulability_joint_min:>14.4f}"
            )
        s = comparison.summary
        for wrt in ("link", "joint"):
            _goal(
                goals,
                f"{name}, {wrt}: drift with 'initial' is 0",
                s[f"initial+{wrt}"].drift == 0.0,
                f"{s[f'initial+{wrt}'].drift:.3g} rad",
            )
            _goal(
                goals,
                f"{name}, {wrt}: drift with 'previous' < 0.22 rad",
                s[f"previous+{wrt}"].drift < 0.22,
                f"{s[f'previous+{wrt}'].drift:.3g} rad",
            )


def issue8(quick, goals):
    """Print issue 8's tables (a)-(d), adding their goals to ``goals``."""
    _issue8_quality(quick, goals)
    _issue8_limits(quick, goals)
    _issue8_speed(quick, goals)
    _issue8_drift(goals)


# --- issue 14: sizes, timing, peers -----------------------------------------------------------


@dataclass(frozen=True)
class Sizes:
    """How many targets, paths and rounds each of issue 14's rows uses."""

    limits: dict  # n -> targets of row 1 (and of row 2's starts=1 run)
    rtb: dict  # n -> of those, the first ones rtb solves
    pinocchio: dict  # n -> of those, the first ones Pinocchio's DLS loop solves
    starts8: dict  # n -> at most this many of starts=1's solved rows for row 2
    objective: int  # random targets of row 3
    slsqp: int  # SLSQP starts per target of row 3
    paper_slsqp: int  # SLSQP starts per point of row 4
    plans: int  # paths of 101 points of row 5
    planted: dict  # n -> targets of row 7
    batch: int  # rows of row 8
    rounds: int  # timing rounds (best of)
    budget: float  # seconds: no further timing round of a group starts past this


QUICK = Sizes(
    limits={5: 300, 20: 100, 100: 30},
    rtb={5: 30, 20: 15, 100: 3},
    pinocchio={5: 20, 20: 10, 100: 5},
    starts8={5: 300, 20: 40, 100: 8},
    objective=30,
    slsqp=4,
    paper_slsqp=8,
    plans=20,
    planted={2: 500, 3: 500, 5: 300, 20: 100},
    batch=10**5,
    rounds=2,
    budget=2.0,
)
FULL = Sizes(
    limits={5: 2000, 20: 1000, 100: 1000},
    rtb={5: 300, 20: 100, 100: 10},
    pinocchio={5: 100, 20: 50, 100: 30},
    starts8={5: 2000, 20: 300, 100: 100},
    objective=1000,
    slsqp=8,
    paper_slsqp=16,
    plans=200,
    planted={2: 5000, 3: 5000, 5: 2000, 20: 1000},
    batch=10**6,
    rounds=3,
    budget=20.0,
)
LIMIT_WIDTHS = (100.0, 45.0)  # degrees: row 1's and row 7's +-bounds on theta_2..n
RTB_TOL = 1e-13  # ik_LM's bound on its residual E = e^T e / 2
DLS_TOL = 1e-12  # x reach: Pinocchio's DLS loop stops when |e| is this small
DLS_ITERATIONS = 1000
DLS_DAMPING = 1e-2  # x reach: the lambda of the DLS step


def interleaved(contenders, rounds, budget=math.inf):
    """Time ``contenders`` in turn, round after round, in this process.

    Parameters
    ----------
    contenders : dict of str to callable
        Calls without arguments; each runs once per round, so a change of the machine's load
        touches every contender alike.
    rounds : int
        At most this many rounds.
    budget : float
        Seconds: no further round starts once this much time has passed (one always runs).

    Returns
    -------
    dict of str to (float, object)
        ``{name: (best seconds of its calls, its last result)}``.
    """
    best = dict.fromkeys(contenders, math.inf)
    last = {}
    start = time.perf_counter()
    for _ in range(rounds):
        for name, fn in contenders.items():
            t0 = time.perf_counter()
            last[name] = fn()
            best[name] = min(best[name], time.perf_counter() - t0)
        if time.perf_counter() - start > budget:
            break
    return {name: (best[name], last[name]) for name in contenders}


def installed(name):
    """``(module or None, note)``: the peer ``name`` imported, or None and why not."""
    try:
        module = importlib.import_module(name)
    except ImportError as exc:
        return None, f"not installed ({exc})"
    return module, f"{name} {getattr(module, '__version__', '?')}"


def largest_step(q):
    """(...,) the largest wrapped joint-angle change between consecutive poses of ``q``
    (..., M, n) link angles, radians."""
    return np.abs(wrap(np.diff(joint_angles(q), axis=-2))).max(axis=(-2, -1))


def miss_of(lengths, q, targets):
    """(...,) distance of each pose's end effector from its target."""
    return np.hypot(*np.moveaxis(end_effector(lengths, q) - targets, -1, 0))


# --- issue 14: the Pinocchio peer -------------------------------------------------------------


def pinocchio_chain(lengths):
    """The arm as a Pinocchio model built with its Model API.

    Revolute-Z joints, each joint's frame translated by the previous link's length along x,
    and an end-effector frame at the last link's length: joint ``k``'s coordinate is theta_k.

    Returns
    -------
    (pinocchio.Model, pinocchio.Data, int)
        The model, its data, and the id of the end-effector frame.
    """
    import pinocchio as pin

    model = pin.Model()
    joint, offset = 0, 0.0  # joint 0 is the universe
    for k, length in enumerate(lengths):
        placement = pin.SE3(np.eye(3), np.array([offset, 0.0, 0.0]))
        joint = model.addJoint(joint, pin.JointModelRZ(), placement, f"theta_{k + 1}")
        offset = float(length)
    tip = pin.SE3(np.eye(3), np.array([offset, 0.0, 0.0]))
    frame = model.addFrame(pin.Frame("end_effector", joint, 0, tip, pin.FrameType.OP_FRAME))
    return model, model.createData(), frame


def pinocchio_dls(chain, theta, target, lower, upper, damping, tol):
    """Damped least squares on the end effector's x and y, clipped to the limits.

    ``theta += J^T (J J^T + damping^2 I)^-1 e``, ``J`` the 2 position rows of Pinocchio's frame
    Jacobian (world-aligned), then ``theta = clip(theta, lower, upper)``; from the seed
    clipped, for at most :data:`DLS_ITERATIONS` steps.

    Parameters
    ----------
    chain : tuple
        :func:`pinocchio_chain`'s model, data and frame id.
    theta : (n,) float64
        Seed joint angles, radians.
    target : (2,) float64
    lower, upper : (n,) float64
        Bounds on the joint angles (+-inf for a free side; not arcs).
    damping, tol : float
        The lambda of the step, and the ``|e|`` at which to stop.

    Returns
    -------
    ((n,) float64, bool)
        The joint angles, and whether ``|e| <= tol`` was reached.
    """
    import pinocchio as pin

    model, data, frame = chain
    theta = np.clip(theta, lower, upper)
    damp = damping**2 * np.eye(2)
    for _ in range(DLS_ITERATIONS):
        pin.forwardKinematics(model, data, theta)
        pin.updateFramePlacement(model, data, frame)
        e = target - data.oMf[frame].translation[:2]
        if math.hypot(e[0], e[1]) <= tol:
            return theta, True
        jac = pin.computeFrameJacobian(model, data, theta, frame, pin.LOCAL_WORLD_ALIGNED)[:2]
        theta = np.clip(theta + jac.T @ np.linalg.solve(jac @ jac.T + damp, e), lower, upper)
    return theta, False


def pinocchio_solve(chain, lengths, seeds_theta, targets, limits):
    """``(joint angles (B, n), converged (B,))`` of :func:`pinocchio_dls` for every target."""
    reach = float(np.sum(lengths))
    lower, upper = limits[:, 0], limits[:, 1]
    theta = np.empty_like(seeds_theta)
    ok = np.zeros(len(targets), dtype=bool)
    for i, (seed, target) in enumerate(zip(seeds_theta, targets)):
        theta[i], ok[i] = pinocchio_dls(
            chain, seed, target, lower, upper, DLS_DAMPING * reach, DLS_TOL * reach
        )
    return theta, ok


# --- issue 14, rows 1 and 2: limits only ------------------------------------------------------


def limits_row(n, degrees, sizes, peers):
    """Row 1 for one arm size and width: planarik's limits-only solve, the plain solve, rtb and
    Pinocchio, timed interleaved on the same targets (the first ``sizes.rtb[n]`` and
    ``sizes.pinocchio[n]`` of them for the peers).

    Returns
    -------
    dict
        ``case`` (lengths, limits, seeds, targets, ``kept`` (B,) bool: status 0 and within),
        and per contender ``targets``, ``within`` (count), ``us`` per target, ``miss`` (worst).
    """
    rng = np.random.default_rng(1400 + 7 * n + int(degrees))
    lengths, limits = arm(n), limits_of(n, degrees)
    count = sizes.limits[n]
    targets = end_effector(lengths, feasible_poses(n, count, rng, degrees))
    seeds = rng.uniform(-np.pi, np.pi, (count, n))  # random link angles, not kept in the limits
    theta_seeds = joint_angles(seeds)
    contenders = {
        "plain": lambda: planarik.solve_batch(lengths, seeds, targets, threads=1),
        "limits": lambda: planarik.solve_batch(
            lengths, seeds, targets, limits=limits, starts=1, threads=1
        ),
    }
    k_rtb, k_pin = min(sizes.rtb[n], count), min(sizes.pinocchio[n], count)
    if peers["roboticstoolbox"] and k_rtb:
        ets = rtb_robot(lengths, limits)
        contenders["rtb"] = lambda: rtb_solve(ets, theta_seeds[:k_rtb], targets[:k_rtb], RTB_TOL)
    if peers["pinocchio"] and k_pin:
        chain = pinocchio_chain(lengths)
        contenders["pinocchio"] = lambda: pinocchio_solve(
            chain, lengths, theta_seeds[:k_pin], targets[:k_pin], limits
        )
    timed = interleaved(contenders, sizes.rounds, sizes.budget)
    out = {}
    for name, (seconds, res) in timed.items():
        if name in ("plain", "limits"):
            q, flag = res.link_angles, res.status == planarik.STATUS_SOLVED
        else:  # rtb_solve's (theta, success, seconds) or pinocchio_solve's (theta, converged)
            q, flag = np.cumsum(res[0], axis=1), res[1]
        k = len(q)
        kept = flag & (limit_violation(q, limits) <= KEPT)
        miss = miss_of(lengths, q, targets[:k])
        shown = miss if name in ("plain", "limits") else miss[flag]  # a peer's: where it solved
        out[name] = dict(
            targets=k,
            within=int(kept.sum()),
            us=seconds / k * 1e6,
            miss=float(shown.max()) if shown.size else math.nan,
        )
        if name == "limits":
            out["case"] = dict(lengths=lengths, limits=limits, seeds=seeds, targets=targets)
            out["case"]["kept"], out["case"]["q"] = kept, q
    return out


def starts_row(case, cap, sizes):
    """Row 2: ``starts=8`` against ``starts=1`` (limits only) on at most ``cap`` of the rows that
    ``starts=1`` solved within the limits: cost ratio, and how many poses ``starts=8`` changed.
    """
    rows = np.flatnonzero(case["kept"])[:cap]
    lengths, limits = case["lengths"], case["limits"]
    seeds, targets = case["seeds"][rows], case["targets"][rows]
    timed = interleaved(
        {
            starts: lambda starts=starts: planarik.solve_batch(
                lengths, seeds, targets, limits=limits, starts=starts, threads=1
            )
            for starts in (1, 8)
        },
        sizes.rounds,
        sizes.budget,
    )
    q1, q8 = timed[1][1].link_angles, timed[8][1].link_angles
    changed = np.any(q1 != q8, axis=1)
    return dict(
        rows=len(rows),
        ratio=timed[8][0] / timed[1][0] if len(rows) else math.nan,
        us8=timed[8][0] / max(len(rows), 1) * 1e6,
        changed=int(changed.sum()),
        largest=float(np.abs(wrap(q1 - q8)).max()) if len(rows) else 0.0,
    )


def _row1_table(rows):
    """Print row 1's contenders side by side, per width and arm size."""
    print(
        f"  {'limits':>7} {'n':>4} {'solver':<34} {'targets':>7} {'within':>8} "
        f"{'us/target':>10} {'x plain':>8} {'pk faster':>9} {'worst miss':>10}"
    )
    names = {
        "plain": "planarik plain (no limits)",
        "limits": "planarik limits, starts=1",
        "rtb": f"rtb ik_LM joint_limits, tol {RTB_TOL:g}",
        "pinocchio": "Pinocchio DLS + clip",
    }
    for (degrees, n), r in rows.items():
        pk = r["limits"]
        for name, label in names.items():
            if name not in r:
                continue
            c = r[name]
            within = "-" if name == "plain" else f"{c['within'] / c['targets']:.2%}"
            x_plain = f"{pk['us'] / r['plain']['us']:.1f}" if name == "limits" else ""
            faster = f"{c['us'] / pk['us']:.1f}x" if name in ("rtb", "pinocchio") else ""
            print(
                f"  {f'+-{degrees:g}':>7} {n:>4} {label:<34} {c['targets']:>7} {within:>8} "
                f"{c['us']:>10.1f} {x_plain:>8} {faster:>9} {c['miss']:>10.1e}"
            )


def report_row1_2(sizes, peers, goals):
    """Rows 1 and 2: print the tables and add the goals."""
    print(
        "\n1. limits only (theta_1 free, +-deg on theta_2..n): targets are end effectors of "
        "random poses within the limits, seeds random link angles, starts=1, one thread"
    )
    print(
        "  'within' = success (status 0, rtb's flag, DLS converged) and the NumPy-recomputed "
        f"violation <= {KEPT:g} rad; 'pk faster' = the peer's time / planarik's (limits); "
        "'worst miss' of planarik over every row (its contract), of a peer where it solved"
    )
    print(f"  rtb: C++ ik_LM(mask=x,y, joint_limits=True, tol={RTB_TOL:g}, qlim the limits)")
    print(
        "  Pinocchio: theta += J^T (J J^T + lambda^2 I)^-1 e on x, y, clipped to the limits, "
        f"lambda = {DLS_DAMPING:g} x reach, up to {DLS_ITERATIONS} steps, "
        f"|e| <= {DLS_TOL:g} x reach"
    )
    for name in ("roboticstoolbox", "pinocchio"):
        if not peers[name]:
            print(f"  {name}: {peers[name + ' note']}, skipped")
    rows = {(d, n): limits_row(n, d, sizes, peers) for d in LIMIT_WIDTHS for n in sizes.limits}
    _row1_table(rows)
    for (degrees, n), r in rows.items():
        pk, plain = r["limits"], r["plain"]
        share = pk["within"] / pk["targets"]
        tag = f"1. +-{degrees:g} deg, n={n}"
        _goal(
            goals,
            f"{tag}: >= 99.9% within the limits",
            share >= 0.999,
            f"{share:.2%} of {pk['targets']}",
        )
        ratio = pk["us"] / plain["us"]
        _goal(
            goals,
            f"{tag}: <= 10x the plain solve per target",
            ratio <= 10.0,
            f"{ratio:.1f}x ({pk['us']:.2f} vs {plain['us']:.3f} us)",
        )
        if n in (5, 20):
            _peer_goal(goals, f"{tag}: >= 30x faster than rtb ik_LM", r, "rtb", 30.0)
        if n == 100:
            _peer_goal(goals, f"{tag}: faster than Pinocchio DLS", r, "pinocchio", 1.0)
    report_row2(rows, sizes, goals)


def _peer_goal(goals, name, row, peer, factor):
    """Add the goal that planarik's limits-only solve is ``factor`` x faster than ``peer``."""
    if peer not in row:
        _goal(goals, name, None, f"{peer} not installed")
        return
    ratio = row[peer]["us"] / row["limits"]["us"]
    _goal(
        goals,
        name,
        ratio >= factor,
        f"{ratio:.2f}x ({row['limits']['us']:.1f} vs {row[peer]['us']:.1f} us; {peer} within "
        f"{row[peer]['within'] / row[peer]['targets']:.1%} of {row[peer]['targets']})",
    )


def report_row2(rows, sizes, goals):
    """Row 2: starts=8 on the rows starts=1 solved, for each case of row 1."""
    print(
        "\n2. starts=8, limits only, on the rows of row 1 that starts=1 solved within the "
        "limits (at most a set number per n)"
    )
    print(
        f"  {'limits':>7} {'n':>4} {'rows':>6} {'us/target':>10} {'x starts=1':>10} "
        f"{'changed':>8} {'largest change (rad)':>21}"
    )
    for (degrees, n), r in rows.items():
        s = starts_row(r["case"], sizes.starts8[n], sizes)
        print(
            f"  {f'+-{degrees:g}':>7} {n:>4} {s['rows']:>6} {s['us8']:>10.1f} "
            f"{s['ratio']:>10.2f} {s['changed']:>8} {s['largest']:>21.3g}"
        )
        tag = f"2. +-{degrees:g} deg, n={n}"
        _goal(
            goals,
            f"{tag}: starts=8 <= 1.5x starts=1",
            s["ratio"] <= 1.5,
            f"{s['ratio']:.2f}x on {s['rows']} rows",
        )
        share = s["changed"] / max(s["rows"], 1)
        _goal(
            goals,
            f"{tag}: starts=8 changes no pose starts=1 solved",
            s["changed"] == 0,
            f"{share:.2%} changed ({s['changed']} of {s['rows']})",
        )


# --- issue 14, rows 3 and 4: objectives -------------------------------------------------------


def objective_row(wrt, sizes, slsqp):
    """Row 3 for one measure at n = 5, no limits: costs of starts=1 and 8 against the plain
    solve, and starts=8 against SLSQP's best (where SLSQP is installed).

    For the link measure ``m <= sum(l^2) / 2``: a target whose pose is within 0.1% of that bound
    is within 0.1% of any pose, so SLSQP runs only on the others.
    """
    n = 5
    rng = np.random.default_rng(1403)
    lengths = arm(n)
    targets = annulus_points(lengths, sizes.objective, rng)
    seeds = rng.uniform(-np.pi, np.pi, (sizes.objective, n))
    objective = Objective(wrt)
    contenders = {"plain": lambda: planarik.solve_batch(lengths, seeds, targets, threads=1)}
    for starts in (1, 8):
        contenders[starts] = lambda starts=starts: planarik.solve_batch(
            lengths, seeds, targets, objective=objective, starts=starts, threads=1
        )
    timed = interleaved(contenders, sizes.rounds, sizes.budget)
    res = timed[8][1]
    log_m = log_manipulability(lengths, res.link_angles, wrt)
    out = dict(
        targets=sizes.objective,
        us={k: t / sizes.objective * 1e6 for k, (t, _) in timed.items()},
        exact=bool((res.status == 0).all())
        and bool(miss_of(lengths, res.link_angles, targets).max() <= EXACT * lengths.sum()),
    )
    if not slsqp:
        return out
    bound = math.log(0.5 * float(np.sum(lengths**2))) if wrt == "link" else math.inf
    decided = log_m >= bound + math.log1p(-WITHIN)
    ref = np.full(len(targets), -math.inf)
    for i in np.flatnonzero(~decided):
        ref[i] = slsqp_best(lengths, targets[i], wrt, sizes.slsqp, rng)[0]
    ratio = np.exp(log_m - ref)  # inf where SLSQP found no pose on the target
    out.update(
        within=int((decided | (ratio >= 1 - WITHIN)).sum()),
        by_bound=int(decided.sum()),
        no_ref=int((~decided & np.isinf(ref)).sum()),
        worst=float(ratio[~decided].min()) if (~decided).any() else 1.0,
    )
    return out


def report_row3(sizes, peers, goals):
    """Row 3: both measures at n = 5."""
    slsqp = peers["scipy"] is not None
    print(
        f"\n3. objectives, n=5, no limits: {sizes.objective} random targets (uniform in the "
        f"annulus), random seeds; SLSQP best of {sizes.slsqp} random starts per target"
    )
    if not slsqp:
        print(f"  scipy: {peers['scipy note']}, SLSQP skipped")
    print(
        f"  {'measure':<7} {'plain us':>9} {'s=1 us':>8} {'s=8 us':>8} {'s=1/plain':>10} "
        f"{'s=8/s=1':>8} {'within':>8} {'by bound':>9} {'no SLSQP':>9} {'worst':>8} {'exact':>6}"
    )
    for wrt in ("link", "joint"):
        r = objective_row(wrt, sizes, slsqp)
        us = r["us"]
        r1, r8 = us[1] / us["plain"], us[8] / us[1]
        within = f"{r['within'] / r['targets']:.2%}" if slsqp else "-"
        print(
            f"  {wrt:<7} {us['plain']:>9.2f} {us[1]:>8.1f} {us[8]:>8.1f} {r1:>10.1f} {r8:>8.2f} "
            f"{within:>8} {r.get('by_bound', '-'):>9} {r.get('no_ref', '-'):>9} "
            f"{r.get('worst', math.nan):>8.5f} {'yes' if r['exact'] else 'NO':>6}"
        )
        tag = f"3. {wrt}, n=5"
        _goal(goals, f"{tag}: starts=1 <= 50x the plain solve", r1 <= 50.0, f"{r1:.1f}x")
        if slsqp:
            share = r["within"] / r["targets"]
            _goal(
                goals,
                f"{tag}: starts=8 within 0.1% of SLSQP's best on >= 99.9% of targets",
                share >= 0.999,
                f"{share:.2%} of {r['targets']} (worst ratio {r['worst']:.5f})",
            )
        else:
            _goal(goals, f"{tag}: starts=8 within 0.1% of SLSQP's best", None, "scipy missing")
        _goal(goals, f"{tag}: starts=8 <= 3x starts=1", r8 <= 3.0, f"{r8:.2f}x")


def report_row4(sizes, peers, goals):
    """Row 4: the paper's path, starts=8, link measure, both seedings."""
    ex = paper_example()
    lengths = ex.arm.lengths
    bound = 0.5 * float(np.sum(lengths**2))
    print(
        f"\n4. the paper's path ({len(ex.path)} points), starts=8, Objective('link'): "
        f"manipulability per point (its maximum sum(l^2)/2 = {bound:g} where reachable)"
    )
    if peers["scipy"] is None:
        print(f"  scipy: {peers['scipy note']}; the reference is the bound alone")
        ref = np.full(len(ex.path), bound)
    else:
        rng = np.random.default_rng(1404)
        logs = [slsqp_best(lengths, t, "link", sizes.paper_slsqp, rng)[0] for t in ex.path]
        ref = np.exp(np.array(logs))
        print(f"  best: SLSQP's best of {sizes.paper_slsqp} random starts per point")
    print(f"    {'best':<9} " + " ".join(f"{v:8.4f}" for v in ref))
    for seeding in ("initial", "previous"):
        res = planarik.plan_batch(
            lengths,
            ex.q0,
            ex.path,
            seeding=seeding,
            objective=Objective("link"),
            starts=8,
            threads=1,
        )
        q = res.link_angles[0]
        m = np.exp(log_manipulability(lengths, q, "link"))
        print(f"    {seeding:<9} " + " ".join(f"{v:8.4f}" for v in m))
        ok = m >= (1 - WITHIN) * ref
        exact = miss_of(lengths, q, ex.path).max() <= EXACT * lengths.sum()
        _goal(
            goals,
            f"4. paper's path, {seeding}: every point within 0.1% of the best pose",
            bool(ok.all()) and bool(exact),
            f"{int(ok.sum())}/{len(ok)} points, worst ratio {float((m / ref).min()):.5f}"
            + ("" if exact else ", end effector OFF the path"),
        )
        step = float(largest_step(q))
        if seeding == "previous":
            _goal(
                goals,
                "4. paper's path, previous: largest joint step <= 0.25 rad",
                step <= 0.25,
                f"{step:.4f} rad",
            )
        else:
            print(f"    ('initial' largest joint step {step:.4f} rad, no goal)")


# --- issue 14, rows 5 and 6: plans ------------------------------------------------------------


def traced_motions(n, count, points, degrees, rng):
    """Smooth joint motions inside the limits of :func:`limits_of`, and the paths they trace.

    ``u_k(s) = c_k + sum_{j=1..3} a_kj sin(j pi s + phi_kj)`` for ``s`` in [0, 1], with
    ``a_kj`` uniform in ``+-1/j``; ``theta_1 = u_1`` (free) and ``theta_k = 0.95 b sin(u_k)``,
    ``b`` the bound: smooth, and strictly inside the limits.

    Returns
    -------
    q : (count, points, n) float64
        Link angles of the motions.
    path : (count, points, 2) float64
        Their end effectors.
    """
    s = np.linspace(0.0, 1.0, points)
    j = np.arange(1, 4)
    amp = rng.uniform(-1.0, 1.0, (count, n, 3)) / j
    phase = rng.uniform(0.0, 2.0 * np.pi, (count, n, 3))
    wave = np.sin(j[:, None] * np.pi * s + phase[..., None])  # (count, n, 3, points)
    u = rng.uniform(-np.pi, np.pi, (count, n, 1)) + (amp[..., None] * wave).sum(axis=2)
    theta = np.concatenate([u[:, :1], 0.95 * math.radians(degrees) * np.sin(u[:, 1:])], axis=1)
    q = np.cumsum(np.swapaxes(theta, 1, 2), axis=-1)
    return q, end_effector(arm(n), q)


def report_row5(sizes, goals):
    """Row 5: plan cost per point, optimised against plain, and plans with limits along traced
    motions."""
    n, points = 5, 101
    lengths, q0, path = plan_case(n, sizes.plans, points)
    total = sizes.plans * points
    timed = interleaved(
        {
            name: lambda kwargs=kwargs: planarik.plan_batch(
                lengths, q0, path, seeding="previous", threads=1, **kwargs
            )
            for name, kwargs in (("plain", {}), ("link", {"objective": Objective("link")}))
        },
        sizes.rounds,
        sizes.budget,
    )
    us = {name: t / total * 1e6 for name, (t, _) in timed.items()}
    res = timed["link"][1]
    exact = miss_of(lengths, res.link_angles, path).max() <= EXACT * lengths.sum()
    print(
        f"\n5. plans, n=5, {sizes.plans} paths x {points} points, one thread: 'previous' plain "
        f"{us['plain']:.3f} us/point, with Objective('link') {us['link']:.2f} us/point "
        f"(status {np.bincount(res.status.ravel(), minlength=4).tolist()}, "
        f"exact {'yes' if exact else 'NO'})"
    )
    ratio = us["link"] / us["plain"]
    _goal(
        goals,
        "5. previous plan with Objective('link') <= 10x the plain previous plan per point",
        ratio <= 10.0,
        f"{ratio:.1f}x ({us['link']:.2f} vs {us['plain']:.3f} us)",
    )
    _report_traced(lengths, sizes, goals)


def _report_traced(lengths, sizes, goals):
    """Row 5's second half: plans with +-100 deg along paths traced by motions within them."""
    n, points = len(lengths), 101
    limits = limits_of(n)
    q_traced, path = traced_motions(n, sizes.plans, points, LIMIT_DEG, np.random.default_rng(1405))
    traced = largest_step(q_traced)  # (paths,)
    print(
        f"  limits +-{LIMIT_DEG:g} deg, {sizes.plans} paths traced by smooth motions within "
        f"them (q0 = each motion's start); the traced motions' largest joint step "
        f"{traced.max():.4f} rad"
    )
    print(
        f"  {'seeding':<9} {'status 3':>8} {'broken':>7} {'largest step':>13} "
        f"{'worst step / traced':>20} {'us/point':>9}"
    )
    for seeding in ("previous", "initial"):
        t0 = time.perf_counter()
        res = planarik.plan_batch(
            lengths, q_traced[:, 0], path, seeding=seeding, limits=limits, threads=1
        )
        seconds = time.perf_counter() - t0
        q = res.link_angles
        status3 = int(np.count_nonzero(res.status == planarik.STATUS_OUTSIDE_LIMITS))
        broken = int(np.count_nonzero((res.status == 0) & (limit_violation(q, limits) > KEPT)))
        steps = largest_step(q)
        worst = float((steps / traced).max())
        print(
            f"  {seeding:<9} {status3:>8} {broken:>7} {steps.max():>13.4f} {worst:>20.2f} "
            f"{seconds / (sizes.plans * points) * 1e6:>9.2f}"
        )
        tag = f"5. traced paths, limits, {seeding}"
        _goal(goals, f"{tag}: no status 3", status3 == 0 and broken == 0, f"{status3} status 3")
        _goal(
            goals,
            f"{tag}: largest joint step <= 2x the traced motion's, every path",
            worst <= 2.0,
            f"worst path {worst:.2f}x (largest {steps.max():.4f} rad)",
        )


def report_row6(goals):
    """Row 6: drift after 5 loops of the 12-link circle with "previous" seeding."""
    lengths = np.linspace(1.4, 0.6, 12)  # as examples/circle_12_links.py
    q0 = np.radians(np.linspace(120, -60, 12))
    steps, loops = 72, 5
    start = end_effector(lengths, q0)
    circle = paths.circle(start - (0.0, 2.0), 2.0, steps, start_angle=math.pi / 2)
    looped = repeat_loop(circle, loops)
    print(
        f"\n6. drift: the 12-link circle (r=2, {steps} steps), {loops} loops, 'previous'; "
        "max |wrapped theta_k - theta_k at the first point| at the end of each loop (rad)"
    )
    for name, objective in (
        ("plain", None),
        ("link", Objective("link")),
        ("joint", Objective("joint")),
    ):
        res = planarik.plan_batch(
            lengths, q0, looped, seeding="previous", objective=objective, threads=1
        )
        theta = joint_angles(res.link_angles[0])
        ends = theta[steps * np.arange(1, loops + 1)]
        drift = np.abs(wrap(ends - theta[0])).max(axis=1)
        print(f"  {name:<6} " + " ".join(f"{d:10.3g}" for d in drift))
        if objective is not None:
            _goal(
                goals,
                f"6. 12-link circle, previous, {name}: drift after {loops} loops < 1e-6 rad",
                drift[-1] < 1e-6,
                f"{drift[-1]:.3g} rad",
            )


# --- issue 14, row 7: false status 3 ----------------------------------------------------------


def arc_limits(n, rng, half_width=0.8):
    """(n, 2) theta_1 free, theta_k in ``[c_k - w, c_k + w]`` with ``c_k`` = pi + U(-0.4, 0.4):
    arcs that cross +-pi (upper bounds above pi)."""
    centre = np.pi + rng.uniform(-0.4, 0.4, n - 1)
    bounds = np.column_stack([centre - half_width, centre + half_width])
    return np.vstack([[-np.inf, np.inf], bounds])


def planted_poses(limits, count, rng):
    """(count, n) link angles of poses whose joint angles are drawn uniformly inside ``limits``
    (two finite bounds: along the arc; a free joint: anywhere)."""
    finite = np.isfinite(limits).all(axis=1)
    lower = np.where(finite, limits[:, 0], -np.pi)
    upper = np.where(finite, limits[:, 1], np.pi)
    theta = lower + rng.uniform(0.0, 1.0, (count, len(limits))) * (upper - lower)
    return np.cumsum(theta, axis=1)


def planted_row(n, kind, count):
    """Row 7 for one arm size and kind of limits: status 3 on planted targets, starts=1."""
    rng = np.random.default_rng(1407 + 13 * n + len(kind))
    lengths = arm(n)
    limits = arc_limits(n, rng) if kind == "arc" else limits_of(n, float(kind))
    targets = end_effector(lengths, planted_poses(limits, count, rng))
    seeds = rng.uniform(-np.pi, np.pi, (count, n))
    res = planarik.solve_batch(lengths, seeds, targets, limits=limits, starts=1, threads=1)
    q = res.link_angles
    solved = res.status == planarik.STATUS_SOLVED
    return dict(
        status3=int(np.count_nonzero(res.status == planarik.STATUS_OUTSIDE_LIMITS)),
        broken=int(np.count_nonzero(solved & (limit_violation(q, limits) > KEPT))),
        miss=float(miss_of(lengths, q, targets).max()),
    )


def constant_bend(n, fraction):
    """The bend ``b`` of every joint at which ``n`` unit links reach ``fraction`` of their
    reach: ``sin(n b / 2) / (n sin(b / 2)) = fraction``, by bisection."""
    lo, hi = 1e-12, 2.0 * np.pi / n
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if math.sin(n * mid / 2) / (n * math.sin(mid / 2)) > fraction:
            lo = mid
        else:
            hi = mid
    return lo


def tight_case(n=1000, bound=0.01):
    """Row 7's last case: ``n`` unit links, every joint within ``+-bound``, a target at half
    the reach along the direction of the constant bend that reaches it (feasible), seeded
    straight."""
    lengths = np.ones(n)
    limits = np.tile([-bound, bound], (n, 1))
    bend = constant_bend(n, 0.5)
    target = end_effector(lengths, np.cumsum(np.r_[0.0, np.full(n - 1, bend)]))
    t0 = time.perf_counter()
    res = planarik.solve_batch(lengths, np.zeros(n), target[None], limits=limits, threads=1)
    seconds = time.perf_counter() - t0
    q = res.link_angles
    return dict(
        bend=bend,
        status=int(res.status[0]),
        violation=float(limit_violation(q, limits)[0]),
        miss=float(miss_of(lengths, q, target[None])[0]),
        ms=seconds * 1e3,
    )


def report_row7(sizes, goals):
    """Row 7: false status 3 on planted targets, and the n = 1000 case."""
    kinds = tuple(f"{d:g}" for d in LIMIT_WIDTHS) + ("arc",)
    print(
        "\n7. false status 3: targets planted (end effectors of poses drawn inside the limits), "
        "seeds random, starts=1; 'arc' = theta_k in [c - 0.8, c + 0.8], c = pi + U(-0.4, 0.4)"
    )
    print(
        f"  {'n':>4} {'limits':>7} {'targets':>7} {'status 3':>8} {'share':>7} "
        f"{'broken':>7} {'worst miss':>10}"
    )
    for n, count in sizes.planted.items():
        for kind in kinds:
            r = planted_row(n, kind, count)
            share = r["status3"] / count
            label = "arc" if kind == "arc" else f"+-{kind}"
            print(
                f"  {n:>4} {label:>7} {count:>7} {r['status3']:>8} {share:>7.2%} "
                f"{r['broken']:>7} {r['miss']:>10.1e}"
            )
            allowed = 0 if n <= 3 else 0.001 * count
            _goal(
                goals,
                f"7. planted, n={n}, {label}: status 3 {'= 0' if n <= 3 else '<= 0.1%'}",
                r["status3"] <= allowed and r["broken"] == 0,
                f"{r['status3']} of {count} ({share:.2%})"
                + (f", {r['broken']} status 0 outside the limits" if r["broken"] else ""),
            )
    t = tight_case()
    print(
        f"  n=1000, every joint within +-0.01 rad, target at half the reach (a constant bend "
        f"of {t['bend']:.5f} rad keeps the limits): status {t['status']}, violation "
        f"{t['violation']:.3g} rad, miss {t['miss']:.1e}, {t['ms']:.1f} ms"
    )
    _goal(
        goals,
        "7. n=1000, +-0.01 rad, half the reach: status 0 within the limits",
        t["status"] == 0 and t["violation"] <= KEPT,
        f"status {t['status']}, violation {t['violation']:.3g} rad",
    )


# --- issue 14, row 8: threads -----------------------------------------------------------------


def report_row8(sizes, peers, goals):
    """Row 8: plain solve_batch n = 5, per-row seeds, threads=1 against threads=2, and the same
    ratio of the Numba sweep (benches/numba_sweep.py)."""
    lengths, seeds, targets = solve_case(5, sizes.batch)
    contenders = {
        f"planarik threads={t}": lambda t=t: planarik.solve_batch(
            lengths, seeds, targets, threads=t
        )
        for t in (1, 2)
    }
    if peers["numba"]:
        numba_sweep.sweep_numba(lengths, seeds[:10], targets[:10], threads=1)  # compile first
        for t in (1, 2):
            contenders[f"numba threads={t}"] = lambda t=t: numba_sweep.sweep_numba(
                lengths, seeds, targets, threads=t
            )
    timed = interleaved(contenders, sizes.rounds)
    print(
        f"\n8. threads: plain solve_batch, n=5, B={sizes.batch:.0e}, per-row seeds, "
        f"best of {sizes.rounds} interleaved"
    )
    if not peers["numba"]:
        print(f"  numba: {peers['numba note']}, skipped")
    for name, (seconds, _) in timed.items():
        print(f"  {name:<20} {seconds * 1e3:9.1f} ms  {seconds / sizes.batch * 1e9:7.1f} ns/row")
    same = np.array_equal(
        timed["planarik threads=1"][1].link_angles, timed["planarik threads=2"][1].link_angles
    )
    ratio = timed["planarik threads=1"][0] / timed["planarik threads=2"][0]
    if not peers["numba"]:
        _goal(goals, "8. threads=1 / threads=2 >= Numba's ratio", None, f"{ratio:.2f}x, no Numba")
        return
    numba_ratio = timed["numba threads=1"][0] / timed["numba threads=2"][0]
    _goal(
        goals,
        "8. planarik threads=1 / threads=2 >= the Numba sweep's ratio",
        ratio >= numba_ratio and same,
        f"{ratio:.2f}x vs Numba {numba_ratio:.2f}x"
        + ("" if same else "; threads=2 NOT bitwise threads=1"),
    )


def issue14(quick, goals):
    """Print issue 14's rows 1-8, adding their goals to ``goals``."""
    sizes = QUICK if quick else FULL
    peers = {}
    for name in ("scipy", "roboticstoolbox", "pinocchio", "numba"):
        peers[name], peers[name + " note"] = installed(name)
    print(
        "\nissue 14, the optimiser at the sweep's speed; peers: "
        + ", ".join(
            f"{name}: {peers[name + ' note']}"
            for name in ("scipy", "roboticstoolbox", "pinocchio", "numba")
        )
    )
    report_row1_2(sizes, peers, goals)
    report_row3(sizes, peers, goals)
    report_row4(sizes, peers, goals)
    report_row5(sizes, goals)
    report_row6(goals)
    report_row7(sizes, goals)
    report_row8(sizes, peers, goals)


# --- the report -------------------------------------------------------------------------------


def _mark(passed):
    return "n/a " if passed is None else "PASS" if passed else "MISS"


def _goal(goals, name, passed, detail):
    """Record a goal and print its line at once: PASS, MISS or n/a, and the measured number."""
    goals.append((name, passed, detail))
    print(f"  -> {_mark(passed)}  {name}: {detail or 'not measured'}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    parser.add_argument(
        "--issue",
        choices=("14", "8", "all"),
        default="14",
        help="whose targets: issue 14 (the default), issue 8 (the first report) or both",
    )
    args = parser.parse_args(argv)
    print("machine: " + machine(("numpy", "scipy", "roboticstoolbox", "pinocchio", "numba")))
    tables = {}
    if args.issue in ("8", "all"):
        tables["issue 8"] = []
        issue8(args.quick, tables["issue 8"])
    if args.issue in ("14", "all"):
        tables["issue 14"] = []
        issue14(args.quick, tables["issue 14"])
    goals: list[tuple[str, bool | None, str]] = []
    for title, rows in tables.items():
        print(f"\n{title}, goals:")
        for name, passed, detail in rows:
            print(f"  {_mark(passed)}  {name}: {detail or 'not measured'}")
        goals += rows
    marks = [_mark(passed).strip() for _, passed, _ in goals]
    print(
        f"\n{marks.count('PASS')} PASS, {marks.count('MISS')} MISS, {marks.count('n/a')} n/a"
        + (" (--quick: small sizes, the shares are coarse)" if args.quick else "")
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
