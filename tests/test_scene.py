"""planarik.Scene and planarik.clearance: every distance against exact rational arithmetic
(segment to point, segment to segment, and on which side of a line a point lies) or, for the
depth inside a polygon, an mpmath maximisation at 40 digits; bad scenes refused naming the
obstacle and vertex; the value semantics; the same bits on any number of threads."""

from __future__ import annotations

import pickle
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from exact_segments import exact, point_segment2, segment_polygon, segment_segment, sqrt

import planarik
from planarik import Scene

mpmath.mp.dps = 40
# The core's distances are a few roundings of coordinates of size <= 4: well within this.
TOL = 32 * np.finfo(float).eps * 4


def links(lengths, q):
    points = planarik.forward_kinematics(lengths, q)
    return [(exact(points[k]), exact(points[k + 1])) for k in range(len(lengths))]


LENGTHS = np.array([2.0, 1.5])
RNG = np.random.default_rng(16)


@pytest.mark.parametrize("case", range(40))
def test_circles_against_exact(case):
    q = RNG.uniform(-np.pi, np.pi, 2)
    x, y, r = RNG.uniform(-3, 3), RNG.uniform(-3, 3), RNG.uniform(0, 1.5)
    radius = RNG.choice([0.0, 0.1])
    scene = Scene(circles=[(x, y, r)], link_radius=radius, self_collision=False)
    got = planarik.clearance(LENGTHS, q, scene)
    c = exact((x, y))
    expected = [sqrt(point_segment2(c, a, b)) - r - radius for a, b in links(LENGTHS, q)]
    assert abs(float(got.distance) - float(min(expected))) <= TOL
    assert (int(got.kind), int(got.link), int(got.other)) == (0, int(np.argmin(expected)), 0)


def star(k, centre, rng):
    """A simple polygon (star-shaped about centre, so possibly not convex), clockwise or not:
    vertices in angular order with every gap under pi (a wider gap may cross the ring)."""
    angles = (np.arange(k) + rng.uniform(0, 0.4, k)) * (2 * np.pi / k)
    radii = rng.uniform(0.3, 2.0, k)
    ring = [(centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)) for r, t in zip(radii, angles)]
    return ring[::-1] if rng.random() < 0.5 else ring


@pytest.mark.parametrize("case", range(30))
def test_polygons_against_mpmath(case):
    q = RNG.uniform(-np.pi, np.pi, 2)
    ring = star(int(RNG.integers(3, 8)), RNG.uniform(-2, 2, 2), RNG)
    scene = Scene(polygons=[ring], self_collision=False)
    got = planarik.clearance(LENGTHS, q, scene)
    ring = [exact(v) for v in ring]
    expected = [segment_polygon(a, b, ring) for a, b in links(LENGTHS, q)]
    PENETRATING.append(min(expected) < 0)
    assert abs(float(got.distance) - float(min(expected))) <= TOL


PENETRATING: list[bool] = []


def test_the_polygon_cases_include_penetration():
    # Runs after them (pytest keeps file order): the depth branch was exercised, both ways.
    assert 3 <= sum(PENETRATING) <= len(PENETRATING) - 3


def test_degenerate_contacts_are_exact():
    # Link 0 along the x-axis from (0, 0) to (2, 0), link 1 up to (2, 1.5).
    q = np.array([0.0, np.pi / 2])
    q[1] = np.pi / 2
    touching = Scene(circles=[(1.0, -1.0, 1.0)], self_collision=False)
    assert planarik.clearance(LENGTHS, q, touching).distance == 0.0
    # A square whose top edge holds link 0 (collinear overlap): touching, not inside.
    square = [(0.5, 0.0), (1.5, 0.0), (1.5, -1.0), (0.5, -1.0)]
    got = planarik.clearance(LENGTHS, np.array([0.0, -np.pi / 2]), Scene(polygons=[square]))
    assert got.distance == 0.0 and (got.kind, got.other) == (0, 0)
    # A parallel edge 0.25 below: exactly 0.25; crossing the square's middle: -0.5.
    below = [(v[0], v[1] - 0.25) for v in square]
    assert planarik.clearance(LENGTHS, [0.0, -np.pi / 2], Scene(polygons=[below])).distance == 0.25
    across = [(v[0], v[1] + 0.5) for v in square]
    assert planarik.clearance(LENGTHS, [0.0, -np.pi / 2], Scene(polygons=[across])).distance == -0.5


def test_a_folded_arm_crosses_itself():
    # Unit links: (0,0) (1,0) (1,1), back at 225 degrees, then along x across link 1.
    lengths = np.ones(4)
    q = np.array([0.0, np.pi / 2, 5 * np.pi / 4, 0.0])
    got = planarik.PlanarArm(lengths).clearance(q, Scene(link_radius=0.05))
    segs = links(lengths, q)
    expected = segment_segment(*segs[1], *segs[3]) - Fraction(1, 10)
    assert (got.kind, got.link, got.other) == (planarik.KIND_LINK, 1, 3)
    assert got.distance < 0 and abs(float(got.distance) - float(expected)) <= TOL
    clear = planarik.clearance(lengths, q, Scene(self_collision=False))
    assert np.isinf(clear.distance) and (clear.kind, clear.link, clear.other) == (-1, -1, -1)


@pytest.mark.parametrize(
    ("kwargs", "arg", "index"),
    [
        ({"circles": [(0, 0, 1), (1, 2, -0.5)]}, "scene.circles", (1, 2)),
        ({"circles": [(0, 0, 1), (1, np.nan, 1)]}, "scene.circles", (1, 1)),
        (
            {"polygons": [[(0, 0), (1, 0), (0, 1)], [(0, 0), (1, 1), (1, 0), (0, 1)]]},
            "scene.polygons",
            (1, 2),
        ),
        ({"polygons": [[(0, 0), (1, 0), (1, 0), (0, 1)]]}, "scene.polygons", (0, 1)),
        ({"polygons": [[(0, 0), (1, 0), (0, np.inf)]]}, "scene.polygons", (0, 2)),
        ({"polygons": [[(0, 0), (1, 0)]]}, "scene.polygons", (0,)),
        ({"link_radius": [0.1, -0.1]}, "scene.link_radius", (1,)),
        ({"clearance": -1.0}, "scene.clearance", None),
    ],
)
def test_bad_scenes_are_refused_naming_obstacle_and_vertex(kwargs, arg, index):
    with pytest.raises(planarik.InvalidInputError) as raised:
        Scene(**kwargs)
    assert raised.value.arg == arg and raised.value.index == index


def test_link_radius_is_checked_against_the_arm():
    with pytest.raises(planarik.InvalidInputError, match="link_radius"):
        planarik.clearance([1.0, 1.0, 1.0], np.zeros(3), Scene(link_radius=[0.1, 0.1]))


def test_value_semantics():
    a = Scene(circles=[(1, 2, 0.5)], polygons=[[(0, 0), (1, 0), (0, 1)]], link_radius=0.1)
    b = Scene(
        circles=np.array([[1.0, 2.0, 0.5]]), polygons=[[(0, 0), (1, 0), (0, 1)]], link_radius=0.1
    )
    assert a == b and hash(a) == hash(b) and a != Scene()
    assert pickle.loads(pickle.dumps(a)) == a
    assert eval(repr(a), {"Scene": Scene}) == a
    assert a.circles == ((1.0, 2.0, 0.5),) and a.link_radius == 0.1 and a.self_collision


def test_batches_are_the_same_bits_on_any_number_of_threads():
    lengths = np.array([1.0, 0.8, 0.9, 0.7, 1.1, 0.6])
    q = RNG.uniform(-np.pi, np.pi, (3, 4000, 6))
    scene = Scene(
        circles=[(1, 1, 0.3), (-1, 0.5, 0.2)],
        polygons=[star(6, (0.5, -1.5), RNG)],
        link_radius=0.05,
    )
    one = planarik.clearance(lengths, q, scene, threads=1)
    two = planarik.clearance(lengths, q, scene, threads=2)
    assert one.distance.shape == (3, 4000)
    for field in ("distance", "kind", "link", "other"):
        assert np.array_equal(getattr(one, field), getattr(two, field))
    row = planarik.clearance(lengths, q[1, 7], scene)
    assert row.distance == one.distance[1, 7] and row.other == one.other[1, 7]
