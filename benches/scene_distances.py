"""Signed distances between an arm's link capsules and a :class:`planarik.Scene`, in NumPy.

The benchmarks' independent twin of ``planarik.clearance`` (written from the definitions in
``python/planarik/scene.py``, not from the core's code), vectorised over poses: the SLSQP
baseline's inequality constraints and the generators' and tests' checks.

Definitions: a capsule's distance is its segment's minus the link radius; a segment's distance
to an obstacle is the least signed distance of its points (negative inside); two links'
segments are at the least of the four endpoint-to-segment distances, negated when they cross.
The deepest point of a segment inside a polygon is found among closed-form candidates: the
distance to the boundary is the least of the distances to the vertices and to the edges' lines
(each where its foot falls on the edge), all convex along the segment, so its maximum there is
at an end of the segment or where two of them are equal (solved exactly, a linear or quadratic
equation in the segment's parameter). Every candidate is then measured directly.
"""

from __future__ import annotations

import numpy as np


def joint_points(lengths, q):
    """(..., n + 1, 2) joint points of link angles ``q`` (..., n), the base ``(0, 0)`` first."""
    q = np.asarray(q, dtype=np.float64)
    steps = np.stack([lengths * np.cos(q), lengths * np.sin(q)], axis=-1)
    zero = np.zeros((*q.shape[:-1], 1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def _dot(u, v):
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1]


def _cross(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def point_segment(p, u, w):
    """Distance from points ``p`` to segments ``uw`` (broadcast, last axis the coordinates)."""
    e = w - u
    length2 = _dot(e, e)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(length2 > 0.0, _dot(p - u, e) / length2, 0.0)
    s = np.clip(s, 0.0, 1.0)
    gap = p - u - s[..., None] * e
    return np.hypot(gap[..., 0], gap[..., 1])


def segments_cross(a, b, c, d):
    """Whether segments ``ab`` and ``cd`` cross properly (each one's ends strictly on either
    side of the other's line); touching is measure zero on the benchmarks' random poses."""
    ab, cd = b - a, d - c
    one = _cross(ab, c - a) * _cross(ab, d - a)
    two = _cross(cd, a - c) * _cross(cd, b - c)
    return (one < 0.0) & (two < 0.0)


def segment_segment(a, b, c, d):
    """Signed distance of segments ``ab`` and ``cd``: the least endpoint-to-segment distance,
    negative when they cross."""
    nearest = np.minimum(
        np.minimum(point_segment(a, c, d), point_segment(b, c, d)),
        np.minimum(point_segment(c, a, b), point_segment(d, a, b)),
    )
    return np.where(segments_cross(a, b, c, d), -nearest, nearest)


def _inside(p, ring):
    """Whether points ``p`` (..., C, 2) are inside the polygons ``ring`` (..., m, 2), by the
    parity of the crossings of a ray towards +x."""
    u = ring[..., None, :, :]  # (..., 1, m, 2) against the points' (..., C, 1, 2)
    w = np.roll(ring, -1, axis=-2)[..., None, :, :]
    p = p[..., :, None, :]
    straddles = (u[..., 1] > p[..., 1]) != (w[..., 1] > p[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        x = u[..., 0] + (p[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0]) / (w[..., 1] - u[..., 1])
    return np.count_nonzero(straddles & (x > p[..., 0]), axis=-1) % 2 == 1


def _boundary_distance(p, ring):
    """Distance from points ``p`` (..., C, 2) to the boundary of polygons ``ring`` (..., m, 2)."""
    u = ring[..., None, :, :]
    w = np.roll(ring, -1, axis=-2)[..., None, :, :]
    return point_segment(p[..., :, None, :], u, w).min(axis=-1)


def _depth_candidates(a, b, ring):
    """(..., C) parameters ``t`` in [0, 1] of the points of segments ``a + t (b - a)`` (..., 2)
    where the distance to the boundary of ``ring`` (..., m, 2) may be largest: both ends, and
    where two of the vertex and edge-line distances are equal (the lines taken whole, beyond
    their edges: a superset of the candidates, each measured afterwards)."""
    d = (b - a)[..., None, None, :]  # against the pairs (i, j) of features: (..., m, m, 2)
    a_ = a[..., None, None, :]
    vi, vj = ring[..., :, None, :], ring[..., None, :, :]
    edge = np.roll(ring, -1, axis=-2) - ring
    normal = np.stack([-edge[..., 1], edge[..., 0]], axis=-1)
    normal = normal / np.hypot(normal[..., 0], normal[..., 1])[..., None]
    offset = _dot(normal, ring)  # edge line j: normal_j . p = offset_j
    ni, nj = normal[..., :, None, :], normal[..., None, :, :]
    ci, cj = offset[..., :, None], offset[..., None, :]
    found = [np.zeros(a.shape[:-1] + (1,)), np.ones(a.shape[:-1] + (1,))]
    with np.errstate(invalid="ignore", divide="ignore"):
        # Vertices i and j: |p - v_i|^2 = |p - v_j|^2 is linear in p.
        dv = vj - vi
        found.append((_dot(vj, vj) - _dot(vi, vi) - 2 * _dot(a_, dv)) / (2 * _dot(d, dv)))
        # Edge lines i and j: normal_i . p - offset_i = +-(normal_j . p - offset_j).
        for sign in (1.0, -1.0):
            n = ni - sign * nj
            found.append((ci - sign * cj - _dot(n, a_)) / _dot(n, d))
        # Vertex i and edge line j: |p - v_i|^2 = (normal_j . p - offset_j)^2, a quadratic
        # A t^2 + B t + C with A = (d . tangent_j)^2 >= 0.
        g = a_ - vi
        h = _dot(nj, a_) - cj
        nd = _dot(nj, d)
        qa = _dot(d, d) - nd**2
        qb = 2.0 * (_dot(d, g) - h * nd)
        qc = _dot(g, g) - h**2
        root = np.sqrt(np.maximum(qb**2 - 4.0 * qa * qc, 0.0))  # a double root may round < 0
        big = -0.5 * (qb + np.copysign(root, qb))  # the stable pair of roots
        found += [big / qa, qc / big, -qc / qb]  # the last: A = 0, a linear equation
    t = np.concatenate([f.reshape(*a.shape[:-1], -1) for f in found], axis=-1)
    return np.clip(np.where(np.isfinite(t), t, 0.0), 0.0, 1.0)


def segment_polygon(a, b, ring):
    """Signed distance of segments ``ab`` (..., 2) to polygons ``ring`` (..., m, 2): minus the
    depth of the deepest point inside, else the least distance to an edge. The depth is
    searched for only where the segment enters the polygon (one end inside, or an edge
    crossed), which few do."""
    shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1], ring.shape[:-2])
    a, b = np.broadcast_to(a, (*shape, 2)), np.broadcast_to(b, (*shape, 2))
    ring = np.broadcast_to(ring, (*shape, *ring.shape[-2:]))
    edges = segment_segment(a[..., None, :], b[..., None, :], ring, np.roll(ring, -1, axis=-2))
    outside = edges.min(axis=-1)
    enters = (outside < 0.0) | _inside(a[..., None, :], ring)[..., 0]
    signed = np.maximum(outside, 0.0)
    if enters.any():
        a, b, ring = a[enters], b[enters], ring[enters]
        t = _depth_candidates(a, b, ring)
        p = a[..., None, :] + t[..., None] * (b - a)[..., None, :]
        depth = np.where(_inside(p, ring), _boundary_distance(p, ring), 0.0).max(axis=-1)
        signed[enters] = -depth
    return signed


def link_radii(scene, n):
    """(n,) each link's capsule radius."""
    return np.broadcast_to(np.asarray(scene.link_radius, dtype=np.float64), (n,))


def obstacle_distances(lengths, q, scene):
    """(..., n, K) signed distance of each link's capsule to each obstacle, circles first.
    Polygons with the same number of vertices are measured together."""
    points = joint_points(lengths, q)
    a, b = points[..., :-1, None, :], points[..., 1:, None, :]  # (..., n, 1, 2)
    circles = np.asarray(scene.circles, dtype=np.float64).reshape(-1, 3)
    out = np.empty((*points.shape[:-2], len(lengths), len(circles) + len(scene.polygons)))
    out[..., : len(circles)] = point_segment(circles[:, :2], a, b) - circles[:, 2]
    sizes = np.array([len(ring) for ring in scene.polygons], dtype=int)
    for m in np.unique(sizes):
        which = np.flatnonzero(sizes == m)
        rings = np.array([scene.polygons[k] for k in which], dtype=np.float64)  # (G, m, 2)
        out[..., len(circles) + which] = segment_polygon(a, b, rings)
    return out - link_radii(scene, len(lengths))[:, None]


def link_pairs(n):
    """``(i, j)`` index arrays of the link pairs that are not neighbours, ``i < j``, in order."""
    i, j = np.triu_indices(n, k=2)
    return i, j


def pair_distances(lengths, q, scene):
    """(..., P) signed distance of the capsules of each pair of :func:`link_pairs` (none without
    ``self_collision``)."""
    n = len(lengths)
    i, j = link_pairs(n) if scene.self_collision else (np.zeros(0, int), np.zeros(0, int))
    points = joint_points(lengths, q)
    radii = link_radii(scene, n)
    gap = segment_segment(
        points[..., i, :], points[..., i + 1, :], points[..., j, :], points[..., j + 1, :]
    )
    return gap - radii[i] - radii[j]


def all_distances(lengths, q, scene):
    """(..., n K + P) every distance a scene constrains: link-obstacle (link-major), then pairs."""
    q = np.asarray(q, dtype=np.float64)
    obstacles = obstacle_distances(lengths, q, scene).reshape(*q.shape[:-1], -1)
    return np.concatenate([obstacles, pair_distances(lengths, q, scene)], axis=-1)


def least_distance(lengths, q, scene):
    """(...) the least of :func:`all_distances`, ``inf`` when there is nothing to measure: what
    ``planarik.clearance(lengths, q, scene).distance`` reports."""
    every = all_distances(lengths, q, scene)
    if every.shape[-1] == 0:
        return np.full(every.shape[:-1], np.inf)
    return every.min(axis=-1)
