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
