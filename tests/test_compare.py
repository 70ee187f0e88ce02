"""Seeding comparison: metrics on hand-checkable arms, closed-path drift, the markdown table."""

import dataclasses
import math
import re

import numpy as np
import pytest

import planarik
from planarik import paths
from planarik.compare import compare, is_closed, repeat_loop, wrap_angle

PAPER_LENGTHS = [4.0, 3.5, 3.0, 2.5, 2.0]
PAPER_Q0 = np.radians([150, 90, 80, 60, 40])
#: A value printed to 4 decimals is within half a unit of the 4th decimal of the true one; the
#: NumPy reference it is checked against agrees with the core to 1e-9 (tests/test_parity.py).
PRINTED = 5e-5 + 1e-9


@pytest.fixture(scope="module")
def paper_arm():
    return planarik.PlanarArm(PAPER_LENGTHS)


@pytest.fixture(scope="module")
def paper_line(paper_arm):
    start = paper_arm.end_effector(PAPER_Q0)
    return compare(paper_arm, PAPER_Q0, paths.slope_line(start, -1.0, 3.0))


@pytest.fixture(scope="module")
def paper_circle(paper_arm):
    start = paper_arm.end_effector(PAPER_Q0)
    circle = paths.circle(start - (0.0, 2.0), 2.0, 36, start_angle=math.pi / 2)
    return compare(paper_arm, PAPER_Q0, circle, loops=3)


# --- a two-link arm: everything by hand -----------------------------------------------------------
# With l = (1, 1) and targets on the circle |p| = 1.5 the configuration only rotates rigidly with
# the target's polar angle phi: theta_1 = phi + c, theta_2 = 2 acos(0.75) (fixed), and both
# manipulability measures equal l_1 l_2 |sin theta_2|.

TWO_LINK_ELBOW = 2 * math.acos(0.75)


def _two_link_start():
    return np.array([-TWO_LINK_ELBOW / 2, TWO_LINK_ELBOW / 2])  # end effector at (1.5, 0)


def test_two_link_arc_joint_steps_and_length_are_the_rotation():
    arc = paths.arc((0, 0), 1.5, 0.0, 0.5, 5)  # phi in steps of 0.1 rad
    result = compare([1.0, 1.0], _two_link_start(), arc)
    for row in result.summary.values():
        assert row.max_joint_step == pytest.approx(0.1, abs=1e-12)
        assert row.joint_path_length == pytest.approx(0.5, abs=1e-12)
        assert row.max_end_effector_error < 1e-12
        assert row.solved == 6 and row.clamped == 0 and row.unreachable == 0


def test_two_link_manipulability_is_sin_of_the_elbow_in_both_parametrisations():
    arc = paths.arc((0, 0), 1.5, 0.0, 1.0, 4)
    row = compare([1.0, 1.0], _two_link_start(), arc).summary["initial"]
    expected = math.sin(TWO_LINK_ELBOW)
    for wrt in ("link", "joint"):
        for stat in ("mean", "min", "end"):
            assert getattr(row, f"manipulability_{wrt}_{stat}") == pytest.approx(expected, 1e-12)


def test_a_full_turn_wraps_so_previous_seeding_has_no_drift_on_a_rigid_rotation():
    # Link angles grow by 2 pi per loop; wrapped to (-pi, pi] that is no drift at all.
    circle = paths.circle((0, 0), 1.5, 40)
    row = compare([1.0, 1.0], _two_link_start(), circle, loops=2).summary["previous"]
    assert row.drift == pytest.approx(0.0, abs=1e-9)
    assert row.max_joint_step == pytest.approx(2 * math.pi / 40, abs=1e-9)


def test_a_path_that_stands_still_moves_no_joint():
    arm = planarik.PlanarArm(PAPER_LENGTHS)
    still = paths.segment(arm.end_effector(PAPER_Q0), arm.end_effector(PAPER_Q0), 4)
    for row in compare(arm, PAPER_Q0, still).summary.values():
        assert row.max_joint_step == pytest.approx(0.0, abs=1e-12)
        assert row.joint_path_length == pytest.approx(0.0, abs=1e-12)


# --- the paper's arm ----------------------------------------------------------------------------


def test_paper_line_is_open_and_fully_solved(paper_line):
    assert not paper_line.closed
    assert list(paper_line.plans) == ["initial", "previous"]
    for s, row in paper_line.summary.items():
        assert row.seeding == s and row.points == 11 and row.solved == 11
        assert row.drift is None and row.drift_per_loop == ()
        assert row.max_end_effector_error < 1e-12 * 15.0
    assert paper_line.loop_plans == {}


def test_paper_line_metrics_match_a_direct_computation(paper_line):
    for s, plan in paper_line.plans.items():
        row = paper_line.summary[s]
        theta = np.unwrap(plan.joint_angles, axis=0)
        step = np.diff(theta, axis=0)
        assert row.max_joint_step == pytest.approx(np.abs(step).max(), rel=1e-12)
        assert row.joint_path_length == pytest.approx(np.linalg.norm(step, axis=1).sum(), 1e-12)
        m = plan.manipulability
        assert row.manipulability_link_mean == pytest.approx(m.mean(), rel=1e-12)
        assert row.manipulability_link_min == pytest.approx(m.min(), rel=1e-12)
        assert row.manipulability_link_end == pytest.approx(m[-1], rel=1e-12)
        mj = planarik.manipulability(plan.lengths, plan.link_angles, wrt="joint")
        assert row.manipulability_joint_mean == pytest.approx(mj.mean(), rel=1e-12)


def test_paper_line_initial_seeding_keeps_higher_manipulability(paper_line):
    # The paper's claim (Fig. 16): the proposed seeding ends with the larger manipulability.
    init, prev = paper_line.summary["initial"], paper_line.summary["previous"]
    assert init.manipulability_link_min == pytest.approx(22.5004, abs=1e-4)  # at q0
    assert init.manipulability_link_end > prev.manipulability_link_end


def test_initial_seeding_returns_exactly_on_a_circle(paper_circle):
    assert paper_circle.closed
    row = paper_circle.summary["initial"]
    assert row.drift == 0.0
    assert row.drift_per_loop == (0.0, 0.0, 0.0)


def test_previous_seeding_drifts_on_the_papers_arm_tracing_a_circle(paper_circle):
    row = paper_circle.summary["previous"]
    assert row.drift > 1e-3
    assert len(row.drift_per_loop) == 3 and row.drift == row.drift_per_loop[-1]


def test_loop_plans_hold_the_repeated_path(paper_circle):
    m = len(paper_circle.path)
    for s, plan in paper_circle.loop_plans.items():
        assert plan.seeding == s
        assert plan.link_angles.shape == (1 + 3 * (m - 1), 5)
        # The first loop of the repeated plan is the plan of the path itself.
        np.testing.assert_array_equal(
            plan.link_angles[: m - 1], paper_circle.plans[s].link_angles[:-1]
        )


class _PerturbLoops:
    """An arm whose plans of a repeated path move the last configuration by 0.25 rad."""

    def __init__(self, arm):
        self._arm = arm
        self.lengths, self.reach = arm.lengths, arm.reach

    def plan(self, q0, path, **kwargs):
        plan = self._arm.plan(q0, path, **kwargs)
        if len(path) <= 40:
            return plan
        q = plan.link_angles.copy()
        q[-1, 0] += 0.25
        return dataclasses.replace(plan, link_angles=q)


def test_drift_is_measured_from_the_loop_plan_not_assumed(paper_arm):
    circle = paths.circle(paper_arm.end_effector(PAPER_Q0) - (0, 2), 2.0, 36, math.pi / 2)
    row = compare(_PerturbLoops(paper_arm), PAPER_Q0, circle, ["initial"], loops=2)
    # theta_1 = q_1 moves by 0.25 and theta_2 = q_2 - q_1 by -0.25.
    assert row.summary["initial"].drift == pytest.approx(0.25, abs=1e-12)
    assert row.summary["initial"].drift_per_loop[0] == 0.0


def test_a_path_closed_to_rounding_counts_as_closed_and_initial_still_returns_exactly(paper_arm):
    circle = paths.circle(paper_arm.end_effector(PAPER_Q0) - (0, 2), 2.0, 12, math.pi / 2)
    circle[-1] += 1e-14
    result = compare(paper_arm, PAPER_Q0, circle, ["initial"], loops=2)
    assert result.closed and result.summary["initial"].drift == 0.0


def test_unreachable_points_are_counted_and_left_out_of_the_statistics(paper_arm):
    far = paths.segment(paper_arm.end_effector(PAPER_Q0), (20.0, 0.0), 10)
    result = compare(paper_arm, PAPER_Q0, far)
    for row in result.summary.values():
        assert row.unreachable > 0 and row.solved + row.unreachable == 11
        assert math.isnan(row.manipulability_link_end)
        assert math.isfinite(row.manipulability_link_mean) and math.isfinite(row.max_joint_step)
        assert row.max_end_effector_error < 1e-12 * 15.0
    assert "| nan |" in result.to_markdown()


def test_clamped_points_are_counted(paper_arm):
    far = paths.segment(paper_arm.end_effector(PAPER_Q0), (20.0, 0.0), 10)
    row = compare(paper_arm, PAPER_Q0, far, ["initial"], unreachable="clamp").summary["initial"]
    assert row.clamped > 0 and row.unreachable == 0 and row.solved + row.clamped == 11
    assert math.isfinite(row.manipulability_link_end)


# --- helpers ------------------------------------------------------------------------------------


def test_is_closed_uses_a_tolerance_relative_to_the_reach():
    circle = paths.circle((1, 1), 1.0, 8)
    assert is_closed(circle, 10.0)
    nearly = circle.copy()
    nearly[-1, 0] += 5e-12
    assert is_closed(nearly, 10.0) and not is_closed(nearly, 1.0)
    assert not is_closed(paths.segment((0, 0), (1, 0), 3), 10.0)
    assert not is_closed(np.zeros((1, 2)), 10.0)


def test_repeat_loop_shape_and_exact_loop_ends():
    circle = paths.circle((0, 0), 1.0, 6)
    circle[-1] += 1e-15
    rep = repeat_loop(circle, 3)
    assert rep.shape == (1 + 3 * 6, 2)
    for k in range(4):
        assert rep[6 * k].tobytes() == circle[0].tobytes()
    np.testing.assert_array_equal(rep[7:12], circle[1:6])


def test_wrap_angle_maps_to_minus_pi_exclusive_pi_inclusive():
    x = np.array([0.0, math.pi, -math.pi, 3 * math.pi, 0.1 + 2 * math.pi, -0.1 - 4 * math.pi])
    np.testing.assert_allclose(
        wrap_angle(x), [0.0, math.pi, math.pi, math.pi, 0.1, -0.1], atol=1e-12
    )
    assert wrap_angle(0.0) == 0.0


# --- the table ----------------------------------------------------------------------------------


def test_markdown_table_is_well_formed(paper_line, paper_line_manipulability):
    lines = paper_line.to_markdown().splitlines()
    assert lines[0] == "| metric | initial | previous |"
    assert lines[1] == "|---|---:|---:|"
    assert len(lines) == 2 + 11
    assert all(line.count("|") == 4 for line in lines)
    assert "n/a (open path)" in lines[-1]
    # Mean link manipulability of the paper's line, initial seeding, against the NumPy reference.
    assert lines[2 + 1].startswith("| manipulability mean (link) |")
    printed = lines[2 + 1].split("|")[2].strip()
    assert re.fullmatch(r"\d+\.\d{4}", printed), lines[2 + 1]
    assert abs(float(printed) - paper_line_manipulability.mean()) <= PRINTED


def test_markdown_table_of_a_closed_path_shows_the_drift(paper_circle):
    last = paper_circle.to_markdown().splitlines()[-1]
    assert last.startswith("| joint drift after 3 loops (rad) | 0 | ")
    assert float(last.split("|")[3]) == pytest.approx(
        paper_circle.summary["previous"].drift, abs=1e-4
    )


def test_one_seeding_gives_one_column(paper_arm):
    start = paper_arm.end_effector(PAPER_Q0)
    result = compare(paper_arm, PAPER_Q0, paths.segment(start, (1, 9), 4), seedings="previous")
    assert list(result.summary) == ["previous"]
    assert result.to_markdown().splitlines()[0] == "| metric | previous |"


# --- bad arguments ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"seedings": ("initial", "next")}, "seedings"),
        ({"seedings": ()}, "seedings"),
        ({"seedings": ("initial", "initial")}, "seedings"),
        ({"loops": 0}, "loops"),
        ({"loops": 1.5}, "loops"),
        ({"loops": True}, "loops"),
    ],
)
def test_bad_arguments_raise_invalid_input_naming_them(paper_arm, kwargs, named):
    start = paper_arm.end_effector(PAPER_Q0)
    with pytest.raises(planarik.InvalidInputError, match=named):
        compare(paper_arm, PAPER_Q0, paths.segment(start, (1, 9), 4), **kwargs)


def test_bad_path_is_rejected_by_the_planner():
    with pytest.raises(planarik.InvalidInputError):
        compare(PAPER_LENGTHS, PAPER_Q0, np.full((4, 2), np.nan))
