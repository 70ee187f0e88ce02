"""Path generators: shapes, endpoints, equal spacing, closure and every kind of bad argument."""

import math

import numpy as np
import pytest

from planarik import paths
from planarik.errors import InvalidInputError, ShapeError


def _spacing(p):
    d = np.diff(p, axis=0)
    return np.hypot(d[:, 0], d[:, 1])


def _assert_path_array(p, m):
    assert p.shape == (m, 2)
    assert p.dtype == np.float64
    assert p.flags.c_contiguous


# --- slope_line ---------------------------------------------------------------------------------


def test_slope_line_reproduces_the_papers_line():
    p = paths.slope_line((-0.1611, 11.9051), -1.0, 3.0)
    _assert_path_array(p, 11)
    a = 11.9051 - (-1.0) * (-0.1611)
    assert a == pytest.approx(11.7440, abs=1e-12)
    assert p[-1, 0] == 3.0
    assert p[-1, 1] == pytest.approx(8.7440, abs=1e-12)
    assert p[0].tolist() == [-0.1611, 11.9051]
    np.testing.assert_allclose(p[:, 1], a - p[:, 0], atol=1e-12)


def test_slope_line_points_are_equally_spaced_in_x():
    p = paths.slope_line((0.0, 1.0), 2.0, 5.0, steps=4)
    np.testing.assert_allclose(p[:, 0], [0.0, 1.25, 2.5, 3.75, 5.0], atol=1e-15)
    np.testing.assert_allclose(p[:, 1], 1.0 + 2.0 * p[:, 0], atol=1e-14)


def test_slope_line_can_run_towards_negative_x():
    p = paths.slope_line((2.0, 0.0), 0.5, -2.0, steps=2)
    np.testing.assert_allclose(p, [[2.0, 0.0], [0.0, -1.0], [-2.0, -2.0]], atol=1e-15)


# --- segment ------------------------------------------------------------------------------------


def test_segment_has_exact_endpoints_and_equal_steps():
    p0, p1 = (0.1, -0.7), (3.3, 2.9)
    p = paths.segment(p0, p1, 7)
    _assert_path_array(p, 8)
    assert p[0].tolist() == list(p0) and p[-1].tolist() == list(p1)
    np.testing.assert_allclose(_spacing(p), math.hypot(3.2, 3.6) / 7, rtol=1e-12)


def test_segment_with_one_step_is_its_two_endpoints():
    np.testing.assert_array_equal(paths.segment((1, 2), (3, 4), 1), [[1.0, 2.0], [3.0, 4.0]])


def test_segment_accepts_integer_inputs_and_returns_float64():
    p = paths.segment(np.array([0, 0], dtype=np.int32), [2, 0], np.int64(2))
    assert p.dtype == np.float64
    np.testing.assert_array_equal(p, [[0, 0], [1, 0], [2, 0]])


# --- polyline -----------------------------------------------------------------------------------


def test_polyline_spacing_is_equal_along_the_polyline():
    # An L of length 2: 8 intervals of 0.25 put a point exactly on the corner.
    p = paths.polyline([[0, 0], [1, 0], [1, 1]], steps=8)
    _assert_path_array(p, 9)
    np.testing.assert_allclose(p[4], [1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(_spacing(p), 0.25, rtol=1e-12)


def test_polyline_cuts_a_corner_when_spacing_does_not_land_on_it():
    p = paths.polyline([[0, 0], [1, 0], [1, 1]], steps=3)
    # Arc length 2/3 and 4/3: the second point is on the first leg, the third on the second.
    np.testing.assert_allclose(p, [[0, 0], [2 / 3, 0], [1, 1 / 3], [1, 1]], atol=1e-15)


def test_polyline_from_spacing_uses_ceil_of_length_over_spacing():
    w = [[0, 0], [3, 0], [3, 4]]  # length 7
    assert paths.polyline(w, spacing=1.0).shape == (8, 2)
    assert paths.polyline(w, spacing=2.0).shape == (5, 2)  # ceil(3.5) = 4 intervals
    assert paths.polyline(w, spacing=100.0).shape == (2, 2)
    assert (_spacing(paths.polyline(w, spacing=0.3)) <= 0.3 + 1e-12).all()


def test_polyline_spacing_that_divides_the_length_up_to_rounding_adds_no_interval():
    assert paths.polyline([[0, 0], [0.7, 0]], spacing=0.1).shape == (8, 2)
    assert paths.polyline([[0, 0], [0.3, 0]], spacing=0.1).shape == (4, 2)


def test_polyline_includes_first_and_last_waypoint_exactly():
    w = np.array([[0.1, 0.2], [1.7, -0.3], [2.9, 4.4], [-1.3, 0.7]])
    p = paths.polyline(w, steps=13)
    assert p[0].tolist() == w[0].tolist() and p[-1].tolist() == w[-1].tolist()


def test_polyline_skips_repeated_waypoints():
    p = paths.polyline([[0, 0], [0, 0], [2, 0], [2, 0]], steps=4)
    np.testing.assert_allclose(p[:, 0], [0, 0.5, 1, 1.5, 2], atol=1e-15)
    assert np.isfinite(p).all()


def test_polyline_of_identical_points_repeats_the_point():
    np.testing.assert_array_equal(paths.polyline([[1, 2], [1, 2]], steps=3), [[1, 2]] * 4)


# --- arc and circle -----------------------------------------------------------------------------


def test_arc_points_lie_on_the_circle_at_equal_angles():
    c, r = np.array([1.0, -2.0]), 2.5
    p = paths.arc(c, r, 0.0, math.pi / 2, 6)
    _assert_path_array(p, 7)
    np.testing.assert_allclose(np.hypot(*(p - c).T), r, rtol=1e-14)
    ang = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0])
    np.testing.assert_allclose(np.diff(ang), math.pi / 12, rtol=1e-12)
    np.testing.assert_allclose(p[-1], [1.0, 0.5], atol=1e-15)


def test_arc_runs_clockwise_when_end_angle_is_smaller():
    p = paths.arc((0, 0), 1.0, math.pi / 2, 0.0, 2)
    np.testing.assert_allclose(p[1], [math.sqrt(0.5), math.sqrt(0.5)], atol=1e-15)
    np.testing.assert_allclose(p[-1], [1.0, 0.0], atol=1e-15)


def test_circle_is_closed_bitwise_and_equally_spaced():
    p = paths.circle((0.3, 7.1), 2.0, 24, start_angle=0.4)
    _assert_path_array(p, 25)
    assert p[0].tobytes() == p[-1].tobytes()
    np.testing.assert_allclose(_spacing(p), 2 * 2.0 * math.sin(math.pi / 24), rtol=1e-12)
    np.testing.assert_allclose(p[0], [0.3 + 2 * math.cos(0.4), 7.1 + 2 * math.sin(0.4)])


def test_circle_runs_counter_clockwise():
    p = paths.circle((0, 0), 1.0, 4)
    np.testing.assert_allclose(p[:4], [[1, 0], [0, 1], [-1, 0], [0, -1]], atol=1e-15)


def test_zero_radius_is_allowed_and_gives_a_point():
    np.testing.assert_array_equal(paths.circle((1, 1), 0.0, 3), [[1, 1]] * 4)


# --- resample -----------------------------------------------------------------------------------


def test_resample_gives_equal_arc_length_and_keeps_endpoints():
    rng = np.random.default_rng(3)
    user = np.cumsum(rng.normal(size=(40, 2)), axis=0)
    p = paths.resample(user, 100)
    _assert_path_array(p, 101)
    assert p[0].tolist() == user[0].tolist() and p[-1].tolist() == user[-1].tolist()
    # Chords are at most the arc-length step, and equal to it away from the corners.
    step = _spacing(user).sum() / 100
    assert (_spacing(p) <= step * (1 + 1e-12)).all()
    assert np.median(_spacing(p)) == pytest.approx(step, rel=1e-9)


def test_resample_keeps_a_closed_path_closed():
    p = paths.resample(paths.circle((0, 0), 1.0, 7), 50)
    assert p[0].tobytes() == p[-1].tobytes()


def test_resample_accepts_fortran_ordered_and_integer_input():
    user = np.asfortranarray(np.array([[0, 0], [4, 0]], dtype=np.int64))
    p = paths.resample(user, 4)
    assert p.flags.c_contiguous and p.dtype == np.float64
    np.testing.assert_array_equal(p[:, 0], [0, 1, 2, 3, 4])


# --- bad arguments ------------------------------------------------------------------------------

BAD_CALLS = [
    ("start", lambda: paths.slope_line((0.0, np.nan), 1.0, 2.0)),
    ("start", lambda: paths.slope_line((0.0, 1.0, 2.0), 1.0, 2.0)),
    ("slope", lambda: paths.slope_line((0, 0), np.inf, 2.0)),
    ("slope", lambda: paths.slope_line((0, 0), [1.0, 2.0], 2.0)),
    ("target_x", lambda: paths.slope_line((0, 0), 1.0, np.nan)),
    ("steps", lambda: paths.slope_line((0, 0), 1.0, 2.0, steps=0)),
    ("steps", lambda: paths.slope_line((0, 0), 1.0, 2.0, steps=2.5)),
    ("steps", lambda: paths.slope_line((0, 0), 1.0, 2.0, steps=True)),
    ("p0", lambda: paths.segment((np.inf, 0), (1, 1), 3)),
    ("p1", lambda: paths.segment((0, 0), [[1, 1]], 3)),
    ("p1", lambda: paths.segment((0, 0), ("a", "b"), 3)),
    ("steps", lambda: paths.segment((0, 0), (1, 1), -1)),
    ("waypoints", lambda: paths.polyline([[0, 0]], steps=3)),
    ("waypoints", lambda: paths.polyline([[0, 0, 0], [1, 1, 1]], steps=3)),
    ("waypoints", lambda: paths.polyline([0, 1, 2], steps=3)),
    ("row 1", lambda: paths.polyline([[0, 0], [np.nan, 1], [2, 2]], steps=3)),
    ("steps and spacing", lambda: paths.polyline([[0, 0], [1, 1]], steps=3, spacing=0.5)),
    ("steps and spacing", lambda: paths.polyline([[0, 0], [1, 1]])),
    ("spacing", lambda: paths.polyline([[0, 0], [1, 1]], spacing=0.0)),
    ("spacing", lambda: paths.polyline([[0, 0], [1, 1]], spacing=-1.0)),
    ("spacing", lambda: paths.polyline([[0, 0], [1, 1]], spacing=np.nan)),
    ("spacing", lambda: paths.polyline([[0, 0], [1e6, 0]], spacing=1e-9)),
    ("center", lambda: paths.arc((0, np.nan), 1.0, 0.0, 1.0, 3)),
    ("radius", lambda: paths.arc((0, 0), -1.0, 0.0, 1.0, 3)),
    ("radius", lambda: paths.circle((0, 0), np.nan, 3)),
    ("start_angle", lambda: paths.arc((0, 0), 1.0, np.inf, 1.0, 3)),
    ("end_angle", lambda: paths.arc((0, 0), 1.0, 0.0, np.nan, 3)),
    ("steps", lambda: paths.arc((0, 0), 1.0, 0.0, 1.0, 0)),
    ("radius", lambda: paths.circle((0, 0), -0.5, 8)),
    ("steps", lambda: paths.circle((0, 0), 1.0, 0)),
    ("start_angle", lambda: paths.circle((0, 0), 1.0, 8, start_angle=np.nan)),
    ("path", lambda: paths.resample(np.zeros((1, 2)), 5)),
    ("path", lambda: paths.resample(np.zeros((5, 3)), 5)),
    ("path", lambda: paths.resample(np.array([[0, 0], [1, 1]], dtype=bool), 5)),
    ("row 2", lambda: paths.resample([[0, 0], [1, 1], [np.inf, 1]], 5)),
    ("steps", lambda: paths.resample([[0, 0], [1, 1]], 0)),
]


BAD_CALL_IDS = [f"{i}-{named}" for i, (named, _) in enumerate(BAD_CALLS)]


@pytest.mark.parametrize(("named", "call"), BAD_CALLS, ids=BAD_CALL_IDS)
def test_bad_arguments_raise_invalid_input_naming_the_argument(named, call):
    with pytest.raises(InvalidInputError, match=named):
        call()


def test_bad_arguments_are_value_errors_and_shape_errors_where_the_shape_is_wrong():
    with pytest.raises(ValueError):
        paths.circle((0, 0), -1.0, 3)
    with pytest.raises(ShapeError):
        paths.segment((0, 0, 0), (1, 1), 2)
