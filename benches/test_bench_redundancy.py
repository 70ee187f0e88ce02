"""Redundancy resolution (issue 8): optimised plans and solves within joint limits.

Benchmarks of the calls ``redundancy_report.py`` times (that script prints the goals), and smoke
tests of its references: the SLSQP optimum (skipped without scipy) and Robotics Toolbox's
``ik_LM`` with joint limits (skipped without roboticstoolbox-python). Without
``PLANARIK_BENCH_FULL`` every size is small.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from cases import FULL, measure, plan_case, tag

N, POINTS = 5, 101
PATHS = 200 if FULL else 10
TARGETS = 2000 if FULL else 100
PAPER = np.array([4.0, 3.5, 3.0, 2.5, 2.0])


@pytest.fixture(scope="module")
def rr(pk):
    """``benches/redundancy_report.py``: the NumPy checks and the references."""
    import redundancy_report

    return redundancy_report


@pytest.mark.parametrize("objective", [None, "link", "joint"])
def test_plan_previous_optimised(benchmark, pk, rr, objective):
    lengths, q0, paths = plan_case(N, PATHS, POINTS)
    kwargs = {} if objective is None else {"objective": pk.Objective(objective)}

    def run():
        return pk.plan_batch(lengths, q0, paths, seeding="previous", threads=1, **kwargs)

    name = "plain" if objective is None else objective
    tag(
        benchmark,
        f"plan previous {name} n={N} {PATHS}x{POINTS}",
        "planarik" if objective is None else "planarik-opt",
        1,
        kind="redundancy-plan",
        n=N,
        B=PATHS,
        points=PATHS * POINTS,
    )
    res = measure(benchmark, run, N * PATHS * POINTS * (1 if objective is None else 100))
    assert (res.status == 0).all()
    miss = np.hypot(*(rr.end_effector(lengths, res.link_angles) - paths).reshape(-1, 2).T)
    assert miss.max() <= 1e-12 * lengths.sum()


@pytest.mark.parametrize("starts", [1, 8])
def test_solve_within_limits(benchmark, pk, rr, starts):
    rng = np.random.default_rng(505)
    lengths = rr.arm(N)
    limits = rr.limits_of(N)
    targets = rr.end_effector(lengths, rr.feasible_poses(N, TARGETS, rng))
    seeds = rr.feasible_poses(N, TARGETS, rng)

    def run():
        return pk.solve_batch(lengths, seeds, targets, limits=limits, starts=starts, threads=1)

    tag(
        benchmark,
        f"solve limits starts={starts} n={N} B={TARGETS}",
        "planarik-opt",
        1,
        kind="redundancy-limits",
        n=N,
        B=TARGETS,
        points=TARGETS,
    )
    res = measure(benchmark, run, N * TARGETS * 100 * starts)
    q = res.link_angles
    assert np.hypot(*(rr.end_effector(lengths, q) - targets).T).max() <= 1e-12 * lengths.sum()
    kept = rr.limit_violation(q, limits) <= 1e-12
    np.testing.assert_array_equal(kept, res.status == 0)  # status 3 exactly where one breaks
    if starts == 8:
        assert kept.mean() >= 0.99


def test_slsqp_reference_finds_the_closed_form_maximum(pk, rr):
    pytest.importorskip("scipy", reason="scipy is not installed (the bench extra)")
    target = np.array([3.0, 8.744])
    best, converged = rr.slsqp_best(PAPER, target, "link", 4, np.random.default_rng(0))
    assert converged >= 1
    assert best == pytest.approx(math.log(0.5 * float(np.sum(PAPER**2))), abs=1e-8)  # 23.75
    q = pk.PlanarArm(PAPER).solve(
        target, np.radians([150, 90, 80, 60, 40]), objective=pk.Objective()
    )
    assert math.exp(float(rr.log_manipulability(PAPER, q.link_angles, "link")) - best) >= 1 - 1e-3


def test_slsqp_gradients_match_finite_differences(rr):
    rng = np.random.default_rng(2)
    lengths = rng.uniform(0.5, 2.0, 6)
    q = rng.uniform(-3.0, 3.0, 6)
    for wrt in ("link", "joint"):
        fun = rr._objective_and_gradient(lengths, wrt)
        value, grad = fun(q)
        assert value == pytest.approx(-float(rr.log_manipulability(lengths, q, wrt)), abs=1e-12)
        h = 1e-6
        fd = [(fun(q + h * e)[0] - fun(q - h * e)[0]) / (2 * h) for e in np.eye(6)]
        np.testing.assert_allclose(grad, fd, atol=1e-7)


def test_rtb_reference_solves_within_the_limits(pk, rr):
    pytest.importorskip("roboticstoolbox", reason="roboticstoolbox-python is not installed")
    rng = np.random.default_rng(7)
    lengths = rr.arm(N)
    limits = rr.limits_of(N)
    ets = rr.rtb_robot(lengths, limits)
    targets = rr.end_effector(lengths, rr.feasible_poses(N, 5, rng))
    seeds = rr.feasible_poses(N, 5, rng)
    theta, ok, _ = rr.rtb_solve(ets, rr.joint_angles(seeds), targets)
    q = np.cumsum(theta, axis=1)
    assert ok.all()
    assert np.hypot(*(rr.end_effector(lengths, q) - targets).T).max() < 2e-3  # tol 1e-6 on E
    assert rr.limit_violation(q, limits).max() <= 1e-9
