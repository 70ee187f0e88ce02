"""Property tests of the sweep's contract (docs/method.md) on random arms.

Arms have 2 to 50 links of length 0.1 to 10; some have a dominant link (longer than all the
others together, so the workspace has a hole ``r_n > 0``), some repeat a few lengths exactly
(degenerate coincidences such as ``l_1 = l_2``). Every solve must put the end effector on a
reachable target to ``1e-12 * R_n`` with every link at its length, and follow the unreachable
policy outside the annulus.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import planarik

TOL = 1e-12  # times R_n
ANGLE = st.floats(-math.pi, math.pi)
FRACTION = st.floats(0.0, 1.0)
DECADES = st.floats(0.0, 250.0).map(lambda e: 10.0**e)  # 1 to 1e250, log-uniform


def annulus(lengths: np.ndarray) -> tuple[float, float]:
    """``(r_n, R_n)`` computed here, independently of the core."""
    outer = float(np.sum(lengths))
    return max(0.0, 2.0 * float(np.max(lengths)) - outer), outer


@st.composite
def arms(draw) -> np.ndarray:
    kind = draw(st.sampled_from(["random", "dominant", "repeated"]))
    if kind == "dominant":
        n = draw(st.integers(2, 20))
        others = draw(st.lists(st.floats(0.1, 0.45), min_size=n - 1, max_size=n - 1))
        total = sum(others)
        big = total + draw(st.floats(0.01, 1.0)) * (10.0 - total)
        where = draw(st.integers(0, n - 1))
        lengths = others[:where] + [big] + others[where:]
    elif kind == "repeated":
        n = draw(st.integers(2, 50))
        lengths = draw(st.lists(st.sampled_from([0.5, 1.0, 2.0, 7.5]), min_size=n, max_size=n))
    else:
        n = draw(st.integers(2, 50))
        lengths = draw(st.lists(st.floats(0.1, 10.0), min_size=n, max_size=n))
    return np.array(lengths)


@st.composite
def seeds(draw, n: int) -> np.ndarray:
    if draw(st.booleans()):
        return np.array(draw(st.lists(ANGLE, min_size=n, max_size=n)))
    return np.full(n, draw(ANGLE))  # a stretched, singular seed


def point(radius: float, angle: float) -> np.ndarray:
    return np.array([radius * math.cos(angle), radius * math.sin(angle)])


@st.composite
def reachable(draw, lengths: np.ndarray) -> np.ndarray:
    inner, outer = annulus(lengths)
    return point(inner + draw(FRACTION) * (outer - inner), draw(ANGLE))


@st.composite
def unreachable(draw, lengths: np.ndarray) -> np.ndarray:
    """Outside the annulus by a relative 1e-9 or more, at any magnitude a float can hold."""
    inner, outer = annulus(lengths)
    if inner > 0 and draw(st.booleans()):
        limit = inner * (1 - 1e-9)
        scale = st.one_of(FRACTION, DECADES.map(lambda u: 1.0 / u))
        radius = limit * draw(scale)
    else:
        limit = outer * (1 + 1e-9)
        radius = draw(st.one_of(st.floats(1.0, 11.0), DECADES).map(lambda u: limit * u))
    return point(radius, draw(ANGLE))


def assert_exact(lengths: np.ndarray, q: np.ndarray, target: np.ndarray) -> None:
    """FK of ``q`` puts the end effector on ``target`` with every link at its length."""
    _, outer = annulus(lengths)
    points = planarik.forward_kinematics(lengths, q)
    np.testing.assert_allclose(points[-1], target, rtol=0, atol=TOL * outer)
    links = np.hypot(*np.diff(points, axis=0).T)
    np.testing.assert_allclose(links, lengths, rtol=0, atol=TOL * outer)


def test_the_core_reports_the_annulus_computed_here():
    for lengths in ([4, 3.5, 3, 2.5, 2], [5, 1, 1, 1], [1, 1], [0.1, 10, 0.2]):
        lengths = np.array(lengths, dtype=float)
        assert planarik.PlanarArm(lengths).reach == annulus(lengths)  # exact sums here


@given(st.data())
def test_solve_lands_on_a_reachable_target(data):
    lengths = data.draw(arms())
    seed = data.draw(seeds(len(lengths)))
    target = data.draw(reachable(lengths))
    solution = planarik.PlanarArm(lengths).solve(target, seed)
    assert solution.status == planarik.STATUS_SOLVED
    assert_exact(lengths, solution.link_angles, target)
    _, outer = annulus(lengths)
    np.testing.assert_allclose(solution.joint_points[-1], target, rtol=0, atol=TOL * outer)
    links = np.hypot(*np.diff(solution.joint_points, axis=0).T)
    np.testing.assert_allclose(links, lengths, rtol=0, atol=TOL * outer)


@given(st.data())
def test_solve_batch_lands_on_reachable_targets(data):
    lengths = data.draw(arms())
    rows = data.draw(st.integers(1, 8))
    seed_rows = np.stack([data.draw(seeds(len(lengths))) for _ in range(rows)])
    targets = np.stack([data.draw(reachable(lengths)) for _ in range(rows)])
    q, status = planarik.solve_batch(lengths, seed_rows, targets)
    assert status.tolist() == [planarik.STATUS_SOLVED] * rows
    for b in range(rows):
        assert_exact(lengths, q[b], targets[b])


@given(st.data())
def test_unreachable_raise_names_the_distance_and_the_annulus(data):
    lengths = data.draw(arms())
    target = data.draw(unreachable(lengths))
    inner, outer = annulus(lengths)
    arm = planarik.PlanarArm(lengths)
    seed = np.zeros(len(lengths))
    for call in (
        lambda: arm.solve(target, seed, unreachable="raise"),
        lambda: arm.solve(target, seed),  # the default for one target
        lambda: planarik.solve_batch(lengths, seed, target[None], unreachable="raise"),
    ):
        try:
            call()
        except planarik.UnreachableTargetError as error:
            assert error.distance == float(np.hypot(*target))
            assert (error.inner, error.outer) == arm.reach
            assert abs(error.inner - inner) <= 1e-14 * outer
            assert abs(error.outer - outer) <= 1e-14 * outer
        else:
            raise AssertionError(f"no error for {target!r}, annulus {inner, outer}")


@given(st.data())
def test_unreachable_nan_gives_nan_rows_and_status_2(data):
    lengths = data.draw(arms())
    target = data.draw(unreachable(lengths))
    seed = data.draw(seeds(len(lengths)))
    solution = planarik.PlanarArm(lengths).solve(target, seed, unreachable="nan")
    assert solution.status == planarik.STATUS_UNREACHABLE == 2
    assert np.isnan(solution.link_angles).all()
    assert np.isnan(solution.joint_points).all()
    q, status = planarik.solve_batch(lengths, seed, target[None])  # "nan" is the batch default
    assert status.tolist() == [2]
    assert q.shape == (1, len(lengths)) and np.isnan(q).all()


@given(st.data())
def test_unreachable_clamp_solves_the_nearest_workspace_point(data):
    lengths = data.draw(arms())
    target = data.draw(unreachable(lengths))
    seed = data.draw(seeds(len(lengths)))
    inner, outer = annulus(lengths)
    distance = float(np.hypot(*target))
    solution = planarik.PlanarArm(lengths).solve(target, seed, unreachable="clamp")
    assert solution.status == planarik.STATUS_CLAMPED == 1
    radius = outer if distance > outer else inner
    if distance > 0:
        scaled = target / np.abs(target).max()  # a subnormal |t| has few digits: scale first
        nearest = scaled / float(np.hypot(*scaled)) * radius
    else:  # no direction: any point of the inner circle is nearest
        end = solution.joint_points[-1]
        nearest = end / float(np.hypot(*end)) * radius
    assert_exact(lengths, solution.link_angles, nearest)


@pytest.mark.parametrize("magnitude", [1e-300, 1e-200, 1e-160, 1e-100])
def test_clamp_keeps_the_direction_of_a_tiny_target(magnitude):
    lengths = np.array([1.0, 0.5])  # the hole has radius 0.5
    target = np.array([magnitude, 0.0])
    q, status = planarik.solve_batch(lengths, [1.0, 1.0], target[None], unreachable="clamp")
    assert status.tolist() == [planarik.STATUS_CLAMPED]
    assert_exact(lengths, q[0], np.array([0.5, 0.0]))


@pytest.mark.parametrize("magnitude", [1e100, 1e160, 1e200, 1e300])
def test_clamp_keeps_the_direction_of_a_huge_target(magnitude):
    lengths = np.array([1.0, 0.5])
    target = np.array([magnitude, magnitude])
    q, status = planarik.solve_batch(lengths, [1.0, 1.0], target[None], unreachable="clamp")
    assert status.tolist() == [planarik.STATUS_CLAMPED]
    assert_exact(lengths, q[0], np.full(2, 1.5 / math.sqrt(2.0)))


NORMAL = 1e-100  # keeps every coordinate times 2^-480 a normal float


@given(st.data())
def test_scaling_by_a_power_of_two_scales_the_solution_exactly(data):
    """Every step of the sweep commutes with scaling by 2^k while no product of two lengths
    overflows or underflows, so the link angles are bitwise the same."""
    lengths = data.draw(arms())
    inner, outer = annulus(lengths)
    angle = ANGLE.filter(lambda a: a == 0 or abs(a) > NORMAL)
    fraction = FRACTION.filter(lambda u: u == 0 or u > NORMAL)
    seed = np.array(data.draw(st.lists(angle, min_size=len(lengths), max_size=len(lengths))))
    targets = np.stack(
        [
            point(inner + data.draw(fraction) * (outer - inner), data.draw(angle)),
            point(outer * (1 + 1e-9) * data.draw(st.floats(1.0, 100.0)), data.draw(angle)),
            point(inner * (1 - 1e-9) * data.draw(fraction), data.draw(angle)),
        ]
    )
    scale = 2.0 ** data.draw(st.integers(-480, 480))
    expected = planarik.solve_batch(lengths, seed, targets, unreachable="clamp")
    got = planarik.solve_batch(lengths * scale, seed, targets * scale, unreachable="clamp")
    np.testing.assert_array_equal(got.status, expected.status)
    np.testing.assert_array_equal(got.link_angles, expected.link_angles)


@pytest.mark.parametrize("exponent", [-600, -540, 520, 600])
def test_an_arm_at_an_extreme_scale_still_keeps_the_contract(exponent):
    """Lengths of 1e-180 or 1e156 are finite and > 0: valid input. Solved must mean solved."""
    scale = 2.0**exponent
    lengths = np.array([4.0, 3.5, 3.0, 2.5, 2.0]) * scale
    targets = np.array([[3.0, 8.0], [1.0, 1.0], [-14.9, 0.1]]) * scale
    q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])
    q, status = planarik.solve_batch(lengths, q0, targets)
    assert status.tolist() == [planarik.STATUS_SOLVED] * 3
    assert np.isfinite(q).all()
    for b in range(3):
        assert_exact(lengths, q[b], targets[b])


@given(st.data())
def test_a_closed_path_with_initial_seeding_returns_bitwise(data):
    lengths = data.draw(arms())
    inner, outer = annulus(lengths)
    rho = inner + data.draw(st.floats(0.05, 0.95)) * (outer - inner)
    radius = data.draw(st.floats(0.01, 1.0)) * min(outer - rho, rho - inner)
    center = point(rho, data.draw(ANGLE))
    path = planarik.paths.circle(center, radius, data.draw(st.integers(3, 40)))
    assert np.array_equal(path[0], path[-1])
    q0 = data.draw(seeds(len(lengths)))
    plan = planarik.PlanarArm(lengths).plan(q0, path, seeding="initial")
    assert (plan.status == planarik.STATUS_SOLVED).all()
    assert np.array_equal(plan.link_angles[0], plan.link_angles[-1])
    assert np.array_equal(plan.joint_points[0], plan.joint_points[-1])
    np.testing.assert_allclose(plan.end_effector, path, rtol=0, atol=TOL * outer)


@given(st.data())
def test_the_stretched_arms_end_effector_solves_on_the_outer_boundary(data):
    lengths = data.draw(arms())
    angle = data.draw(ANGLE)
    target = planarik.forward_kinematics(lengths, np.full(len(lengths), angle))[-1]
    seed = data.draw(seeds(len(lengths)))
    solution = planarik.PlanarArm(lengths).solve(target, seed)
    assert solution.status == planarik.STATUS_SOLVED
    assert_exact(lengths, solution.link_angles, target)


@given(st.data())
def test_a_target_on_the_inner_boundary_solves(data):
    lengths = data.draw(arms())
    inner, _ = annulus(lengths)
    angle = data.draw(ANGLE)
    seed = data.draw(seeds(len(lengths)))
    arm = planarik.PlanarArm(lengths)
    # the folded pose: the longest link along `angle`, all the others against it
    longest = int(np.argmax(lengths))
    folded = np.full(len(lengths), angle + math.pi)
    folded[longest] = angle
    for target in (point(inner, angle), arm.end_effector(folded)):
        solution = arm.solve(target, seed)
        assert solution.status == planarik.STATUS_SOLVED
        assert_exact(lengths, solution.link_angles, target)


@pytest.mark.parametrize("scale", [1.0, 1e-6, 1e6])
def test_the_boundary_tolerance_is_1e_12_of_the_reach_on_both_circles(scale):
    """docs/method.md 3.1: outside the annulus by up to ``1e-12 x R_n`` is reachable (status 0),
    further is not; relative to ``R_n`` (8 here), also at the hole's edge ``r_n = 2``. Half and
    twice the tolerance stay clear of the rounding of ``|t|`` (a few ulps, ~1e-16 relative)."""
    lengths = np.array([5.0, 1.0, 1.0, 1.0]) * scale
    inner, outer = annulus(lengths)
    band = 1e-12 * outer
    cases = [
        (outer + 0.5 * band, planarik.STATUS_SOLVED),
        (outer + 2.0 * band, planarik.STATUS_UNREACHABLE),
        (inner - 0.5 * band, planarik.STATUS_SOLVED),
        (inner - 2.0 * band, planarik.STATUS_UNREACHABLE),
    ]
    angle = 0.7
    targets = np.array([point(radius, angle) for radius, _ in cases])
    q, status = planarik.solve_batch(lengths, np.zeros(4), targets)
    assert status.tolist() == [expected for _, expected in cases]
    # A solved one is moved radially onto its circle (by at most the band) and solved there.
    assert_exact(lengths, q[0], point(outer, angle))
    assert_exact(lengths, q[2], point(inner, angle))
