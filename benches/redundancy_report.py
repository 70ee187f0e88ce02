"""Redundancy-resolution benchmarks (issue 8, "Targets"): quality, limits, speed, drift.

    python benches/redundancy_report.py            # the sizes of the report, a few minutes
    python benches/redundancy_report.py --quick    # small sizes, well under a minute

Prints one table per target and a PASS/MISS line per goal:

(a) quality: the manipulability planarik's optimised pose reaches, against the best pose found
    by multi-start SciPy SLSQP (``scipy.optimize.minimize``, equality constraints on the end
    effector, analytic gradients), on the paper's path and on random arms n = 5..12 with
    ``starts=8``, for both measures;
(b) limits: the share of limit-feasible targets (end effectors of random poses within +-100 deg
    on joints 2..n) solved within the limits for n = 5, 20, 100, with ``starts=1`` and
    ``starts=8``, the time per target, and Robotics Toolbox's C++ ``ik_LM`` with ``qlim`` and
    ``joint_limits=True`` on the same targets where it is installed;
(c) speed: an optimised "previous" plan per point at n = 5 on one thread, and its ratio to the
    plain plan on the same paths;
(d) drift after 5 loops of a circle with an objective: "initial" and "previous".

Every check of a result (end effector, limits, manipulability) is recomputed here with NumPy
from the returned angles. Times are the best of a few rounds on one thread.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from cases import annulus_points, arm, machine, plan_case  # noqa: E402

import planarik  # noqa: E402
from planarik import Objective, paths  # noqa: E402
from planarik.compare import compare  # noqa: E402
from planarik.paper import example as paper_example  # noqa: E402

WITHIN = 1e-3  # "within 0.1% of the best pose"
LIMIT_DEG = 100.0
EXACT = 1e-12  # x reach: the end-effector contract


# --- NumPy kinematics -------------------------------------------------------------------------


def end_effector(lengths, q):
    """(..., 2) end effector of link angles ``q`` (..., n)."""
    return np.stack([(lengths * np.cos(q)).sum(-1), (lengths * np.sin(q)).sum(-1)], axis=-1)


def joint_angles(q):
    return np.concatenate([q[..., :1], np.diff(q, axis=-1)], axis=-1)


def limit_violation(q, limits):
    """(...,) how far each pose's wrapped joint angles are beyond ``limits``, radians (for
    bounds within [-pi, pi], as here, the same as the core's reading of two bounds as an arc)."""
    theta = np.angle(np.exp(1j * joint_angles(q)))
    return np.maximum(np.maximum(limits[:, 0] - theta, theta - limits[:, 1]), 0.0).max(-1)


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


# --- the report -------------------------------------------------------------------------------


def _goal(goals, name, passed, detail):
    goals.append((name, passed, detail))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    args = parser.parse_args(argv)
    quick = args.quick
    goals: list[tuple[str, bool | None, str]] = []
    print("machine: " + machine(("numpy", "scipy", "roboticstoolbox")))

    # (a) quality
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

    # (b) limits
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

    # (c) speed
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

    # (d) drift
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

    print("\ngoals:")
    for name, passed, detail in goals:
        mark = "n/a " if passed is None else "PASS" if passed else "MISS"
        print(f"  {mark}  {name}: {detail or 'not measured'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
