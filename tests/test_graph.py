"""seeding="graph": plans whose every status-0 pose is clear of the scene (checked with exact
arithmetic, tests/exact_segments.py) and whose every transition it calls clear is clear when
sampled densely; it goes around where continuation ("previous") gets stuck on planted paths;
it starts at q0; its results do not depend on the thread count; without a scene it plans
every point exactly."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from exact_segments import end_effector_error, scene_distance, wrapped

import planarik

mpmath.mp.dps = 40
N = 6
LENGTHS = np.ones(N)


def smooth_motion(rng, points):
    """Joint angles: a curled pose plus a low-frequency sinusoid per joint; link angles."""
    base = rng.uniform(-1.0, 1.0, N)
    amplitude = rng.uniform(-0.5, 0.5, N)
    t = np.linspace(0.0, 1.0, points)[:, None]
    return np.cumsum(base + amplitude * np.sin(np.pi * t), axis=1)


def planted_path(rng, points=30):
    """A self-clear smooth motion, 5 circles 0.05-0.3 clear of every pose of it (and of the
    straight motions between them, sampled 8 to a step), two of them across the plain
    "previous" plan of its end-effector path: (motion, path, scene)."""
    while True:
        motion = smooth_motion(rng, points)
        if (planarik.clearance(LENGTHS, motion, planarik.Scene()).distance > 0.05).all():
            break
    fine = np.concatenate(
        [motion[:1]]
        + [
            motion[m] + np.linspace(0, 1, 9)[1:, None] * wrapped(motion[m + 1] - motion[m])
            for m in range(points - 1)
        ]
    )
    path = planarik.forward_kinematics(LENGTHS, motion)[:, -1]
    plain = planarik.plan_batch(LENGTHS, motion[0], path, seeding="previous").link_angles[0]
    plain_points = planarik.forward_kinematics(LENGTHS, plain)
    circles = []
    for _ in range(400):
        if len(circles) == 5:
            break
        if len(circles) < 2:
            m, k = rng.integers(points // 3, points), rng.integers(1, N)
            centre = 0.5 * (plain_points[m, k] + plain_points[m, k + 1])
        else:
            centre = rng.uniform(-N, N, 2) * 0.8
        radius = rng.uniform(0.1, 0.3)
        alone = planarik.Scene(circles=[[*centre, radius]], self_collision=False)
        gaps = planarik.clearance(LENGTHS, fine, alone).distance
        if gaps.min() > 0.05 and math.hypot(*centre) > radius + 0.05:
            circles.append([*centre, radius])
    return motion, path, planarik.Scene(circles=circles)


CASES = [planted_path(np.random.default_rng(seed)) for seed in range(12)]


def sampled_clear(scene, q_from, q_to, samples=400):
    """Whether the straight link-angle motion (the short way) is clear at every sample."""
    s = np.linspace(0.0, 1.0, samples)[:, None]
    poses = q_from + s * wrapped(q_to - q_from)
    return bool((planarik.clearance(LENGTHS, poses, scene).distance >= scene.clearance).all())


@pytest.mark.parametrize("case", range(len(CASES)))
def test_every_status_0_pose_is_exact_and_clear_and_every_clear_transition_is(case):
    motion, path, scene = CASES[case]
    plan = planarik.PlanarArm(LENGTHS).plan(motion[0], path, "graph", scene=scene)
    previous = motion[0]
    for m in np.flatnonzero(plan.status == planarik.STATUS_SOLVED):
        q = plan.link_angles[m]
        assert end_effector_error(LENGTHS, q, path[m]) <= 1e-12 * N
        assert scene_distance(LENGTHS, q, scene)[0] >= scene.clearance - 1e-12
    for m in range(len(path)):
        if plan.transition_clear[m]:
            assert plan.status[m] == planarik.STATUS_SOLVED
            assert sampled_clear(scene, previous, plan.link_angles[m])
        previous = plan.link_angles[m]


def test_it_goes_around_where_continuation_gets_stuck():
    arm = planarik.PlanarArm(LENGTHS)
    whole = {"graph": 0, "previous": 0}
    for motion, path, scene in CASES:
        for seeding in whole:
            plan = arm.plan(motion[0], path, seeding, scene=scene)
            whole[seeding] += bool((plan.status == 0).all() and plan.transition_clear.all())
    # Measured 12 of 12 for "graph", 10 of 12 for "previous" on these planted paths.
    assert whole["graph"] >= 11
    assert whole["graph"] > whole["previous"]


def test_the_motion_from_q0_counts():
    motion, path, scene = CASES[0]
    arm = planarik.PlanarArm(LENGTHS)
    plan = arm.plan(motion[0], path, "graph", scene=scene)
    assert plan.transition_clear[0]
    assert sampled_clear(scene, motion[0], plan.link_angles[0])
    # q0 turned half round: the motion into the first point is long and passes obstacles; no
    # candidate's is certified (measured), so point 0 is status 4 and the graph starts there.
    far = motion[0] + np.pi
    plan_far = arm.plan(far, path, "graph", scene=scene)
    assert not plan_far.transition_clear[0]
    assert plan_far.status[0] == planarik.STATUS_COLLISION
    assert plan_far.transition_clear[1:].any()


def test_results_do_not_depend_on_the_thread_count():
    q0 = np.stack([c[0][0] for c in CASES[:6]])
    paths = np.stack([c[1] for c in CASES[:6]])
    scene = CASES[0][2]
    one = planarik.plan_batch(LENGTHS, q0, paths, seeding="graph", scene=scene, threads=1)
    two = planarik.plan_batch(LENGTHS, q0, paths, seeding="graph", scene=scene, threads=2)
    assert np.array_equal(one.link_angles, two.link_angles, equal_nan=True)
    assert np.array_equal(one.status, two.status)
    assert np.array_equal(one.transition_clear, two.transition_clear)
    # And a path planned alone is the same row of the batch.
    alone = planarik.PlanarArm(LENGTHS).plan(q0[2], paths[2], "graph", scene=scene)
    assert np.array_equal(alone.link_angles, one.link_angles[2], equal_nan=True)


def test_without_a_scene_every_point_is_planned_exactly():
    motion, path, _ = CASES[1]
    plan = planarik.PlanarArm(LENGTHS).plan(motion[0], path, "graph")
    assert (plan.status == planarik.STATUS_SOLVED).all()
    assert plan.transition_clear is None
    for m in range(len(path)):
        assert end_effector_error(LENGTHS, plan.link_angles[m], path[m]) <= 1e-12 * N


def test_unreachable_points_are_skipped():
    motion, path, scene = CASES[2]
    path = path.copy()
    path[5] = (100.0, 0.0)
    plan = planarik.PlanarArm(LENGTHS).plan(motion[0], path, "graph", scene=scene)
    assert plan.status[5] == planarik.STATUS_UNREACHABLE
    assert np.isnan(plan.link_angles[5]).all()
    assert not plan.transition_clear[5]
    if plan.transition_clear[6]:  # from point 4, the last reachable one
        assert sampled_clear(scene, plan.link_angles[4], plan.link_angles[6])
