"""Joint limits on PlanarArm: kept as given (read-only), and every bad entry refused by name."""

from __future__ import annotations

import numpy as np
import pytest

import planarik
from planarik import InvalidInputError, ShapeError

LENGTHS = [4.0, 3.5, 3.0, 2.5, 2.0]
INF = np.inf


def test_limits_are_kept_read_only_and_default_to_none():
    assert planarik.PlanarArm(LENGTHS).limits is None
    limits = np.array([[-INF, INF]] + [[-np.radians(100), np.radians(100)]] * 4)
    arm = planarik.PlanarArm(LENGTHS, limits=limits)
    np.testing.assert_array_equal(arm.limits, limits)
    assert arm.limits.shape == (5, 2) and arm.limits.dtype == np.float64
    with pytest.raises(ValueError):
        arm.limits[0, 0] = 0.0
    limits[1, 0] = 0.0  # the arm keeps its own copy
    assert arm.limits[1, 0] == -np.radians(100)
    assert "limits=" in repr(arm)


@pytest.mark.parametrize(
    ("row", "value", "entry"),
    [
        ((2, 0), np.nan, "[2, 0]"),
        ((3, 1), np.nan, "[3, 1]"),
        ((1, 0), INF, "[1, 0]"),
        ((4, 1), -INF, "[4, 1]"),
        ((0, 1), -2.0, "[0, 1]"),  # below its lower bound -1
        ((0, 1), -1.0 + 2 * np.pi + 1e-9, "[0, 1]"),  # a span over 2 pi
    ],
)
def test_bad_entries_are_refused_naming_the_entry(row, value, entry):
    limits = np.array([[-1.0, 1.0]] * 5)
    limits[row] = value
    with pytest.raises(InvalidInputError, match=r"limits: entry " + entry.replace("[", r"\[")):
        planarik.PlanarArm(LENGTHS, limits=limits)


def test_a_full_turn_and_one_sided_bounds_are_accepted():
    limits = np.array([[-np.pi, np.pi], [-INF, 0.5], [-0.5, INF], [0.0, 0.0], [-INF, INF]])
    np.testing.assert_array_equal(planarik.PlanarArm(LENGTHS, limits=limits).limits, limits)


@pytest.mark.parametrize("shape", [(5,), (4, 2), (5, 3), (5, 2, 1)])
def test_wrong_shapes_are_refused(shape):
    with pytest.raises(ShapeError, match=r"limits: expected shape \(5, 2\)"):
        planarik.PlanarArm(LENGTHS, limits=np.zeros(shape))


def test_non_numeric_limits_are_refused():
    with pytest.raises(planarik.InvalidDTypeError, match="limits"):
        planarik.PlanarArm(LENGTHS, limits=[["a", "b"]] * 5)


def test_two_finite_bounds_are_an_arc_that_may_cross_pi():
    arm = planarik.PlanarArm([1.0, 1.0, 1.0], limits=[[-INF, INF], [3.0, 3.5], [-0.5, 0.5]])
    # theta_2 = -3.0 is 3.28 on the circle: inside [3.0, 3.5]; theta_2 = 2.9 is outside.
    inside = np.cumsum([0.2, -3.0, 0.1])
    sol = arm.solve(arm.end_effector(inside), inside)
    assert sol.status == 0
    np.testing.assert_allclose(sol.link_angles, inside, atol=1e-12)
    q = planarik.solve_batch(arm.lengths, inside, [arm.end_effector(inside)], limits=arm.limits)
    assert q.status[0] == 0


def test_unaligned_float64_input_is_copied_not_refused():
    buffer = np.frombuffer(bytearray(8 * 10 + 3), np.float64, count=10, offset=3).reshape(5, 2)
    assert not buffer.flags.aligned
    result = planarik.solve_batch(LENGTHS, np.zeros(5), buffer)
    np.testing.assert_array_equal(
        result.status, planarik.solve_batch(LENGTHS, np.zeros(5), np.zeros((5, 2))).status
    )


def test_repr_builds_the_same_arm_with_every_option():
    from math import inf

    plain = planarik.PlanarArm(LENGTHS)
    assert repr(plain) == f"PlanarArm({list(LENGTHS)})"
    arm = planarik.PlanarArm(
        LENGTHS,
        limits=[[-inf, inf]] + [[-1.5, 1.5]] * 4,
        joint_offsets=[0.1, 0.0, -0.2, 0.0, 0.3],
        joint_signs=[1, -1, 1, 1, -1],
        height=0.25,
        base_offset=[0.5, -0.5],
    )
    again = eval(repr(arm), {"PlanarArm": planarik.PlanarArm, "inf": inf})
    for name in ("lengths", "limits", "joint_offsets", "joint_signs", "base_offset"):
        np.testing.assert_array_equal(getattr(again, name), getattr(arm, name), err_msg=name)
    assert again.height == arm.height == 0.25


@pytest.mark.parametrize(
    ("row", "entry"),
    [
        ((-INF, -4.0), (1, 1)),  # no angle wrapped to (-pi, pi] is at or below -4
        ((4.0, INF), (1, 0)),  # nor at or above 4
        ((-4.0, INF), (1, 0)),  # from -4 up to pi is more than a turn: free, not what it says
        ((-INF, 4.0), (1, 1)),
        ((-INF, -np.nextafter(np.pi, 4)), (1, 1)),  # one ulp beyond -pi
    ],
)
def test_a_one_sided_bound_beyond_pi_is_refused_naming_the_entry(row, entry):
    # Oracle: the circle. One finite bound compares the angle wrapped to (-pi, pi] with it, so
    # a bound beyond +-pi either keeps no angle or every angle: no robot has such a joint.
    limits = np.array([[-INF, INF], row, [-INF, INF]])
    pattern = rf"limits: entry \[{entry[0]}, {entry[1]}\]"
    with pytest.raises(InvalidInputError, match=pattern) as caught:
        planarik.PlanarArm([1.0, 1.0, 1.0], limits=limits)
    assert (caught.value.arg, caught.value.index) == ("limits", entry)
    assert "[-pi, pi]" in str(caught.value)


def test_one_sided_bounds_at_pi_are_kept():
    limits = np.array([[-INF, np.pi], [-np.pi, INF], [-INF, -np.pi], [np.pi, INF]])
    arm = planarik.PlanarArm([1.0, 1.0, 1.0, 1.0], limits=limits)
    np.testing.assert_array_equal(arm.limits, limits)


def test_one_sided_limits_survive_the_urdf_round_trip_as_the_same_robot(tmp_path):
    pytest.importorskip("yourdfpy", reason="needs yourdfpy (planarik[urdf])")
    limits = np.array([[-INF, INF], [-INF, -2.0], [0.5, INF], [3.0, 3.5], [-INF, np.pi]])
    arm = planarik.PlanarArm([1.0, 0.9, 0.8, 0.7, 0.6], limits=limits)
    back = planarik.PlanarArm.from_urdf(arm.to_urdf(tmp_path / "arm.urdf"))
    # Oracle: the core's limit test on a dense grid of angles; the same robot keeps the same
    # angles, however the bounds are written.
    theta = np.linspace(-2 * np.pi, 2 * np.pi, 20001)[:, None].repeat(5, axis=1)
    before = planarik.limit_violations(theta, arm.limits) <= planarik.LIMIT_TOLERANCE
    after = planarik.limit_violations(theta, back.limits) <= planarik.LIMIT_TOLERANCE
    assert (before == after).all()
