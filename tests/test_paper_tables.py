"""The paper's 5-link example (DESIGN.md section 7) against its published Tables 1-6.

Exact geometry reproduces the printed 4 decimals of every joint column of Tables 1-3 except
joint 2; the published joint 2 misses its link lengths by up to 0.0063, so joint 2, the first two
link angles and the manipulability agree only to about 0.007, 0.003 rad and 0.012. Tables 4-6
(previous-point seeding) agree to about 0.017, the published error carrying forward.

Measured with the current core (the tolerances below are these, rounded up):
initial: joints 3..5 and the end effector within 4.96e-5, joint 2 6.31e-3, q_1 and q_2 2.07e-3,
q_3..q_5 4.51e-5, manipulability 1.14e-2; previous: 1.63e-2 on joints, 5.15e-3 on angles,
1.49e-2 on manipulability.
"""

from __future__ import annotations

import numpy as np
import pytest

import planarik

REACH = 15.0
EXACT = 1e-12 * REACH
PRINTED = 5e-5  # half a unit in the 4th printed decimal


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
    np.testing.assert_allclose(plan.joint_points[:, 1], table["points"][:, 1], rtol=0, atol=0.007)
    np.testing.assert_allclose(plan.link_angles[:, :2], table["q"][:, :2], rtol=0, atol=0.003)
    np.testing.assert_allclose(plan.manipulability, table["m"], rtol=0, atol=0.012)


def test_tables_4_to_6_agree_to_the_carried_forward_error(arm, q0, path, tables):
    plan = arm.plan(q0, path, seeding="previous")
    table = published(tables, "previous_seeding")
    np.testing.assert_allclose(plan.joint_points, table["points"], rtol=0, atol=0.017)
    np.testing.assert_allclose(plan.link_angles, table["q"], rtol=0, atol=0.017)
    np.testing.assert_allclose(plan.manipulability, table["m"], rtol=0, atol=0.017)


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
    assert error[:, :2].max() < 0.007
    # links 3..5 are consistent up to the printing (two rounded points, each 5e-5 per axis)
    assert error[:, 2:].max() < 4 * PRINTED
