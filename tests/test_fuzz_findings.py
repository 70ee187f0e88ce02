"""Regression tests of the kernel faults the fuzzers found, each against an independent value.

The table of findings in fuzz/README.md: lengths lost next to the base (equal first links), a
plan's manipulability not that of its own angles, a clamp that lost its direction on a tiny arm,
manipulability overflowing or underflowing on huge or tiny arms, a link at DBL_MAX, a subnormal
reach, a limit broken by less than 1e-162 rad, a subnormal target on equal links.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

import planarik

mpmath.mp.dps = 50


def mp_manipulability(lengths, q, wrt="link"):
    """sqrt(det(J J^T)) at 50 digits, from the link angles."""
    cols = [
        (
            -mpmath.mpf(float(length)) * mpmath.sin(mpmath.mpf(float(a))),
            mpmath.mpf(float(length)) * mpmath.cos(mpmath.mpf(float(a))),
        )
        for length, a in zip(lengths, q)
    ]
    if wrt == "joint":
        cols = [tuple(sum(c[i] for c in cols[k:]) for i in range(2)) for k in range(len(cols))]
    xx = sum(c[0] ** 2 for c in cols)
    yy = sum(c[1] ** 2 for c in cols)
    xy = sum(c[0] * c[1] for c in cols)
    return mpmath.sqrt(max(xx * yy - xy * xy, 0))


@pytest.mark.parametrize("distance", [1e-12, 1e-9, 1e-6, 1e-3])
def test_equal_first_links_keep_their_length_next_to_the_base(distance):
    sol = planarik.PlanarArm([1.0, 1.0]).solve([distance, distance], [0.3, 2.0])
    links = np.linalg.norm(np.diff(sol.joint_points, axis=0), axis=1)
    assert np.abs(links - 1.0).max() <= 2e-12
    assert np.abs(sol.joint_points[-1] - distance).max() <= 2e-12


def test_a_plan_at_the_base_measures_its_own_angles():
    lengths = [1.0, 1.0, 2.0, 5.0, 3.0, 2.0]
    result = planarik.plan_batch(lengths, np.full(6, -6.1525099999999995), [[0.0, 0.0]])
    expected = float(mp_manipulability(lengths, result.link_angles[0, 0]))
    assert result.manipulability[0, 0] == pytest.approx(expected, rel=1e-12)


def test_a_tiny_arm_clamps_a_far_target_along_its_direction():
    result = planarik.solve_batch(
        [1e-308, 1e-308], [0.0, 0.0], [[np.pi, np.pi]], unreachable="clamp"
    )
    assert result.status[0] == planarik.STATUS_CLAMPED
    np.testing.assert_allclose(result.link_angles[0], [np.pi / 4, np.pi / 4], atol=1e-15)


@pytest.mark.parametrize(
    ("lengths", "q", "wrt"),
    [
        ([1e200, 1e200], [0.3, 1.2], "link"),
        ([6.5e83, 5e82, 1.2e79, 4.7e80], [0.1, 0.5, 1.0, 2.0], "joint"),
        ([3e-86, 4e-86, 1.26e-86], [0.1, 0.9, 2.0], "link"),
        ([3e-86, 4e-86, 1.26e-86], [0.1, 0.9, 2.0], "joint"),
    ],
)
def test_manipulability_scales_with_the_arm(lengths, q, wrt):
    expected = float(mp_manipulability(lengths, q, wrt))
    assert planarik.manipulability(lengths, q, wrt=wrt) == pytest.approx(expected, rel=1e-12)


def test_a_stretched_huge_arm_is_singular_not_nan():
    assert planarik.manipulability([1e200, 1e200], [0.0, 0.0]) == 0.0


def test_a_link_at_dbl_max_keeps_the_base_and_the_first_joint():
    points = planarik.forward_kinematics([3e-3, 1.7976931348623157e308], [5.0, 0.0])
    assert (points[0] == 0.0).all()
    # In internal units (reach scaled to about 1) the short link is subnormal, 3e-311, where a
    # double keeps only about 13 digits.
    np.testing.assert_allclose(points[1], [3e-3 * np.cos(5.0), 3e-3 * np.sin(5.0)], rtol=1e-12)
    assert points[2, 0] == pytest.approx(1.7976931348623157e308, rel=1e-15)


def test_an_arm_whose_reach_is_subnormal_solves_exactly():
    lengths = np.array([1e-310, 1e-310])
    result = planarik.solve_batch(lengths, [0.3, 0.2], [[1e-310, 0.0], [0.0, 0.0]])
    assert (result.status == planarik.STATUS_SOLVED).all()
    ends = planarik.forward_kinematics(lengths, result.link_angles)[:, -1]
    # Subnormal lengths hold about 13 digits: 1e-12 x reach is what the contract asks.
    np.testing.assert_allclose(ends, [[1e-310, 0.0], [0.0, 0.0]], rtol=0, atol=1e-12 * 2e-310)


@pytest.mark.parametrize("distance", [1e-158, 1e-160, 1e-161, 1e-200])
def test_equal_first_links_keep_their_length_far_closer_to_the_base(distance):
    sol = planarik.PlanarArm([1.0, 1.0]).solve([distance, distance], [-np.pi, -2.859725556350948])
    links = np.linalg.norm(np.diff(sol.joint_points, axis=0), axis=1)
    assert np.abs(links - 1.0).max() <= 2e-12


def test_a_limit_is_kept_to_the_one_tolerance():
    """``planarik.LIMIT_TOLERANCE`` is the one tolerance of the status: a joint that far past a
    bound counts as within it (1e-170 rad once came back status 3), any further does not."""
    tolerance = planarik.LIMIT_TOLERANCE
    limits = [[0.0, 0.0], [-np.inf, np.inf]]
    for off in (1e-170, 0.5 * tolerance):
        result = planarik.solve_batch([1.0, 1.0], [off, 0.0], [[0.0, 0.0]], limits=limits)
        assert result.status[0] == planarik.STATUS_SOLVED
        assert abs(result.link_angles[0, 0]) <= tolerance
    # Two links, a target off the base: its only two poses are the pose below (theta_1 10
    # tolerances past the fixed 0.3) and its mirror image (theta_1 far away): status 3.
    q = np.array([0.3 + 10 * tolerance, 1.3 + 10 * tolerance])
    target = planarik.forward_kinematics([1.0, 2.0], q)[-1]
    limits = [[0.3, 0.3], [-np.inf, np.inf]]
    result = planarik.solve_batch([1.0, 2.0], q, target[None], limits=limits)
    assert result.status[0] == planarik.STATUS_OUTSIDE_LIMITS


def test_equal_links_and_a_subnormal_target_solve_at_the_base():
    lengths = [0.33975367880894525, 0.33975367880894525]
    seed = [-3.1151358898451025, 0.026456763744690637]
    result = planarik.solve_batch(lengths, seed, [[5e-324, 5e-324]], unreachable="clamp")
    assert result.status[0] == planarik.STATUS_SOLVED
    assert np.isfinite(result.link_angles).all()
    end = planarik.forward_kinematics(lengths, result.link_angles)[0, -1]
    assert np.abs(end).max() <= 1e-12 * sum(lengths)


@pytest.mark.parametrize("distance", [1e-300, 1e-299, 1e-250])
def test_a_tiny_arm_with_its_target_next_to_the_base_keeps_its_links(distance):
    lengths = np.array([2.94442163e-60, 2.94442163e-60])
    sol = planarik.PlanarArm(lengths).solve([distance, distance], [1e-300, 1e-300])
    links = np.linalg.norm(np.diff(sol.joint_points, axis=0), axis=1)
    assert np.abs(links - lengths).max() <= 1e-12 * lengths.sum()


def mp_end_effector(lengths, q):
    """The end effector at 50 digits, from the link angles."""
    x = sum(mpmath.mpf(float(a)) * mpmath.cos(mpmath.mpf(float(t))) for a, t in zip(lengths, q))
    y = sum(mpmath.mpf(float(a)) * mpmath.sin(mpmath.mpf(float(t))) for a, t in zip(lengths, q))
    return x, y


HUGE_ARM = [1.6184066e305, 2.44343055e-2, 2.94442163]  # a hole of radius 1.6184066e305 - 2.97


@pytest.mark.parametrize(
    ("target", "angle"),
    [((1e-300, 1e-300), np.pi / 4), ((-3e-290, 0.0), np.pi), ((0.0, -5e-324), -np.pi / 2)],
)
def test_a_target_next_to_a_huge_arms_base_is_clamped_along_its_direction(target, angle):
    # Found by the Python fuzzer: in internal units (reach about 1) the target underflowed to 0,
    # so the clamp lost its direction and the end effector landed 1.2e305 from the nearest point.
    inner = mpmath.mpf(2 * HUGE_ARM[0]) - sum(mpmath.mpf(a) for a in HUGE_ARM)
    nearest = (inner * mpmath.cos(angle), inner * mpmath.sin(angle))
    batch = planarik.solve_batch(HUGE_ARM, [0.1, 0.2, 0.3], [target], unreachable="clamp")
    plan = planarik.plan_batch(
        HUGE_ARM, [0.1, 0.2, 0.3], [[target, target]], seeding="previous", unreachable="clamp"
    )
    single = planarik.PlanarArm(HUGE_ARM).solve(target, [0.1, 0.2, 0.3], unreachable="clamp")
    for q, status in [
        (batch.link_angles[0], batch.status[0]),
        (plan.link_angles[0, 1], plan.status[0, 1]),
        (single.link_angles, single.status),
    ]:
        assert status == planarik.STATUS_CLAMPED
        x, y = mp_end_effector(HUGE_ARM, q)
        miss = mpmath.hypot(x - nearest[0], y - nearest[1])
        assert miss <= 1e-12 * sum(HUGE_ARM)


def test_a_target_next_to_a_huge_arms_base_is_still_solved_without_a_hole():
    # The same underflow without a hole: the target, moved out along its direction to stay
    # representable, is still within the 1e-12 x reach tolerance, and reached.
    lengths = [1e305, 1e305]
    result = planarik.solve_batch(lengths, [0.1, 0.2], [[1e-300, 1e-300]])
    assert result.status[0] == planarik.STATUS_SOLVED
    x, y = mp_end_effector(lengths, result.link_angles[0])
    assert mpmath.hypot(x - mpmath.mpf(1e-300), y - mpmath.mpf(1e-300)) <= 1e-12 * 2e305


def test_a_seed_angle_of_1e231_rad_under_limits_still_solves_exactly():
    """cargo fuzz `redundancy`: the wrap of a huge seed angle lost every bit, and the optimised
    pose missed its target by 0.3 x reach with status 0."""
    lengths = np.full(4, 7.64214980373806e190)
    inf = np.inf
    limits = [[-inf, inf], [-inf, inf], [-inf, 1.983482895406964], [-inf, inf]]
    seed = [-3.0265752975167667e231, 0.0, 0.0, 0.0]
    result = planarik.solve_batch(lengths, seed, [[0.0, 0.0]], limits=limits)
    assert result.status[0] == planarik.STATUS_SOLVED
    end = planarik.forward_kinematics(lengths, result.link_angles)[0, -1]
    assert np.hypot(*end) <= 1e-12 * lengths.sum()
    theta = planarik.to_joint_angles(result.link_angles)[0]
    assert np.angle(np.exp(1j * theta[2])) <= 1.983482895406964 + planarik.LIMIT_TOLERANCE


# --- fuzz/python_inputs.py's findings (URDF text, retime) -------------------------------------


def _urdf_text() -> str:
    pytest.importorskip("yourdfpy", reason="needs yourdfpy (planarik[urdf])")
    import planarik.urdf  # noqa: F401  (read_urdf and URDFError below)

    return planarik.PlanarArm([1.0, 2.0, 1.5]).to_urdf(_tmp() / "arm.urdf").read_text()


def _tmp():
    import pathlib
    import tempfile

    return pathlib.Path(tempfile.mkdtemp())


def test_urdf_text_after_a_byte_order_mark_is_text_not_a_file_name():
    text = _urdf_text()
    arm = planarik.urdf.read_urdf("\ufeff" + text)
    np.testing.assert_array_equal(arm.lengths, [1.0, 2.0, 1.5])


@pytest.mark.parametrize("name", ["n" * 300, "x" + "\n" * 40 + "y" * 2000])
def test_a_text_taken_for_a_file_name_is_refused_in_one_short_line(name):
    _urdf_text()
    with pytest.raises(planarik.urdf.URDFError) as caught:  # was OSError: File name too long
        planarik.urdf.read_urdf(name)
    message = str(caught.value)
    assert "\n" not in message and len(message) < 200


@pytest.mark.parametrize("xyz", ["1_0 0 0", "\u0661 0 0", "\u00a01 0 0", "infinity 0 0"])
def test_an_origin_number_not_written_as_urdf_numbers_are_is_refused(xyz):
    # Python's float() reads "1_0" as 10 and Arabic-Indic digits as digits; URDF numbers are
    # decimal numbers in ASCII, separated by XML white space.
    text = _urdf_text()
    origin = '<origin xyz="1.0 0.0 0.0" rpy="0.0 0.0 0.0" />\n    <axis'
    assert origin in text
    bad = text.replace(origin, origin.replace("1.0 0.0 0.0", xyz))
    with pytest.raises(planarik.urdf.URDFError, match="is not 3 finite numbers"):
        planarik.urdf.read_urdf(bad)


LINE = np.array([[0.0, 0.0], [1.0, 0.0]])


def test_a_dt_far_below_the_duration_is_refused_naming_dt():
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    with pytest.raises(planarik.InvalidInputError, match="dt: ") as caught:  # was OverflowError
        planarik.retime(LINE, max_velocity=1.0, max_acceleration=1.0, dt=5e-324)
    assert caught.value.arg == "dt"


def test_per_joint_limits_far_apart_are_refused_naming_the_argument():
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    # Was a RuntimeWarning (overflow in ldexp): no one time unit holds limits 2^474 apart.
    q = np.array([[0.6331660081824477, 2.823738875270192], [0.5491660081824478, 2.399738875270192]])
    vmax, amax = np.array([3.32659553e-91, 7.39605275e51]), np.array([1.0, 2.0])
    with pytest.raises(planarik.InvalidInputError, match="more than 2\\^200 apart") as caught:
        planarik.retime(q, max_velocity=vmax, max_acceleration=amax)
    assert (caught.value.arg, caught.value.index) == ("max_velocity", (1,))


def test_poses_closer_than_the_time_law_resolves_are_refused_naming_the_point():
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    # Poses 2.3e-13 apart, then a turn: toppra's law came back at rest inside the motion, and
    # its duration as a division by zero (a RuntimeWarning).
    q = np.array(
        [[-1.9275084646467497], [-1.9275084646465201], [-1.9275084646462906], [-1.927508464646061]]
        + [[-1.5475084646460608], [-1.4245084646460608], [-1.424508464646047], [-1.572508464646047]]
    )
    with pytest.raises(planarik.InvalidInputError, match="points 0 and 1 are") as caught:
        planarik.retime(q, max_velocity=1.7976931348623157e308, max_acceleration=[1.0])
    assert (caught.value.arg, caught.value.index) == ("link_angles", (1,))


def test_a_motion_of_1e_13_rad_is_timed_and_toppra_logs_nothing(capfd, caplog):
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    # toppra found no law for it ("not controllable", its tolerances are absolute) and logged
    # warnings, which logging prints to the console when the program configured no handler
    # (pytest has: so its records are what is checked). Oracle: rest to rest under an
    # acceleration limit a alone takes 2 sqrt(d / a).
    q = np.array([[-1.8736992656760636], [-1.8736992656759637]])
    vmax, amax = 8.491804750363178e147, 4.7315e-274
    with caplog.at_level("DEBUG"):
        trajectory = planarik.retime(q, max_velocity=[vmax], max_acceleration=[amax])
    assert [r for r in caplog.records if r.levelno >= 30] == []
    assert capfd.readouterr() == ("", "")
    distance = abs(q[1, 0] - q[0, 0])
    assert trajectory.duration == pytest.approx(2 * np.sqrt(distance / amax), rel=1e-5)
    assert (np.abs(trajectory.joint_accelerations) <= amax).all()


@pytest.mark.parametrize("exponent", [17, 20, 30, 40])
def test_a_short_straight_motion_takes_the_textbook_time(exponent):
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    # toppra found no law from s'' = 2^17 on (a 2^-17 rad line at 1 rad/s^2), and none for a
    # path derivative of 2^-30 rad. Oracle: rest to rest under the acceleration limit alone
    # (the velocity limit is never reached) takes 2 sqrt(d / a).
    distance = 2.0**-exponent
    q = np.array([[0.3, -0.2], [0.3 + distance, -0.2]])
    trajectory = planarik.retime(q, max_velocity=1.0, max_acceleration=1.0)
    assert trajectory.duration == pytest.approx(2 * np.sqrt(distance), rel=1e-6)


def test_a_malformed_urdf_file_is_refused_in_one_line(tmp_path):
    # libxml2's reason for a NUL byte ends in a newline: the message must stay one line.
    text = _urdf_text()
    path = tmp_path / "nul.urdf"
    path.write_bytes(text.encode().replace(b"<robot", b"<\x00robot", 1))
    with pytest.raises(planarik.urdf.URDFError, match="is not well-formed XML") as caught:
        planarik.urdf.read_urdf(path)
    assert "\n" not in str(caught.value)


@pytest.mark.xfail(
    strict=True,
    raises=planarik.PlanarikError,
    reason="known limit: toppra finds no time law when a joint that barely moves has a binding "
    "per-joint acceleration limit (fuzz/python_inputs.py)",
)
def test_a_joint_that_barely_moves_under_a_binding_limit_is_timed():
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    # Joint 4 moves 1e-3 rad, then stays; its acceleration limit 2^-10 makes it the slowest:
    # rest to rest it needs 2 sqrt(1e-3 / 2^-10) = 2.02 s (the others 1.71 s at 1 rad/s^2).
    q = np.array(
        [
            [-3.13898199009466, -1.0611357506030246, 0.1671924194313952, 0.1671924194313952],
            [-3.50598199009466, -1.4281357506030246, -0.3328075805686048, -0.3318075805686048],
            [-3.87298199009466, -1.7951357506030245, -0.6998075805686048, -0.6988075805686048],
        ]
    )
    amax = np.array([1.0, 1.0, 1.0, 2.0**-10])
    trajectory = planarik.retime(q, max_velocity=1.0, max_acceleration=amax)
    assert trajectory.duration >= 2 * np.sqrt(1e-3 / 2.0**-10) * (1 - 1e-9)
    assert (np.abs(trajectory.joint_accelerations) <= amax).all()
