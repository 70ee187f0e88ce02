"""Redundancy resolution: objectives and joint limits, with the end effector still exact.

Expected values come from closed forms (the link-angle manipulability's maximum sum(l^2)/2),
from independent NumPy evaluations of the objective and the limits, and from finite differences
along the self-motion, never from the optimiser's own output.
"""

from __future__ import annotations

from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest

import planarik
from planarik import InvalidInputError, JointLimitError, Objective

PAPER = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
Q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])
TARGET = np.array([3.0, 8.744])


def wrapped_joint_angles(q):
    return np.angle(np.exp(1j * planarik.to_joint_angles(q)))


def violation(q, limits):
    theta = wrapped_joint_angles(q)
    return np.maximum(np.maximum(limits[:, 0] - theta, theta - limits[:, 1]), 0.0).max(axis=-1)


def log_manipulability(lengths, q, wrt):
    """log sqrt(det(J J^T)) by NumPy, from the Jacobian itself."""
    q = np.atleast_2d(q)
    jx = -lengths * np.sin(q)
    jy = lengths * np.cos(q)
    if wrt == "joint":
        jx = np.cumsum(jx[:, ::-1], axis=1)[:, ::-1]
        jy = np.cumsum(jy[:, ::-1], axis=1)[:, ::-1]
    jac = np.stack([jx, jy], axis=1)
    return 0.5 * np.log(np.linalg.det(jac @ np.transpose(jac, (0, 2, 1))))


def end_effector(lengths, q):
    return planarik.forward_kinematics(lengths, q)[..., -1, :]


def feasible_targets(lengths, limits, count, rng):
    """End effectors of random poses within the limits, and random seeds."""
    n = len(lengths)
    lo = np.where(np.isfinite(limits[:, 0]), limits[:, 0], -np.pi)
    hi = np.where(np.isfinite(limits[:, 1]), limits[:, 1], np.pi)
    theta = rng.uniform(lo, hi, (count, n))
    targets = end_effector(lengths, np.cumsum(theta, axis=1))
    return targets, rng.uniform(-np.pi, np.pi, (count, n))


def limits_of(n, degrees=100.0):
    return np.array([[-np.inf, np.inf]] + [[-np.radians(degrees), np.radians(degrees)]] * (n - 1))


def test_link_manipulability_reaches_its_closed_form_maximum_on_the_paper_arm():
    sol = planarik.PlanarArm(PAPER).solve(TARGET, Q0, objective=Objective())
    m = planarik.manipulability(PAPER, sol.link_angles)
    assert m == pytest.approx((PAPER**2).sum() / 2, rel=1e-9)  # 23.75
    assert np.abs(sol.joint_points[-1] - TARGET).max() <= 1e-12 * PAPER.sum()
    links = np.linalg.norm(np.diff(sol.joint_points, axis=0), axis=1)
    assert np.abs(links - PAPER).max() <= 1e-12 * PAPER.sum()


@pytest.mark.parametrize("wrt", ["link", "joint"])
def test_optimised_poses_are_exact_and_never_worse_than_the_plain_sweep(wrt):
    rng = np.random.default_rng(3)
    for n in (3, 5, 8, 12):
        lengths = rng.uniform(0.5, 2.0, n)
        targets, seeds = feasible_targets(lengths, limits_of(n, 180.0), 200, rng)
        plain = planarik.solve_batch(lengths, seeds, targets)
        best = planarik.solve_batch(lengths, seeds, targets, objective=Objective(wrt))
        assert (best.status == 0).all()
        miss = np.linalg.norm(end_effector(lengths, best.link_angles) - targets, axis=1)
        assert miss.max() <= 1e-12 * lengths.sum()
        gain = log_manipulability(lengths, best.link_angles, wrt) - log_manipulability(
            lengths, plain.link_angles, wrt
        )
        assert (gain >= -1e-12).all()
        assert np.median(gain) > 0.01  # it does optimise


@pytest.mark.parametrize("wrt", ["link", "joint"])
def test_the_optimum_is_stationary_along_the_self_motion(wrt):
    """Central differences of log m along random self-motion directions vanish at the optimum.

    A step eps d in the null space of the Jacobian, mapped back by the plain sweep, stays on the
    self-motion; at a local maximum the derivative along it is zero, so the central difference
    is O(eps^2).
    """
    rng = np.random.default_rng(11)
    for n in (4, 6, 9):
        lengths = rng.uniform(0.5, 2.0, n)
        targets, seeds = feasible_targets(lengths, limits_of(n, 180.0), 5, rng)
        best = planarik.solve_batch(lengths, seeds, targets, objective=Objective(wrt))
        for q, target in zip(best.link_angles, targets):
            jac = np.stack([-lengths * np.sin(q), lengths * np.cos(q)])
            null = np.eye(n) - jac.T @ np.linalg.solve(jac @ jac.T, jac)
            f0 = log_manipulability(lengths, q, wrt)[0]
            for _ in range(3):
                d = null @ rng.normal(size=n)
                d /= np.linalg.norm(d)
                eps = 1e-4
                moved = [
                    planarik.solve_batch(lengths, q + s * eps * d, target[None]).link_angles[0]
                    for s in (1.0, -1.0)
                ]
                f_plus, f_minus = (log_manipulability(lengths, m, wrt)[0] for m in moved)
                assert abs(f_plus - f_minus) / (2 * eps) <= 1e-5
                assert f0 >= max(f_plus, f_minus) - 1e-10  # a maximum, not a saddle


def test_limits_are_kept_and_every_pose_is_exact():
    rng = np.random.default_rng(5)
    for n in (5, 20):
        lengths = rng.uniform(0.5, 2.0, n)
        limits = limits_of(n)
        targets, seeds = feasible_targets(lengths, limits, 300, rng)
        plain = planarik.solve_batch(lengths, seeds, targets)
        assert (violation(plain.link_angles, limits) > 0).mean() > 0.3  # the case is exercised
        for starts in (1, 8):
            result = planarik.solve_batch(lengths, seeds, targets, limits=limits, starts=starts)
            solved = result.status == 0
            assert (violation(result.link_angles[solved], limits) == 0).all()
            assert solved.mean() >= (0.9 if starts == 1 else 1.0)
            assert not np.isnan(result.link_angles).any()  # status 3 rows hold a pose too
            miss = np.linalg.norm(end_effector(lengths, result.link_angles) - targets, axis=1)
            assert miss.max() <= 1e-12 * lengths.sum()


def test_limits_alone_keep_a_plain_pose_that_already_keeps_them():
    rng = np.random.default_rng(9)
    lengths = rng.uniform(0.5, 2.0, 6)
    limits = limits_of(6)
    targets, seeds = feasible_targets(lengths, limits, 400, rng)
    plain = planarik.solve_batch(lengths, seeds, targets)
    inside = violation(plain.link_angles, limits) == 0
    assert 0.1 < inside.mean() < 0.9
    result = planarik.solve_batch(lengths, seeds, targets, limits=limits)
    np.testing.assert_array_equal(result.link_angles[inside], plain.link_angles[inside])


def test_limits_alone_move_a_breaking_pose_no_further_than_needed():
    """The feasible pose returned is nearer the plain pose than any other feasible start's."""
    rng = np.random.default_rng(21)
    lengths = rng.uniform(0.5, 2.0, 5)
    limits = limits_of(5)
    targets, seeds = feasible_targets(lengths, limits, 200, rng)
    plain = planarik.solve_batch(lengths, seeds, targets).link_angles
    near = planarik.solve_batch(lengths, seeds, targets, limits=limits)
    other = planarik.solve_batch(
        lengths, seeds, targets, limits=limits, objective=Objective(manipulability=None)
    )
    both = (near.status == 0) & (other.status == 0) & (violation(plain, limits) > 0)
    assert both.sum() > 50

    def distance(q):
        gap = planarik.to_joint_angles(q) - planarik.to_joint_angles(plain[both])
        return np.linalg.norm(np.angle(np.exp(1j * gap)), axis=1)  # wrapped differences

    assert (distance(near.link_angles[both]) <= distance(other.link_angles[both]) + 1e-9).all()


def test_no_pose_within_the_limits_is_status_3_with_the_least_violating_pose():
    # Joints 2 and 3 held straight: the end effector can only be 3 from the base.
    lengths = np.array([1.0, 1.0, 1.0])
    limits = np.array([[-np.inf, np.inf], [0.0, 0.0], [0.0, 0.0]])
    result = planarik.solve_batch(lengths, [0.1, 0.2, 0.3], [[2.0, 0.0]], limits=limits)
    assert result.status[0] == planarik.STATUS_OUTSIDE_LIMITS
    assert not np.isnan(result.link_angles).any()
    arm = planarik.PlanarArm(lengths, limits=limits)
    with pytest.raises(JointLimitError, match="joint [23]") as caught:
        arm.solve([2.0, 0.0], [0.1, 0.2, 0.3])
    assert caught.value.joint in (2, 3) and caught.value.violation > 0  # numbered from 1
    assert isinstance(caught.value, planarik.PlanarikError)
    # In reach of the held pose: solved within the limits.
    ok = arm.solve([0.0, 3.0], [0.1, 0.2, 0.3])
    assert ok.status == 0 and np.abs(ok.joint_points[-1] - [0.0, 3.0]).max() <= 1e-12 * 3


def test_without_objective_or_limits_every_result_is_bitwise_the_plain_sweep():
    rng = np.random.default_rng(2)
    lengths = rng.uniform(0.5, 2.0, 7)
    seeds = rng.uniform(-np.pi, np.pi, (500, 7))
    targets = rng.uniform(-8, 8, (500, 2))
    plain = planarik.solve_batch(lengths, seeds, targets)
    same = planarik.solve_batch(lengths, seeds, targets, objective=None, limits=None, starts=5)
    np.testing.assert_array_equal(plain.link_angles, same.link_angles)
    np.testing.assert_array_equal(plain.status, same.status)


def test_results_do_not_depend_on_the_thread_count():
    rng = np.random.default_rng(4)
    lengths = rng.uniform(0.5, 2.0, 6)
    limits = limits_of(6)
    targets, seeds = feasible_targets(lengths, limits, 3000, rng)
    runs = [
        planarik.solve_batch(
            lengths,
            seeds,
            targets,
            limits=limits,
            objective=Objective("joint", limit_margin=0.1),
            starts=2,
            threads=t,
        )
        for t in (1, 2)
    ]
    assert runs[0].link_angles.tobytes() == runs[1].link_angles.tobytes()
    np.testing.assert_array_equal(runs[0].status, runs[1].status)


def test_plans_stay_exact_and_initial_seeding_closes_a_closed_path():
    arm = planarik.PlanarArm(PAPER, limits=limits_of(5, 150.0))
    circle = planarik.paths.circle([2.0, 6.0], 2.0, steps=36)
    for seeding in ("initial", "previous"):
        plan = arm.plan(Q0, circle, seeding=seeding, objective=Objective())
        assert (plan.status == 0).all()
        assert np.abs(plan.end_effector - circle).max() <= 1e-12 * PAPER.sum()
    closed = arm.plan(Q0, circle, seeding="initial", objective=Objective())
    np.testing.assert_array_equal(closed.link_angles[0], closed.link_angles[-1])


def test_rest_and_limit_margin_pull_the_pose_their_way():
    rest = np.cumsum(np.radians([100.0, 20.0, 20.0, 20.0, 20.0]))
    plain = planarik.PlanarArm(PAPER).solve(TARGET, Q0).link_angles
    rested = planarik.PlanarArm(PAPER).solve(
        TARGET, Q0, objective=Objective(None, rest=rest, rest_weight=1.0)
    )
    gap = np.linalg.norm(wrapped_joint_angles(rested.link_angles) - wrapped_joint_angles(rest))
    assert gap < np.linalg.norm(wrapped_joint_angles(plain) - wrapped_joint_angles(rest))
    limits = limits_of(5, 120.0)
    centred = planarik.PlanarArm(PAPER, limits=limits).solve(
        TARGET, Q0, objective=Objective(None, limit_margin=1.0)
    )

    def margin(q):  # -sum(((theta - centre) / half_span)^2) over the limited joints 2..5
        return -(((wrapped_joint_angles(q)[1:]) / np.radians(120.0)) ** 2).sum()

    assert margin(centred.link_angles) > margin(plain) + 0.01


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"manipulability": "volume"}, "objective.manipulability"),
        ({"manipulability": 3}, "objective.manipulability"),
        ({"manipulability": b"link"}, "objective.manipulability"),
        ({"limit_margin": -1.0}, "objective.limit_margin"),
        ({"rest_weight": float("nan")}, "objective.rest_weight"),
        ({"rest_weight": "1"}, "objective.rest_weight"),
        ({"rest": [[0.0, 1.0]]}, "objective.rest"),
        ({"rest": [0.0, float("inf")]}, r"objective.rest: entry \[1\]"),
    ],
)
def test_a_bad_objective_names_its_field(kwargs, field):
    with pytest.raises(InvalidInputError, match=field):
        Objective(**kwargs)


def test_a_rest_pose_of_the_wrong_length_and_bad_starts_are_refused():
    with pytest.raises(InvalidInputError, match=r"objective.rest: expected shape \(5,\)"):
        planarik.solve_batch(PAPER, Q0, [TARGET], objective=Objective(rest=[0.0, 1.0]))
    for starts in (0, 1025, 1.5, True):
        with pytest.raises(InvalidInputError, match="starts"):
            planarik.solve_batch(PAPER, Q0, [TARGET], objective=Objective(), starts=starts)
    with pytest.raises(InvalidInputError, match="objective: expected a planarik.Objective"):
        planarik.solve_batch(PAPER, Q0, [TARGET], objective="link")


def test_objectives_compare_and_hash_as_values():
    a = Objective(rest=[0.1, 0.2, 0.3], rest_weight=1.0)
    assert a == Objective(rest=np.array([0.1, 0.2, 0.3]), rest_weight=1)
    assert hash(a) == hash(Objective(rest=(0.1, 0.2, 0.3), rest_weight=1.0))
    assert a != Objective(rest=[0.1, 0.2, 0.4], rest_weight=1.0)


def test_a_status_3_pose_violates_no_more_than_the_seed():
    # The seed is exact for its own end effector but breaks +-5 deg limits on joints 2-5.
    limits = limits_of(5, 5.0)
    target = end_effector(PAPER, Q0)
    result = planarik.solve_batch(PAPER, Q0, target[None], limits=limits)
    assert result.status[0] == planarik.STATUS_OUTSIDE_LIMITS
    assert violation(result.link_angles, limits)[0] <= violation(Q0[None], limits)[0] + 1e-12


def test_extra_starts_that_only_tie_leave_the_seed_s_own_optimum_alone():
    """Where the seed's own start reaches the maximum sum(l^2)/2, no other start replaces it."""
    arm = planarik.PlanarArm(PAPER)
    path = planarik.paths.slope_line(end_effector(PAPER, Q0), -1.0, 3.0, steps=10)
    warm = arm.plan(Q0, path, seeding="previous", objective=Objective()).link_angles[6]
    one = arm.solve(path[7], warm, objective=Objective())
    assert planarik.manipulability(PAPER, one.link_angles) == pytest.approx(23.75, rel=1e-12)
    eight = arm.solve(path[7], warm, objective=Objective(), starts=8)
    np.testing.assert_array_equal(one.link_angles, eight.link_angles)


def test_a_joint_limit_error_names_the_joint_from_1_as_the_docs_and_plots_do():
    # Two links of 1 with the elbow (joint 2) held within +-0.01 rad: a target at distance 1
    # needs the elbow at +-2 pi / 3 (law of cosines), so joint 2 is the one broken, by
    # 2 pi / 3 - 0.01 at the least-violating pose.
    arm = planarik.PlanarArm([1.0, 1.0], limits=[[-np.inf, np.inf], [-0.01, 0.01]])
    with pytest.raises(JointLimitError, match=r"breaks joint 2 ") as caught:
        arm.solve([1.0, 0.0], [0.3, 0.5])
    error = caught.value
    assert error.joint == 2 and error.index == (1,)  # a joint's number; an index into theta
    assert error.violation == pytest.approx(2 * np.pi / 3 - 0.01, abs=1e-9)


@pytest.mark.parametrize(
    "weight",
    [np.int64(3), np.float32(0.5), np.float64(2.0), 2, Fraction(1, 2), Decimal("0.5")],
)
def test_an_objective_weight_may_be_any_real_number_type(weight):
    objective = Objective(limit_margin=weight, rest_weight=weight)
    assert objective.limit_margin == objective.rest_weight == float(weight)


@pytest.mark.parametrize("weight", [Decimal("0.1"), True, "1", 1 + 0j])
def test_an_objective_weight_that_is_no_exact_real_number_is_refused(weight):
    with pytest.raises(InvalidInputError, match=r"objective\.limit_margin") as caught:
        Objective(limit_margin=weight)
    assert caught.value.arg == "objective.limit_margin"
