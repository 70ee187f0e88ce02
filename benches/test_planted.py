"""The obstacle benchmarks' own promises, checked independently of the code that keeps them.

- ``scene_distances`` (the NumPy signed distances the SLSQP baseline is constrained by): exact
  values on hand-made cases, and agreement to 1e-12 with ``planarik.clearance`` (the core's
  distances, a separate implementation) per obstacle, per link pair and per scene, on random
  poses that often enter the obstacles;
- ``planted``: the planted pose is clear of its scene (NumPy and the core agree, and keep the
  margin), the target is its end effector (summed with ``math.fsum``), the plain sweep's answer
  from straight collides, the motion of a planted path is clear and smooth, and a seed gives the
  same case every time.
"""

from __future__ import annotations

import math

import numpy as np
import planted  # noqa: E402
import pytest
import scene_distances as sd  # noqa: E402

import planarik  # noqa: E402
from planarik import Scene  # noqa: E402

AGREE = 1e-12  # two implementations of the same distances, coordinates of size <= ~10


# --- scene_distances: hand-made cases ------------------------------------------------------


def test_circle_and_capsule_distances_are_exact():
    along_x = (np.array([2.0]), np.array([0.0]))  # one link from (0, 0) to (2, 0)
    scene = Scene(circles=[(1.0, 1.0, 0.5), (3.0, 0.0, 0.5), (1.0, 0.25, 0.5)], link_radius=0.125)
    # Above the middle, beyond the end, and holding the link 0.25 below its centre.
    assert sd.obstacle_distances(*along_x, scene).tolist() == [[0.375, 0.375, -0.375]]


def test_polygon_depths_are_exact():
    along_x = (np.array([5.0]), np.array([0.0]))  # one link from (0, 0) to (5, 0)
    square = [(0.5, -0.5), (1.5, -0.5), (1.5, 0.5), (0.5, 0.5)]
    above = [(x, y + 0.75) for x, y in square]
    # A U whose arms (x in [1, 2] and [3, 4], y in [-1, 1]) the link crosses at mid-height:
    # the deepest points are 0.5 from both sides of an arm.
    u = [(1, -2), (4, -2), (4, 1), (3, 1), (3, -1), (2, -1), (2, 1), (1, 1)]
    scene = Scene(polygons=[square, above, u], self_collision=False)
    assert sd.obstacle_distances(*along_x, scene).tolist() == [[-0.5, 0.25, -0.5]]


def test_crossing_and_parallel_links():
    a, b = np.array([0.0, 0.0]), np.array([2.0, 0.0])
    # Crossing: the nearest endpoint to the other segment is (1, 0.5), 0.5 from ab.
    assert sd.segment_segment(a, b, np.array([1.0, -1.0]), np.array([1.0, 0.5])) == -0.5
    assert sd.segment_segment(a, b, np.array([0.5, 1.5]), np.array([3.0, 1.5])) == 1.5
    assert sd.segment_segment(a, b, np.array([3.0, 0.0]), np.array([4.0, 1.0])) == 1.0


# --- scene_distances against planarik.clearance ---------------------------------------------


def star(rng, k, centre):
    """A simple polygon star-shaped about ``centre`` (often not convex), either orientation."""
    angles = (np.arange(k) + rng.uniform(0, 0.4, k)) * (2 * np.pi / k)
    radii = rng.uniform(0.3, 1.5, k)
    ring = centre + radii[:, None] * np.stack([np.cos(angles), np.sin(angles)], 1)
    return ring[::-1] if rng.random() < 0.5 else ring


@pytest.mark.parametrize("case", range(12))
def test_numpy_distances_agree_with_the_core(case):
    rng = np.random.default_rng(900 + case)
    n = int(rng.integers(2, 9))
    lengths = rng.uniform(0.5, 1.5, n)
    radius = rng.uniform(0.0, 0.1, n) if case % 2 else 0.0
    circles = [(*rng.uniform(-3, 3, 2), rng.uniform(0.0, 1.0)) for _ in range(3)]
    reach = lengths.sum()  # polygons where the links go, so that they often enter them
    polygons = [
        star(rng, int(rng.integers(3, 8)), rng.uniform(-reach, reach, 2) / 2) for _ in range(3)
    ]
    q = rng.uniform(-np.pi, np.pi, (400, n))
    entered = 0
    # One obstacle at a time: the core's distance is then that obstacle's, least over links.
    for k, obstacle in enumerate(circles + polygons):
        shapes = {"circles": [obstacle]} if k < 3 else {"polygons": [obstacle]}
        scene = Scene(**shapes, link_radius=radius, self_collision=False)
        mine = sd.obstacle_distances(lengths, q, scene)[..., 0]  # (poses, links)
        core = planarik.clearance(lengths, q, scene)
        np.testing.assert_allclose(mine.min(axis=1), core.distance, rtol=0, atol=AGREE)
        # The nearest link, where no other is as near (neighbours tie at a shared joint).
        best, second = np.sort(mine, axis=1)[:, :2].T
        alone = second - best > AGREE
        np.testing.assert_array_equal(mine.argmin(axis=1)[alone], core.link[alone])
        entered += int(np.count_nonzero(mine.min(axis=1) < 0.0)) if k >= 3 else 0
    assert entered >= 100  # the depth branch was exercised: of 1200 rows, 158 to 996 here
    pairs = Scene(link_radius=radius)
    core = planarik.clearance(lengths, q, pairs).distance
    if n >= 3:
        np.testing.assert_allclose(
            sd.pair_distances(lengths, q, pairs).min(axis=1), core, rtol=0, atol=AGREE
        )
    else:
        assert np.isinf(core).all() and sd.pair_distances(lengths, q, pairs).shape == (400, 0)
    whole = Scene(circles=circles, polygons=polygons, link_radius=radius, clearance=0.01)
    mine = sd.least_distance(lengths, q, whole)
    np.testing.assert_allclose(
        mine, planarik.clearance(lengths, q, whole).distance, rtol=0, atol=AGREE
    )


# --- planted scenes ---------------------------------------------------------------------------


def end_effector(lengths, q):
    """The end effector summed exactly rounded (``math.fsum``), independently of cumsum."""
    return np.array(
        [
            math.fsum(lengths * np.cos(q)),
            math.fsum(lengths * np.sin(q)),
        ]
    )


SCENE_CASES = [(n, r, c, seed) for n in (4, 8, 20) for r, c in planted.CAPSULES for seed in (1, 2)]


@pytest.mark.parametrize(("n", "link_radius", "clearance", "seed"), SCENE_CASES)
def test_planted_scene_keeps_its_promises(n, link_radius, clearance, seed):
    rng = np.random.default_rng(seed)
    lengths, q_clear, target, scene = planted.planted_scene(
        rng, n, link_radius=link_radius, clearance=clearance
    )
    assert lengths.tolist() == [1.0] * n and q_clear.shape == (n,)
    assert (len(scene.circles), len(scene.polygons)) == (4, 4)
    assert (scene.link_radius, scene.clearance, scene.self_collision) == (
        link_radius,
        clearance,
        True,
    )
    # q_clear is clear: NumPy and the core agree, on the whole scene and obstacle by obstacle,
    # and every obstacle keeps the margin.
    mine = sd.least_distance(lengths, q_clear, scene)
    core = float(planarik.clearance(lengths, q_clear, scene).distance)
    assert abs(mine - core) <= AGREE and min(mine, core) >= clearance
    each = sd.obstacle_distances(lengths, q_clear, scene).min(axis=0)  # (8,)
    shapes = [{"circles": [c]} for c in scene.circles] + [{"polygons": [r]} for r in scene.polygons]
    for shape, distance in zip(shapes, each):
        alone = Scene(**shape, link_radius=link_radius, self_collision=False)
        assert abs(float(planarik.clearance(lengths, q_clear, alone).distance) - distance) <= AGREE
    assert each.min() >= clearance + planted.MARGIN
    assert np.hypot(*(target - end_effector(lengths, q_clear))) <= 1e-12 * n
    # What a user gets without scene= collides.
    plain = planarik.solve_batch(lengths, np.zeros(n), target[None]).link_angles[0]
    assert sd.least_distance(lengths, plain, scene) < clearance
    assert float(planarik.clearance(lengths, plain, scene).distance) < clearance


def test_some_planted_polygons_are_not_convex():
    def convex(ring):
        ring = np.asarray(ring)
        edges = np.roll(ring, -1, axis=0) - ring
        turns = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1]
        turns -= edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
        return bool((turns > 0).all() or (turns < 0).all())

    rings = [ring for case in planted.scene_cases(8, 6, seed=3) for ring in case[3].polygons]
    kinds = [convex(ring) for ring in rings]
    assert 0 < sum(kinds) < len(kinds)


def test_a_seed_gives_the_same_scene():
    one = planted.planted_scene(np.random.default_rng(7), 8, link_radius=0.05, clearance=0.02)
    two = planted.planted_scene(np.random.default_rng(7), 8, link_radius=0.05, clearance=0.02)
    other = planted.planted_scene(np.random.default_rng(8), 8, link_radius=0.05, clearance=0.02)
    for a, b in zip(one[:3], two[:3]):
        np.testing.assert_array_equal(a, b)
    assert one[3] == two[3] and one[3] != other[3]


# --- planted paths ----------------------------------------------------------------------------


@pytest.mark.parametrize(("n", "seed"), [(5, 1), (8, 2), (20, 3)])
def test_planted_path_keeps_its_promises(n, seed):
    lengths, q_motion, path, scene = planted.planted_path(np.random.default_rng(seed), n)
    assert q_motion.shape == (50, n) and path.shape == (50, 2)
    for q, point in zip(q_motion, path):
        assert np.hypot(*(point - end_effector(lengths, q))) <= 1e-12 * n
    # Smooth: theta(s) = c + a1 sin(pi s + p1) + a2 sin(2 pi s + p2), |a1| <= 0.4, |a2| <= 0.2,
    # moves at most (0.4 pi + 0.2 * 2 pi) / 49 per step.
    theta = np.diff(q_motion, axis=1, prepend=0.0)
    assert np.abs(np.diff(theta, axis=0)).max() <= 0.8 * np.pi / 49
    # Clear at every pose and at SUBSTEPS points of each straight step between, by the core
    # (self-collision included) and, from obstacles, with the margin by NumPy.
    s = np.arange(planted.SUBSTEPS)[:, None, None] / planted.SUBSTEPS
    samples = (q_motion[:-1] + s * (q_motion[1:] - q_motion[:-1])).reshape(-1, n)
    samples = np.vstack([samples, q_motion[-1]])
    assert (planarik.clearance(lengths, samples, scene).distance >= 0.0).all()
    assert sd.obstacle_distances(lengths, samples, scene).min() >= planted.MARGIN
    # Some obstacle lies across the plain "previous" plan.
    plain = planarik.plan_batch(lengths, q_motion[0], path, seeding="previous").link_angles[0]
    assert (planarik.clearance(lengths, plain, scene).distance < 0.0).any()


def test_a_seed_gives_the_same_path():
    one = planted.planted_path(np.random.default_rng(4), 6, points=20)
    two = planted.planted_path(np.random.default_rng(4), 6, points=20)
    for a, b in zip(one[:3], two[:3]):
        np.testing.assert_array_equal(a, b)
    assert one[3] == two[3]
