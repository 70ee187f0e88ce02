"""transition_clear and planarik._core.transitions: every motion certified clear is sampled
densely along its straight line in link angles (each link turning the short way, as
planarik.PlanBatchResult documents it) and found clear, by planarik.clearance at every
sample and by exact rational distances (tests/exact_segments.py) at some; motions built by
hand to collide in the middle are not certified; NaN rows and where the next motion starts;
plans carry what _core.transitions says of their own poses; bad shapes refused by name."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from exact_segments import scene_distance, scene_with_clear_poses, wrapped

import planarik
from planarik import Scene, _core

mpmath.mp.dps = 40
SAMPLES = 2001  # s = 0, 1/2000, ..., 1
# Our forward kinematics and the core's differ by roundings, far below this at coordinates <= 6.
EXACT = 1e-12


def motion(qa, qb, samples=SAMPLES):
    """(samples, n): q(s) = qa + s wrap(qb - qa) at s evenly spaced over [0, 1]."""
    s = np.linspace(0.0, 1.0, samples)[:, None]
    return qa + s * wrapped(qb - qa)


def transitions(lengths, q0, q, scene, threads=None):
    return _core.transitions(planarik.PlanarArm(lengths)._core, q0, q, scene, threads=threads)


def walk(rng, start, steps, size):
    """Link angles from start by `steps` random steps of up to `size` a link, each wrapped to
    (-pi, pi]: a step across pi is then a difference near 2 pi, which the motion wraps."""
    return wrapped(start + np.cumsum(rng.uniform(-size, size, (steps, len(start))), axis=0))


def assert_certified_motions_are_clear(lengths, q0, q, clear, scene, exact_every=10):
    """Every motion marked clear, sampled at SAMPLES points: planarik.clearance at all of them,
    and at every `exact_every`-th one the nearest sample and the middle exactly. Returns how
    many were checked."""
    checked = 0
    previous = q0
    for to, certified in zip(q, clear):
        if np.isnan(to).any():
            assert not certified
            continue
        if certified:
            poses = motion(previous, to)
            distance = planarik.clearance(lengths, poses, scene).distance
            assert distance.min() >= scene.clearance
            if checked % exact_every == 0:
                for pose in (poses[np.argmin(distance)], poses[SAMPLES // 2]):
                    assert scene_distance(lengths, pose, scene)[0] >= scene.clearance - EXACT
            checked += 1
        previous = to
    return checked


@pytest.mark.parametrize("size", [0.05, 0.2, 0.6])
def test_certified_random_walks_are_clear_at_every_sample(size):
    rng = np.random.default_rng(int(size * 100))
    n, lengths = 6, np.ones(6)
    scene, starts = scene_with_clear_poses(rng, n, 5)
    checked = 0
    for start in starts:
        q = walk(rng, start, 16, size)
        clear = transitions(lengths, start, q, scene)
        checked += assert_certified_motions_are_clear(lengths, start, q, clear, scene)
    assert checked >= 20


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_certified_plan_motions_are_clear_at_every_sample(seeding):
    rng = np.random.default_rng(21)
    n, lengths = 6, np.ones(6)
    scene, poses = scene_with_clear_poses(rng, n, 25)
    # Paths: straight lines between the end effectors of clear poses, 10 points each.
    ends = planarik.forward_kinematics(lengths, poses)[:, -1]
    t = np.linspace(0, 1, 10)[:, None]
    paths = np.stack([a + t * (b - a) for a, b in zip(ends[:-1:2], ends[1::2])])
    q0 = poses[-1]
    result = planarik.plan_batch(lengths, q0, paths, seeding=seeding, scene=scene, starts=4)
    checked = sum(
        assert_certified_motions_are_clear(lengths, q0, q, clear, scene)
        for q, clear in zip(result.link_angles, result.transition_clear)
    )
    assert 20 <= checked < result.transition_clear.size


# Two unit links sweeping from along x to along y: their middle pose points at 45 degrees.
ALONG_X, ALONG_Y = np.array([0.0, 0.0]), np.array([np.pi / 2, np.pi / 2])
AT_45 = (1.5 * np.cos(np.pi / 4), 1.5 * np.sin(np.pi / 4), 0.1)


def test_a_motion_through_an_obstacle_is_not_certified():
    scene = Scene(circles=[AT_45])
    lengths = np.ones(2)
    # Both ends clear, the middle pose inside the circle: exactly so.
    assert scene_distance(lengths, ALONG_X, scene)[0] > 0.9
    assert scene_distance(lengths, ALONG_Y, scene)[0] > 0.9
    assert scene_distance(lengths, (ALONG_X + ALONG_Y) / 2, scene)[0] < 0
    assert transitions(lengths, ALONG_X, ALONG_Y[None], scene).tolist() == [False]
    assert transitions(lengths, ALONG_Y, ALONG_X[None], scene).tolist() == [False]


def test_a_three_link_sweep_through_a_small_circle_is_not_certified():
    # Three unit links straight at -30 degrees, then at +30: the sweep passes (2.5, 0).
    lengths, a = np.ones(3), np.radians(30)
    scene = Scene(circles=[(2.5, 0.0, 0.05)], link_radius=0.02)
    start, end = np.full(3, -a), np.full(3, a)
    for q in (start, end):
        assert scene_distance(lengths, q, scene)[0] > 0.5
    assert scene_distance(lengths, np.zeros(3), scene)[0] < 0
    assert transitions(lengths, start, end[None], scene).tolist() == [False]


def test_a_tiny_motion_far_from_everything_is_certified():
    scene = Scene(circles=[(-5.0, -5.0, 1.0)], link_radius=0.1, clearance=0.1)
    step = ALONG_X + np.array([1e-3, -2e-3])
    assert transitions(np.ones(2), ALONG_X, step[None], scene).tolist() == [True]


def test_motions_turn_the_short_way_across_pi():
    # From 3.0 to -3.0 rad the short way passes pi (the arm along -x), the long way 0 (+x).
    lengths, a, b = np.ones(2), np.full(2, 3.0), np.full(2, -3.0)
    on_plus_x, on_minus_x = Scene(circles=[(1.5, 0.0, 0.1)]), Scene(circles=[(-1.5, 0.0, 0.1)])
    for scene in (on_plus_x, on_minus_x):
        assert min(scene_distance(lengths, q, scene)[0] for q in (a, b)) > 0.1
    assert transitions(lengths, a, b[None], on_plus_x).tolist() == [True]
    assert transitions(lengths, a, b[None], on_minus_x).tolist() == [False]


def test_a_nan_row_is_not_clear_and_the_next_motion_starts_before_it():
    scene = Scene(circles=[AT_45])
    nan = np.full(2, np.nan)
    nudged = ALONG_Y + np.array([1e-3, 0.0])
    # Into ALONG_Y from q0 = ALONG_X: through the circle. Then NaN. Then a nudge from ALONG_Y:
    # clear, where from q0 (or from the NaN) it would not be.
    q = np.stack([ALONG_Y, nan, nudged])
    assert transitions(np.ones(2), ALONG_X, q, scene).tolist() == [False, False, True]
    assert transitions(np.ones(2), ALONG_X, nudged[None], scene).tolist() == [False]
    # A first row NaN: the next motion starts from q0.
    q = np.stack([nan, ALONG_X + 1e-3, ALONG_Y])
    assert transitions(np.ones(2), ALONG_X, q, scene).tolist() == [False, True, False]


def test_transitions_are_the_same_bits_on_any_number_of_threads():
    rng = np.random.default_rng(31)
    scene, starts = scene_with_clear_poses(rng, 6, 6)
    q = np.stack([walk(rng, start, 40, 0.2) for start in starts])
    one, two = (transitions(np.ones(6), starts, q, scene, threads=t) for t in (1, 2))
    assert one.shape == (6, 40) and one.dtype == bool and np.array_equal(one, two)
    assert 0 < one.sum() < one.size


def test_plan_batch_carries_the_transitions_of_its_poses():
    rng = np.random.default_rng(41)
    lengths = np.ones(5)
    scene, poses = scene_with_clear_poses(rng, 5, 3)
    # Three paths, each from its own q0; the last point of each beyond reach (a NaN row).
    paths = rng.uniform(-3, 3, (3, 12, 2))
    paths[:, -1] = (6.0, 0.0)
    result = planarik.plan_batch(lengths, poses, paths, seeding="previous", scene=scene)
    q, m, status = result  # still three fields
    clear = result.transition_clear
    assert clear.shape == (3, 12) and clear.dtype == bool
    assert np.array_equal(clear, transitions(lengths, poses, q, scene))
    for b in range(3):  # each path's own q0
        assert np.array_equal(clear[b], transitions(lengths, poses[b], q[b], scene))
    assert (status[:, -1] == planarik.STATUS_UNREACHABLE).all() and not clear[:, -1].any()
    assert clear.any()


def test_plan_carries_the_transitions_of_its_poses():
    rng = np.random.default_rng(42)
    lengths = np.ones(5)
    scene, poses = scene_with_clear_poses(rng, 5, 1)
    path = rng.uniform(-3, 3, (15, 2))
    plan = planarik.PlanarArm(lengths).plan(poses[0], path, "previous", scene=scene)
    assert plan.scene == scene
    assert plan.transition_clear.shape == (15,) and plan.transition_clear.dtype == bool
    expected = transitions(lengths, poses[0], plan.link_angles, scene)
    assert np.array_equal(plan.transition_clear, expected)


SCENE = Scene(circles=[(5.0, 5.0, 0.5)])


@pytest.mark.parametrize(
    ("q0", "q", "arg"),
    [
        (np.zeros(3), np.zeros((4, 2)), "q"),  # n = 2, not 3
        (np.zeros(3), np.zeros(3), "q"),  # one pose, not a plan
        (np.zeros(3), np.zeros((2, 4, 3, 3)), "q"),
        (np.zeros(2), np.zeros((4, 3)), "q0"),
        (np.zeros((2, 3)), np.zeros((4, 3)), "q0"),  # one plan, two q0
        (np.zeros((3, 3)), np.zeros((2, 4, 3)), "q0"),  # two plans, three q0
        (np.zeros((2, 1, 3)), np.zeros((2, 4, 3)), "q0"),
    ],
)
def test_bad_shapes_are_refused_naming_q_or_q0(q0, q, arg):
    with pytest.raises(planarik.ShapeError) as raised:
        transitions(np.ones(3), q0, q, SCENE)
    assert raised.value.arg == arg


def test_a_nan_q0_is_refused_naming_it():
    with pytest.raises(planarik.InvalidInputError) as raised:
        transitions(np.ones(3), np.array([0.0, np.nan, 0.0]), np.zeros((4, 3)), SCENE)
    assert raised.value.arg == "q0"


def test_a_link_radius_of_the_wrong_length_is_refused_naming_it():
    with pytest.raises(planarik.InvalidInputError) as raised:
        transitions(np.ones(3), np.zeros(3), np.zeros((4, 3)), Scene(link_radius=(0.1, 0.1)))
    assert raised.value.arg == "scene.link_radius"
