"""The rebuilt optimiser's promises: no false status 3 where it can be decided, starts that stop,
the link measure's tie-break, and a tightly limited long arm.

Oracles: poses planted first (so a feasible pose is known to exist), NumPy forward kinematics
and limit tests, and the closed-form maximum ``sum(l^2) / 2`` of the link measure; never the
optimiser's own output.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import planarik
from planarik import Objective

TOLERANCE = planarik.LIMIT_TOLERANCE


def end_effector(lengths, q):
    q = np.asarray(q)
    return np.stack([(lengths * np.cos(q)).sum(-1), (lengths * np.sin(q)).sum(-1)], axis=-1)


def violation(q, limits):
    """(B,) the largest distance of a joint angle outside its arc (two finite bounds)."""
    theta = planarik.to_joint_angles(q)
    span = limits[:, 1] - limits[:, 0]
    past = np.mod(theta - limits[:, 0], 2 * np.pi)
    beyond = np.where(past <= span, 0.0, np.minimum(past - span, 2 * np.pi - past))
    return beyond.max(axis=-1)


def planted(lengths, limits, count, rng):
    """Targets that are end effectors of poses drawn inside ``limits`` (finite arcs)."""
    theta = rng.uniform(limits[:, 0], limits[:, 1], (count, len(lengths)))
    return end_effector(lengths, np.cumsum(theta, axis=1))


def test_the_two_link_case_of_the_hostile_pass_is_solved_within_both_ranges():
    # theta (1.1573, -1.1152) is exact and inside both ranges; the sweep's pose is not.
    lengths = np.array([0.5, 1.0])
    limits = np.array([[0.0, 2.5], [-2.2, 1.8]])
    result = planarik.solve_batch(lengths, [0.0, 0.0], [[1.2, 0.5]], limits=limits)
    assert result.status[0] == planarik.STATUS_SOLVED
    q = result.link_angles
    assert np.abs(end_effector(lengths, q) - [1.2, 0.5]).max() <= 1e-12 * lengths.sum()
    assert violation(q, limits)[0] <= TOLERANCE
    np.testing.assert_allclose(planarik.to_joint_angles(q)[0], [1.1573, -1.1152], atol=1e-4)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("kind", ["+-45", "arc"])
def test_two_and_three_links_never_give_a_false_status_3(n, kind):
    rng = np.random.default_rng(40 + n)
    lengths = rng.uniform(0.5, 2.0, n)
    if kind == "arc":  # bounds that cross +-pi
        centre = math.pi + rng.uniform(-0.4, 0.4, n)
        limits = np.stack([centre - 0.8, centre + 0.8], axis=1)
    else:
        limits = np.array([[-math.radians(45), math.radians(45)]] * n)
    limits[0] = [-math.pi, math.pi]  # the first joint free (a full turn)
    targets = planted(lengths, limits, 1000, rng)
    seeds = rng.uniform(-math.pi, math.pi, (1000, n))
    result = planarik.solve_batch(lengths, seeds, targets, limits=limits)
    assert (result.status == planarik.STATUS_SOLVED).all()
    assert violation(result.link_angles, limits).max() <= TOLERANCE
    miss = np.linalg.norm(end_effector(lengths, result.link_angles) - targets, axis=1)
    assert miss.max() <= 1e-12 * lengths.sum()


def test_a_long_arm_limited_everywhere_bends_evenly():
    # n = 1000 links of 1, every joint within +-0.01 rad; planted: a constant bend of 0.0038.
    n = 1000
    lengths = np.ones(n)
    limits = np.array([[-0.01, 0.01]] * n)
    target = end_effector(lengths, np.cumsum(np.full(n, 0.0038)))
    result = planarik.solve_batch(lengths, np.zeros(n), target[None], limits=limits)
    assert result.status[0] == planarik.STATUS_SOLVED
    assert violation(result.link_angles, limits)[0] <= TOLERANCE
    assert np.linalg.norm(end_effector(lengths, result.link_angles[0]) - target) <= 1e-12 * n


def test_extra_starts_never_replace_a_feasible_pose_of_the_seed_s_own_start():
    rng = np.random.default_rng(8)
    lengths = rng.uniform(0.5, 2.0, 8)
    limits = np.array([[-math.pi, math.pi]] + [[-1.2, 1.2]] * 7)
    targets = planted(lengths, limits, 500, rng)
    seeds = rng.uniform(-math.pi, math.pi, (500, 8))
    one = planarik.solve_batch(lengths, seeds, targets, limits=limits, starts=1)
    eight = planarik.solve_batch(lengths, seeds, targets, limits=limits, starts=8)
    solved = one.status == planarik.STATUS_SOLVED
    assert solved.mean() > 0.99
    np.testing.assert_array_equal(eight.link_angles[solved], one.link_angles[solved])


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_the_link_measure_s_maxima_tie_break_closes_a_closed_path_exactly(seeding):
    """Where the maxima form a set, the one chosen depends on the target (and q0) alone."""
    arm = planarik.PlanarArm(np.linspace(1.4, 0.6, 12))
    q0 = np.radians(np.linspace(120, -60, 12))
    start = arm.end_effector(q0)
    circle = planarik.paths.circle(start - (0.0, 2.0), 2.0, 72, start_angle=math.pi / 2)
    loops = np.concatenate([circle] + [circle[1:]] * 4)
    plan = arm.plan(q0, loops, seeding=seeding, objective=Objective("link"))
    top = (arm.lengths**2).sum() / 2
    m = planarik.manipulability(arm.lengths, plan.link_angles)
    assert m.min() >= top * (1 - 1e-11)  # every point at the global maximum
    theta = planarik.to_joint_angles(plan.link_angles)
    for loop in range(1, 6):
        gap = np.angle(np.exp(1j * (theta[72 * loop] - theta[0])))
        assert np.abs(gap).max() <= 1e-9, f"loop {loop}"


def test_one_start_reaches_the_link_measure_s_bound_wherever_many_starts_do():
    """A property: where any of 32 starts reaches ``sum(l^2) / 2`` (the closed-form maximum,
    so the set of maxima reaches the target), the seed's own start does on >= 99% of them."""
    rng = np.random.default_rng(12)
    lengths = rng.uniform(0.5, 2.0, 9)
    targets = end_effector(lengths, rng.uniform(-math.pi, math.pi, (300, 9))) * 0.5
    top = (lengths**2).sum() / 2
    at_top = {}
    for starts in (1, 32):
        result = planarik.solve_batch(
            lengths, np.zeros(9), targets, objective=Objective("link"), starts=starts
        )
        at_top[starts] = planarik.manipulability(lengths, result.link_angles) >= top * (1 - 1e-11)
    reachable = at_top[32]
    assert reachable.mean() > 0.9  # the case is exercised
    assert at_top[1][reachable].mean() >= 0.99


def test_optimised_plans_stay_exact_with_link_angles_in_minus_pi_pi():
    """A "previous" plan with the link measure once came back 1e6 rad out (a huge least-norm
    step next to a singular pose), and its end effector 4e-10 off: angles are now wrapped and
    steps capped. Checked against NumPy forward kinematics of the returned angles."""
    lengths = np.random.default_rng(1005).uniform(0.5, 2.0, 5)
    rng = np.random.default_rng(11 * 5 + 200)  # benches/cases.py's plan_case(5, 200, 101)
    inner, outer = max(0.0, 2 * lengths.max() - lengths.sum()), lengths.sum()
    radius = np.sqrt(rng.uniform(inner**2, outer**2, 400))
    angle = rng.uniform(-math.pi, math.pi, 400)
    ends = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1).reshape(200, 2, 2)
    radius, angle = np.hypot(ends[..., 0], ends[..., 1]), np.arctan2(ends[..., 1], ends[..., 0])
    s = np.linspace(0.0, 1.0, 101)[None, :]
    r = radius[:, :1] + s * (radius[:, 1:] - radius[:, :1])
    a = angle[:, :1] + s * (angle[:, 1:] - angle[:, :1])
    paths = np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)
    q0 = rng.uniform(-math.pi, math.pi, 5)
    for objective in (Objective("link"), Objective("joint")):
        plan = planarik.plan_batch(lengths, q0, paths, seeding="previous", objective=objective)
        assert (plan.status == planarik.STATUS_SOLVED).all()
        miss = np.linalg.norm(end_effector(lengths, plan.link_angles) - paths, axis=-1)
        assert miss.max() <= 1e-12 * lengths.sum()
        assert np.abs(plan.link_angles).max() <= math.pi
