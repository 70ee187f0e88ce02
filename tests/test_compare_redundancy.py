"""``planarik.compare.compare`` with optimised seedings: objectives, joint limits, status 3.

Expected values come from closed forms (the link-angle manipulability's maximum sum(l^2)/2 =
23.75 for the paper's arm) and from independent NumPy checks of the end effector, the joint
angles and the limits, never from the comparison's own numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import planarik
from planarik import Objective, paths
from planarik.compare import compare, limit_violation, seeding_label

PAPER_LENGTHS = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
PAPER_Q0 = np.radians([150, 90, 80, 60, 40])
PAPER_MAX = 0.5 * float(np.sum(PAPER_LENGTHS**2))  # 23.75
REACH = float(PAPER_LENGTHS.sum())


def limits_deg(*pairs):
    return np.radians(np.array(pairs, dtype=float))


#: Joint 1 free, +-45 deg on joints 2-5: the paper's plain plans break these.
TIGHT = limits_deg((-np.inf, np.inf), *[(-45, 45)] * 4)
#: +-5 deg on joints 2-5: no pose reaches the paper's line (it needs the arm bent further).
IMPOSSIBLE = limits_deg((-np.inf, np.inf), *[(-5, 5)] * 4)
#: Joint 1 on an arc across 180 deg (120..220 deg, the paper's theta_1 is 150 to 134 deg),
#: joint 2 below -40 only, joints 3-5 within +-60.
ARC = limits_deg((120, 220), (-np.inf, -40), *[(-60, 60)] * 3)


def numpy_end_effector(lengths, q):
    q = np.asarray(q)
    return np.stack(
        [(lengths * np.cos(q)).sum(axis=-1), (lengths * np.sin(q)).sum(axis=-1)], axis=-1
    )


def numpy_joint_angles(q):
    q = np.asarray(q)
    return np.concatenate([q[..., :1], np.diff(q, axis=-1)], axis=-1)


def wrapped(x):
    return np.angle(np.exp(1j * np.asarray(x)))


def numpy_violation(q, limits):
    """Largest distance of a joint angle from its limits, along the circle: two finite bounds
    are the arc from lower counter-clockwise to upper, one infinite bound the arc from the other
    to +-pi (what the wrapped angle can meet); free joints (both infinite) count 0."""
    theta = numpy_joint_angles(q)
    lo, hi = limits[:, 0], limits[:, 1]
    out = np.zeros(theta.shape)
    for k in range(theta.shape[-1]):
        t = theta[..., k]
        if np.isfinite(lo[k]) and np.isfinite(hi[k]):
            inside = np.mod(t - lo[k], 2 * np.pi) <= hi[k] - lo[k]
            nearest = np.minimum(np.abs(wrapped(t - lo[k])), np.abs(wrapped(t - hi[k])))
            out[..., k] = np.where(inside, 0.0, nearest)
        elif np.isfinite(lo[k]) or np.isfinite(hi[k]):
            a, b = (lo[k], np.pi) if np.isfinite(lo[k]) else (-np.pi, hi[k])
            inside = np.mod(t - a, 2 * np.pi) <= b - a
            nearest = np.minimum(np.abs(wrapped(t - a)), np.abs(wrapped(t - b)))
            out[..., k] = np.where(inside, 0.0, nearest)
    return out.max(axis=-1)


@pytest.fixture(scope="module")
def arm():
    return planarik.PlanarArm(PAPER_LENGTHS)


@pytest.fixture(scope="module")
def line(arm):
    return paths.slope_line(arm.end_effector(PAPER_Q0), -1.0, 3.0)


@pytest.fixture(scope="module")
def optimised_line(arm, line):
    return compare(arm, PAPER_Q0, line, objective=Objective())


@pytest.fixture(scope="module")
def limited_line(arm, line):
    return compare(arm, PAPER_Q0, line, objective=Objective(), limits=TIGHT)


@pytest.fixture(scope="module")
def circle(arm):
    start = arm.end_effector(PAPER_Q0)
    return paths.circle(start - (0.0, 2.0), 2.0, 36, start_angle=math.pi / 2)


# --- names ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "names"),
    [
        ({}, ("initial", "previous")),
        ({"objective": Objective()}, ("initial", "previous", "initial+link", "previous+link")),
        (
            {"objective": Objective("joint")},
            ("initial", "previous", "initial+joint", "previous+joint"),
        ),
        (
            {"objective": Objective("link", rest_weight=0.1, rest=PAPER_Q0)},
            ("initial", "previous", "initial+objective", "previous+objective"),
        ),
        ({"limits": TIGHT}, ("initial", "previous", "initial+limits", "previous+limits")),
    ],
)
def test_default_seedings_add_each_seeding_optimised(arm, kwargs, names):
    path = paths.segment(arm.end_effector(PAPER_Q0), (1.0, 9.0), 3)
    result = compare(arm, PAPER_Q0, path, **kwargs)
    assert tuple(result.plans) == names
    assert tuple(result.summary) == names
    assert [s.seeding for s in result.summary.values()] == list(names)


def test_seeding_label_names_the_objective():
    assert seeding_label("initial") == "initial"
    assert seeding_label("previous", Objective("joint")) == "previous+joint"
    assert seeding_label("initial", None, limits=True) == "initial+limits"
    assert seeding_label("initial", Objective(None, rest=PAPER_Q0, rest_weight=1.0)) == (
        "initial+objective"
    )
    with pytest.raises(planarik.InvalidInputError, match="seeding"):
        seeding_label("next")


# --- the paper's line, optimised ----------------------------------------------------------------


def test_link_objective_reaches_the_closed_form_maximum_at_the_target(optimised_line):
    for name in ("initial+link", "previous+link"):
        row = optimised_line.summary[name]
        assert row.manipulability_link_end == pytest.approx(PAPER_MAX, rel=1e-9)
        assert row.manipulability_link_mean <= PAPER_MAX * (1 + 1e-12)
        assert row.solved == 11 and row.outside_limits == 0
        # At every point at least the plain pose's manipulability.
        plain = optimised_line.plans[name.split("+")[0]].manipulability
        assert (optimised_line.plans[name].manipulability >= plain * (1 - 1e-12)).all()


def test_optimised_plans_keep_the_end_effector_on_the_path(optimised_line, line):
    for name, plan in optimised_line.plans.items():
        ee = numpy_end_effector(PAPER_LENGTHS, plan.link_angles)
        assert np.abs(ee - line).max() <= 1e-12 * REACH, name
        row = optimised_line.summary[name]
        assert row.max_end_effector_error == pytest.approx(
            np.hypot(*(ee - line).T).max(), abs=1e-15
        )


def test_largest_joint_step_and_path_length_match_numpy(optimised_line):
    for name, plan in optimised_line.plans.items():
        steps = wrapped(np.diff(numpy_joint_angles(plan.link_angles), axis=0))
        row = optimised_line.summary[name]
        assert row.max_joint_step == pytest.approx(np.abs(steps).max(), abs=1e-14)
        assert row.joint_path_length == pytest.approx(
            np.linalg.norm(steps, axis=1).sum(), abs=1e-13
        )


def test_first_step_is_zero_for_plain_plans_and_the_self_motion_for_optimised(optimised_line):
    start = numpy_joint_angles(PAPER_Q0)
    for name, plan in optimised_line.plans.items():
        expected = np.abs(wrapped(numpy_joint_angles(plan.link_angles[0]) - start)).max()
        row = optimised_line.summary[name]
        assert row.first_step == pytest.approx(expected, abs=1e-14)
        if "+" not in name:
            assert row.first_step <= 1e-12
        else:  # q0 is not the best pose for its own end effector: the optimum moved
            assert row.first_step > 0.1


def test_the_joint_objective_raises_the_joint_measure(arm, line):
    result = compare(arm, PAPER_Q0, line, seedings=("initial", "initial+joint"))
    plain, best = result.plans["initial"], result.plans["initial+joint"]
    m_plain = planarik.manipulability(PAPER_LENGTHS, plain.link_angles, wrt="joint")
    m_best = planarik.manipulability(PAPER_LENGTHS, best.link_angles, wrt="joint")
    assert (m_best >= m_plain * (1 - 1e-12)).all() and (m_best > m_plain).any()
    assert result.summary["initial+joint"].manipulability_joint_mean == pytest.approx(
        m_best.mean(), rel=1e-12
    )


# --- joint limits ---------------------------------------------------------------------------------


def test_limits_are_counted_on_plain_rows_and_kept_by_optimised_ones(limited_line):
    assert set(limited_line.plans) == {"initial", "previous", "initial+link", "previous+link"}
    np.testing.assert_array_equal(limited_line.limits, TIGHT)
    for name, plan in limited_line.plans.items():
        beyond = numpy_violation(plan.link_angles, TIGHT)
        row = limited_line.summary[name]
        assert row.limits_broken == int(np.count_nonzero(beyond > 1e-12)), name
        assert row.max_limit_violation == pytest.approx(beyond.max(), abs=1e-14)
    # The paper's q0 has theta_2 = -60 deg: every plain plan starts outside +-45.
    assert limited_line.summary["initial"].limits_broken > 0
    assert limited_line.summary["previous"].limits_broken > 0
    for name in ("initial+link", "previous+link"):
        row = limited_line.summary[name]
        assert row.limits_broken == 0 and row.outside_limits == 0 and row.solved == 11
        assert row.max_limit_violation == 0.0


def test_plain_rows_ignore_the_limits(limited_line, arm, line):
    for seeding in ("initial", "previous"):
        plain = arm.plan(PAPER_Q0, line, seeding=seeding)
        np.testing.assert_array_equal(limited_line.plans[seeding].link_angles, plain.link_angles)


def test_an_arm_with_limits_gives_them_to_the_comparison(line):
    limited = planarik.PlanarArm(PAPER_LENGTHS, limits=TIGHT)
    result = compare(limited, PAPER_Q0, line)
    assert tuple(result.plans) == ("initial", "previous", "initial+limits", "previous+limits")
    np.testing.assert_array_equal(result.limits, TIGHT)
    for name in ("initial+limits", "previous+limits"):
        assert numpy_violation(result.plans[name].link_angles, TIGHT).max() <= 1e-12
        assert result.objectives[name] is None
    # The plain rows are the paper's sweep, limits or not.
    free = planarik.PlanarArm(PAPER_LENGTHS).plan(PAPER_Q0, line)
    np.testing.assert_array_equal(result.plans["initial"].link_angles, free.link_angles)


def test_no_pose_within_the_limits_is_status_3_and_still_on_the_path(arm, line):
    result = compare(arm, PAPER_Q0, line, seedings=("previous+link",), limits=IMPOSSIBLE)
    plan = result.plans["previous+link"]
    row = result.summary["previous+link"]
    assert (plan.status == planarik.STATUS_OUTSIDE_LIMITS).all()
    assert row.outside_limits == 11 and row.solved == 0 and row.limits_broken == 11
    ee = numpy_end_effector(PAPER_LENGTHS, plan.link_angles)
    assert np.abs(ee - line).max() <= 1e-12 * REACH  # the least-violating pose is exact
    assert row.max_end_effector_error <= 1e-12 * REACH
    assert math.isfinite(row.manipulability_link_mean)


@pytest.mark.parametrize("limits", [TIGHT, IMPOSSIBLE, ARC], ids=["tight", "impossible", "arc"])
def test_limit_violation_matches_numpy(limits):
    rng = np.random.default_rng(4)
    q = rng.uniform(-4, 4, (500, 5))
    theta = numpy_joint_angles(q)
    np.testing.assert_allclose(
        limit_violation(theta, limits), numpy_violation(q, limits), atol=1e-12
    )


def test_limits_on_an_arc_across_pi_are_kept(arm, line):
    result = compare(arm, PAPER_Q0, line, objective=Objective(), limits=ARC)
    for name, plan in result.plans.items():
        beyond = numpy_violation(plan.link_angles, ARC)
        assert result.summary[name].limits_broken == int(np.count_nonzero(beyond > 1e-12))
        if "+" in name:
            assert beyond.max() <= 1e-12 and (plan.status == 0).all()
    # The plain poses keep joint 2 (theta_2 from -60 to -43 deg): only its upper side is bounded.
    theta = numpy_joint_angles(result.plans["initial"].link_angles)
    assert (theta[:, 1] <= np.radians(-40)).all()


# --- closed paths ---------------------------------------------------------------------------------


def test_optimised_initial_returns_exactly_on_a_circle_and_drift_is_measured(arm, circle):
    result = compare(arm, PAPER_Q0, circle, seedings=("initial+link", "previous+link"), loops=3)
    assert result.closed
    assert result.summary["initial+link"].drift == 0.0
    assert result.summary["initial+link"].drift_per_loop == (0.0, 0.0, 0.0)
    m = len(circle)
    for name, loop in result.loop_plans.items():
        assert loop.link_angles.shape == (1 + 3 * (m - 1), 5)
        theta = numpy_joint_angles(loop.link_angles)
        ends = theta[(m - 1) * np.arange(1, 4)]
        drift = np.abs(wrapped(ends - theta[0])).max(axis=1)
        np.testing.assert_allclose(result.summary[name].drift_per_loop, drift, atol=1e-14)
        ee = numpy_end_effector(PAPER_LENGTHS, loop.link_angles)
        assert np.abs(ee - loop.path).max() <= 1e-12 * REACH


# --- the table ------------------------------------------------------------------------------------


PLAIN_ROWS = [
    "points solved / clamped / unreachable",
    "manipulability mean (link)",
    "manipulability min (link)",
    "manipulability at end (link)",
    "manipulability mean (joint)",
    "manipulability min (joint)",
    "manipulability at end (joint)",
    "largest joint step (rad)",
    "joint-space path length (rad)",
    "largest end-effector error",
    "joint drift (rad)",
]


def _row_labels(markdown):
    return [line.split("|")[1].strip() for line in markdown.splitlines()[2:]]


def test_plain_tables_keep_their_rows(arm, line):
    assert _row_labels(compare(arm, PAPER_Q0, line).to_markdown()) == PLAIN_ROWS


def test_optimised_and_limited_tables_add_their_rows(optimised_line, limited_line):
    labels = _row_labels(optimised_line.to_markdown())
    assert labels == [
        *PLAIN_ROWS[:-1],
        "joint step from q0 to the first point (rad)",
        PLAIN_ROWS[-1],
    ]
    text = limited_line.to_markdown()
    assert text.splitlines()[0] == "| metric | initial | previous | initial+link | previous+link |"
    labels = _row_labels(text)
    assert labels[1:4] == [
        "points breaking a joint limit",
        "points with no pose within the limits (status 3)",
        "largest joint-limit violation (rad)",
    ]
    (broken,) = [line for line in text.splitlines() if "breaking a joint limit" in line]
    cells = [c.strip() for c in broken.split("|")[2:-1]]
    expected = [
        str(int(np.count_nonzero(numpy_violation(p.link_angles, TIGHT) > 1e-12)))
        for p in limited_line.plans.values()
    ]
    assert cells == expected
    (end,) = [line for line in text.splitlines() if "at end (link)" in line]
    assert float(end.split("|")[4]) <= PAPER_MAX


# --- bad arguments --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"seedings": ("initial+limits",)}, "needs limits"),
        ({"seedings": ("initial+objective",)}, "needs an objective"),
        ({"seedings": ("initial+best",)}, "unknown seeding"),
        ({"seedings": ("initial+link", "initial+link")}, "repeat"),
        ({"seedings": (3,)}, "seedings"),
        ({"objective": "link"}, "objective"),
        ({"objective": Objective(), "starts": 0}, "starts"),
        ({"limits": np.zeros((4, 2))}, "limits"),
        ({"limits": limits_deg(*[(10, -10)] * 5)}, "limits"),
    ],
)
def test_bad_optimisation_arguments_raise_naming_them(arm, kwargs, named):
    path = paths.segment(arm.end_effector(PAPER_Q0), (1.0, 9.0), 3)
    with pytest.raises(planarik.InvalidInputError, match=named):
        compare(arm, PAPER_Q0, path, **kwargs)
