"""The paper's 5-link example (docs/paper.md) against its published Tables 1-6.

The bounds come from the published data, not from planarik's output. The tables are printed to
4 decimals, so an exact value and its printed one differ by at most half a unit of the 4th
decimal, ``PRINTED = 5e-5``. Links 3-5 of Tables 1-2 keep their lengths to the printing, and
with "initial" seeding every point is solved from the same ``q0``: exact geometry must reproduce
joints 3-5, the end effector and the angles q_3..q_5 of Tables 1-3 to ``PRINTED``.

The published joint 2 does not: it misses link 1's length by up to 0.0008 and link 2's by up to
0.0063. Closing links 1-2 exactly onto the published joint 3 (the intersection of circle(0, l_1)
and circle(joint 3, l_2) nearer the published joint 2) moves the published joint 2 by up to
6.31e-3, q_1 and q_2 by up to 2.07e-3 rad and the manipulability by up to 1.13e-2; with joint 3
anywhere within its own printing (the corners of its rounding square), by up to 6.36e-3,
2.09e-3 rad and 1.14e-2. Rounded up to the next thousandth these are the bounds
``JOINT_2 = 0.007``, ``ANGLES = 0.003`` and ``MANIPULABILITY = 0.012``
(``test_the_bounds_follow_from_the_published_data`` computes them from the tables alone).

Tables 4-6 (the baseline) solve every row from the previous row's solution, so an error
carries forward. The same exact closure moves the published joint 2 of Tables 4-5 by up to
0.0162 (0.0165 over the printing of joint 3), more than q_1 and q_2 (5.1e-3 rad; 5.2e-3) or
the manipulability (1.49e-2; 1.51e-2). One bound serves every column of Tables 4-6:
``BASELINE = 0.017``, the largest rounded up to the next thousandth.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import planarik
from planarik import paper

REACH = 15.0
EXACT = 1e-12 * REACH
PRINTED = 5e-5  # half a unit in the 4th printed decimal
JOINT_2 = 0.007  # Tables 1-2, joint 2
ANGLES = 0.003  # Table 3, q_1 and q_2 (rad)
MANIPULABILITY = 0.012  # Table 3
BASELINE = 0.017  # Tables 4-6, every column


def published(tables: dict, key: str) -> dict:
    table = tables[key]
    return {
        "points": np.stack([np.array(table["x"]), np.array(table["y"])], axis=-1),
        "q": np.array(table["q_rad"]),
        "m": np.array(table["manipulability"]),
    }


@pytest.fixture(scope="module")
def path(arm: planarik.PlanarArm, q0: np.ndarray) -> np.ndarray:
    return planarik.paths.slope_line(arm.end_effector(q0), -1.0, 3.0, steps=10)


@pytest.fixture(scope="module", params=["initial", "previous"])
def plan(request, arm: planarik.PlanarArm, q0: np.ndarray, path: np.ndarray) -> planarik.Plan:
    return arm.plan(q0, path, seeding=request.param)


def test_the_path_has_eleven_points_from_the_initial_end_effector(arm, q0, path):
    assert path.shape == (11, 2)
    np.testing.assert_array_equal(path[0], arm.end_effector(q0))
    assert path[-1, 0] == 3.0


def test_the_published_initial_point_line_and_target(tables, arm, q0, path):
    start = arm.end_effector(q0)
    np.testing.assert_allclose(start, tables["published_initial_point"], rtol=0, atol=PRINTED)
    a = start[1] + start[0]  # y = a + b x with b = -1
    assert abs(a - tables["published_a"]) <= PRINTED
    assert abs(a - 11.7440) <= PRINTED
    assert abs(path[-1, 1] - tables["published_target_y"]) <= PRINTED
    assert abs(path[-1, 1] - 8.7440) <= PRINTED


def test_the_initial_manipulability_is_22_5004(arm, q0):
    assert abs(float(planarik.manipulability(arm.lengths, q0)) - 22.5004) <= PRINTED


def test_every_point_is_solved_exactly(plan, lengths, path):
    assert plan.status.tolist() == [0] * 11
    np.testing.assert_allclose(plan.end_effector, path, rtol=0, atol=EXACT)
    links = np.linalg.norm(np.diff(plan.joint_points, axis=1), axis=-1)
    np.testing.assert_allclose(links, np.broadcast_to(lengths, links.shape), rtol=0, atol=EXACT)


def test_the_plan_starts_at_the_initial_configuration(plan, q0):
    np.testing.assert_allclose(plan.link_angles[0], q0, rtol=0, atol=EXACT)


def test_tables_1_to_3_all_joints_but_joint_2_to_the_printed_decimals(arm, q0, path, tables):
    plan = arm.plan(q0, path, seeding="initial")
    table = published(tables, "initial_seeding")
    error = np.abs(plan.joint_points - table["points"])
    assert error[:, 0].max() == 0.0  # the base
    assert error[:, 2:].max() <= PRINTED
    np.testing.assert_allclose(plan.link_angles[:, 2:], table["q"][:, 2:], rtol=0, atol=PRINTED)


def test_tables_1_to_3_joint_2_angles_and_manipulability_to_the_published_error(
    arm, q0, path, tables
):
    plan = arm.plan(q0, path, seeding="initial")
    table = published(tables, "initial_seeding")
    np.testing.assert_allclose(plan.joint_points[:, 1], table["points"][:, 1], rtol=0, atol=JOINT_2)
    np.testing.assert_allclose(plan.link_angles[:, :2], table["q"][:, :2], rtol=0, atol=ANGLES)
    np.testing.assert_allclose(plan.manipulability, table["m"], rtol=0, atol=MANIPULABILITY)


def test_tables_4_to_6_agree_to_the_carried_forward_error(arm, q0, path, tables):
    plan = arm.plan(q0, path, seeding="previous")
    table = published(tables, "previous_seeding")
    np.testing.assert_allclose(plan.joint_points, table["points"], rtol=0, atol=BASELINE)
    np.testing.assert_allclose(plan.link_angles, table["q"], rtol=0, atol=BASELINE)
    np.testing.assert_allclose(plan.manipulability, table["m"], rtol=0, atol=BASELINE)


def test_the_two_seedings_differ_after_the_first_step(arm, q0, path):
    initial = arm.plan(q0, path, seeding="initial")
    previous = arm.plan(q0, path, seeding="previous")
    # point 0 is solved from q0 by both; point 1 from q0 and from point 0's solution of q0
    np.testing.assert_array_equal(initial.link_angles[0], previous.link_angles[0])
    np.testing.assert_allclose(initial.link_angles[1], previous.link_angles[1], rtol=0, atol=1e-12)
    assert np.abs(initial.link_angles[-1] - previous.link_angles[-1]).max() > 0.1


def test_the_published_joint_2_misses_its_link_lengths(tables, lengths):
    """Documents the data: the tables' own joint 2 is off its circles by more than 1e-3."""
    points = published(tables, "initial_seeding")["points"]
    links = np.linalg.norm(np.diff(points, axis=1), axis=-1)
    error = np.abs(links - lengths)
    # links 1 and 2 end / start at joint 2; the worst is about 0.0063
    assert error[:, :2].max() > 1e-3
    assert error[:, :2].max() < JOINT_2
    # links 3..5 are consistent up to the printing (two rounded points, each 5e-5 per axis)
    assert error[:, 2:].max() < 4 * PRINTED


def _exact_closure(lengths, joint_3, near):
    """Joint 2 of links 1-2 closed exactly onto ``joint_3``: circle(0, l_1) meets
    circle(joint_3, l_2) at the point nearer ``near``; stretched toward ``joint_3`` if the
    circles miss because ``joint_3`` is beyond ``l_1 + l_2``."""
    l1, l2 = lengths[0], lengths[1]
    d = math.hypot(*joint_3)
    axis = joint_3 / d
    if d >= l1 + l2:
        return l1 * axis
    along = (d * d + l1 * l1 - l2 * l2) / (2 * d)
    chord = math.sqrt(l1 * l1 - along * along)
    left = np.array([-axis[1], axis[0]])
    points = [along * axis + chord * left, along * axis - chord * left]
    return min(points, key=lambda p: math.hypot(*(p - near)))


def _yoshikawa(lengths, q):
    """sqrt(det(J J^T)) with link-angle columns l_i (-sin q_i, cos q_i), by numpy's det."""
    jacobian = np.stack([-lengths * np.sin(q), lengths * np.cos(q)])
    return math.sqrt(np.linalg.det(jacobian @ jacobian.T))


def published_inconsistency(tables: dict, key: str, lengths, shift=(0.0, 0.0)) -> dict:
    """How far exact geometry must move each published row, from the published data alone:
    the largest |published - exact| of joint 2 (either axis), of q_1 and q_2, and of the
    manipulability, when links 1-2 are closed exactly onto the published joint 3 (moved by
    ``shift``, to see what the printing of joint 3 changes)."""
    table = published(tables, key)
    joint_2, angles, manipulability = [], [], []
    for points, q, m in zip(table["points"], table["q"], table["m"]):
        joint_3 = points[2] + np.asarray(shift)
        exact = _exact_closure(lengths, joint_3, points[1])
        corrected = q.copy()
        corrected[0] = math.atan2(exact[1], exact[0])
        corrected[1] = math.atan2(*(joint_3 - exact)[::-1])
        joint_2.append(np.abs(points[1] - exact).max())
        angles.append(np.abs(q[:2] - corrected[:2]).max())
        manipulability.append(abs(m - _yoshikawa(lengths, corrected)))
    return {"joint 2": max(joint_2), "angles": max(angles), "m": max(manipulability)}


def _next_thousandth(value: float) -> float:
    return math.ceil(value * 1000) / 1000


#: The published joint 3 as printed, and moved to each corner of its rounding square.
SHIFTS = [(0.0, 0.0)] + [(sx, sy) for sx in (-PRINTED, PRINTED) for sy in (-PRINTED, PRINTED)]


def worst_inconsistency(tables: dict, key: str, lengths) -> dict:
    """:func:`published_inconsistency`, the largest over where the printed joint 3 may truly be."""
    rows = [published_inconsistency(tables, key, lengths, shift) for shift in SHIFTS]
    return {name: max(row[name] for row in rows) for name in rows[0]}


@pytest.mark.parametrize("joint_3", ["as printed", "worst within its printing"])
def test_the_bounds_follow_from_the_published_data(tables, lengths, joint_3):
    # As printed: 6.31e-3, 2.07e-3 rad, 1.13e-2 (Tables 1-3) and 1.62e-2 (Tables 4-6); over the
    # rounding of joint 3: 6.36e-3, 2.09e-3 rad, 1.14e-2 and 1.65e-2. Same thousandths.
    if joint_3 == "as printed":
        initial = published_inconsistency(tables, "initial_seeding", lengths)
        previous = published_inconsistency(tables, "previous_seeding", lengths)
    else:
        initial = worst_inconsistency(tables, "initial_seeding", lengths)
        previous = worst_inconsistency(tables, "previous_seeding", lengths)
    assert _next_thousandth(initial["joint 2"]) == JOINT_2
    assert _next_thousandth(initial["angles"]) == ANGLES
    assert _next_thousandth(initial["m"]) == MANIPULABILITY
    assert max(previous.values()) == previous["joint 2"]  # angles ~5e-3 rad, m ~1.5e-2
    assert _next_thousandth(previous["joint 2"]) == BASELINE


def test_planarik_paper_uses_the_same_bounds():
    assert paper.TOLERANCES["initial"] == {
        "joint": PRINTED,
        "joint 2": JOINT_2,
        "angle": ANGLES,
        "manipulability": MANIPULABILITY,
    }
    assert set(paper.TOLERANCES["previous"].values()) == {BASELINE}
