"""Exact distances between segments, points, circles and polygons, shared by the scene tests.

Coordinates are Fractions (``exact`` turns a float pair into one), so every comparison and
squared distance is exact; square roots are taken in mpmath at the precision its caller sets
(40 digits in these tests). The depth of a segment inside a polygon is a maximisation, done on
a grid and refined by golden sections. ``chain_points`` is an arm's forward kinematics from
``math.cos`` and ``math.sin`` of the link angles, summed exactly, ``end_effector_error`` the
end effector's miss in mpmath, and ``scene_distance`` the nearest a pose comes to a scene, as
planarik defines it (see ``planarik.scene``), computed here without planarik.

``scene_with_clear_poses`` is not a reference but the inputs the solving and transition tests
share: a scene and random poses clear of it.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np

import planarik


def sub(u, v):
    return (u[0] - v[0], u[1] - v[1])


def cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def dot(u, v):
    return u[0] * v[0] + u[1] * v[1]


def exact(p):
    return (Fraction(p[0]), Fraction(p[1]))


def point_segment2(p, a, b):
    """Squared distance from p to segment ab, exactly."""
    d, w = sub(b, a), sub(p, a)
    length2 = dot(d, d)
    t = min(max(dot(w, d) / length2, 0), 1) if length2 else Fraction(0)
    e = (w[0] - t * d[0], w[1] - t * d[1])
    return dot(e, e)


def meets(a, b, c, d):
    def sign(x):
        return (x > 0) - (x < 0)

    def on(u, v, p):
        return all(min(u[i], v[i]) <= p[i] <= max(u[i], v[i]) for i in range(2))

    o = [sign(cross(sub(b, a), sub(p, a))) for p in (c, d)]
    o += [sign(cross(sub(d, c), sub(p, c))) for p in (a, b)]
    if o[0] * o[1] < 0 and o[2] * o[3] < 0:
        return True
    pts = [(a, b, c), (a, b, d), (c, d, a), (c, d, b)]
    return any(oi == 0 and on(*t) for oi, t in zip(o, pts))


def sqrt(x):
    return mpmath.sqrt(mpmath.mpf(x.numerator) / x.denominator)


def segment_segment(a, b, c, d):
    nearest = min(point_segment2(a, c, d), point_segment2(b, c, d))
    nearest = min(nearest, point_segment2(c, a, b), point_segment2(d, a, b))
    return -sqrt(nearest) if meets(a, b, c, d) else sqrt(nearest)


def inside(ring, p):
    """Crossing number, exactly (p not on the boundary in these cases, measure zero)."""
    crossings = 0
    for u, v in zip(ring, ring[1:] + ring[:1]):
        if (u[1] > p[1]) != (v[1] > p[1]):
            x = u[0] + (p[1] - u[1]) * (v[0] - u[0]) / (v[1] - u[1])
            crossings += x > p[0]
    return crossings % 2 == 1


def signed_to_polygon(ring, p):
    to_boundary = min(point_segment2(p, u, v) for u, v in zip(ring, ring[1:] + ring[:1]))
    return -sqrt(to_boundary) if inside(ring, p) else sqrt(to_boundary)


def segment_polygon(a, b, ring):
    """The least signed distance of a point of ab: a grid of 400, then golden sections."""

    def f(t):
        t = Fraction(t)
        return signed_to_polygon(ring, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))

    grid = [Fraction(k, 400) for k in range(401)]
    k = min(range(401), key=lambda i: f(grid[i]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, 400)]
    phi = (mpmath.sqrt(5) - 1) / 2
    lo, hi = mpmath.mpf(lo.numerator) / lo.denominator, mpmath.mpf(hi.numerator) / hi.denominator
    for _ in range(120):
        m1, m2 = hi - phi * (hi - lo), lo + phi * (hi - lo)
        if f(Fraction(str(m1))) < f(Fraction(str(m2))):
            hi = m2
        else:
            lo = m1
    return min(f(Fraction(str(lo))), f(grid[0]), f(grid[400]))


def segment_to_polygon(a, b, ring):
    """segment_polygon, exactly where ab stays outside the ring: then the nearest points are an
    end of ab and an edge, or a vertex and ab, which segment_segment finds; the maximisation
    only for a segment that enters the ring."""
    ring_edges = list(zip(ring, ring[1:] + ring[:1]))
    if inside(ring, a) or any(meets(a, b, u, v) for u, v in ring_edges):
        return segment_polygon(a, b, ring)
    return min(segment_segment(a, b, u, v) for u, v in ring_edges)


def chain_points(lengths, q):
    """Joint points of link angles q, base first: math.cos and math.sin of each angle, times
    its length, summed exactly."""
    points = [(Fraction(0), Fraction(0))]
    for length, angle in zip(lengths, q):
        x, y = points[-1]
        step = exact((float(length) * math.cos(angle), float(length) * math.sin(angle)))
        points.append((x + step[0], y + step[1]))
    return points


def end_effector_error(lengths, q, target):
    """|FK(q) - target| in mpmath (at its caller's precision): the end effector's miss."""
    terms = [(mpmath.mpf(float(length)), mpmath.mpf(float(a))) for length, a in zip(lengths, q)]
    x = mpmath.fsum(length * mpmath.cos(a) for length, a in terms)
    y = mpmath.fsum(length * mpmath.sin(a) for length, a in terms)
    return mpmath.hypot(x - target[0], y - target[1])


def wrapped(angles):
    """angles (an array) in (-pi, pi], by math.remainder."""
    w = np.array([math.remainder(x, 2 * math.pi) for x in np.ravel(angles)])
    return np.where(w <= -math.pi, w + 2 * math.pi, w).reshape(np.shape(angles))


def scene_distance(lengths, q, scene):
    """(distance, kind, link, other) of pose q against scene, as planarik.Clearance reports
    them (kind 0 an obstacle, 1 a link pair; the first found on ties): each link's capsule
    against the circles then the polygons, in link order, then every non-neighbouring pair."""
    points = chain_points(lengths, q)
    n = len(lengths)
    radius = scene.link_radius  # one number, or a tuple of one per link
    radii = [Fraction(r) for r in radius] if isinstance(radius, tuple) else [Fraction(radius)]
    radii = radii * n if len(radii) == 1 else radii
    rings = [[exact(v) for v in polygon] for polygon in scene.polygons]
    best = (mpmath.inf, -1, -1, -1)
    for k in range(n):
        a, b = points[k], points[k + 1]
        for i, (x, y, r) in enumerate(scene.circles):
            d = sqrt(point_segment2(exact((x, y)), a, b)) - Fraction(r) - radii[k]
            best = min(best, (d, 0, k, i), key=lambda t: t[0])
        for p, ring in enumerate(rings):
            d = segment_to_polygon(a, b, ring) - radii[k]
            best = min(best, (d, 0, k, len(scene.circles) + p), key=lambda t: t[0])
    if scene.self_collision:
        for i in range(n):
            for j in range(i + 2, n):
                d = segment_segment(*points[i : i + 2], *points[j : j + 2]) - radii[i] - radii[j]
                best = min(best, (d, 1, i, j), key=lambda t: t[0])
    return best


def crossing_pairs(lengths, q):
    """The non-neighbouring link pairs (i, j) of pose q whose segments meet, exactly."""
    points = chain_points(lengths, q)
    n = len(lengths)
    return [
        (i, j)
        for i in range(n)
        for j in range(i + 2, n)
        if meets(*points[i : i + 2], *points[j : j + 2])
    ]


def scene_with_clear_poses(rng, n, count):
    """4 random circles and 2 fixed polygons about an arm of n unit links, and `count` random
    poses clear of them: inputs, chosen with planarik.clearance (what is checked is elsewhere)."""
    circles = [(*rng.uniform(-3, 3, 2), rng.uniform(0.2, 0.5)) for _ in range(4)]
    triangle, quad = [(2.0, -1.0), (3.0, -1.0), (2.5, 0.0)], [(-1, 2), (0, 2.5), (-1.5, 3), (-2, 1)]
    scene = planarik.Scene(
        circles=circles, polygons=[triangle, quad], link_radius=0.04, clearance=0.01
    )
    q = rng.uniform(-np.pi, np.pi, (10 * count, n))
    q = q[planarik.clearance(np.ones(n), q, scene).distance >= scene.clearance][:count]
    assert len(q) == count
    return scene, q
