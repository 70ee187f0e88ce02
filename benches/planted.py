"""Scenes with a planted answer, for the obstacle benchmarks: every target has a collision-free
pose by construction, so a solver that reports none has missed it.

- :func:`planted_scene`: a random pose ``q_clear``, its end effector as the target, obstacles
  around it (each at least ``clearance + MARGIN`` clear of its capsules), some of them across
  the pose the plain sweep returns from straight (``solve_batch(lengths, zeros, target)``, what
  a user gets without ``scene=``), so that pose collides.
- :func:`planted_path`: a smooth collision-free joint motion (a few low-frequency sinusoids in
  the joint angles), obstacles clear of every pose of it and of the straight motions between
  consecutive poses (sampled at :data:`SUBSTEPS` per step), some across the plain "previous"
  plan of its end-effector path.

The arms have unit links (every length 1). Half the obstacles (every other one placed) are
circles, half polygons: triangles, rectangles (convex) and darts (non-convex quads), each
star-shaped about its centre. Everything is drawn from the given ``numpy.random.Generator``:
the same seed gives the same scene. Placement is checked with :mod:`scene_distances` (NumPy)
and confirmed with ``planarik.clearance``.
"""

from __future__ import annotations

import numpy as np
import scene_distances as sd

import planarik

#: How much farther than ``clearance`` every obstacle keeps from the planted poses.
MARGIN = 0.05
#: Joint angles theta_2..n of a planted pose are uniform in +-SPREAD rad (theta_1 anywhere):
#: curled enough to be interesting, rarely self-crossing (about 1 in 10 at n = 20 is redrawn).
SPREAD = 1.2
#: Obstacle sizes (circle radius, polygon circumradius), arm units.
SIZE = (0.1, 0.4)
#: Straight motions between consecutive path poses are checked at this many points per step.
SUBSTEPS = 8
#: Of ``obstacles``, this share (at least one) is placed across the plain answer.
ACROSS = 0.25
#: How far from a link an obstacle's centre is put: across it, or around the planted pose.
ACROSS_AWAY = (0.01, 0.03)
AROUND_AWAY = (0.2, 1.0)
ATTEMPTS = 200


def _segments(lengths, q):
    """``(a, b)`` (S, 2) each: the link segments of poses ``q`` (..., n), all together."""
    points = sd.joint_points(lengths, q).reshape(-1, len(lengths) + 1, 2)
    return points[:, :-1].reshape(-1, 2), points[:, 1:].reshape(-1, 2)


def _free(points, segments, keep):
    """(P,) the largest obstacle size centred at each point that stays ``keep`` clear of every
    segment (a capsule's radius is part of ``keep``)."""
    a, b = segments
    return sd.point_segment(points[:, None, :], a[None], b[None]).min(axis=1) - keep


def _polygon(rng, centre, size):
    """A triangle, rectangle or dart of circumradius ``size`` about ``centre``, turned at
    random; each is star-shaped about ``centre``, which is inside it."""
    kind = rng.integers(3)
    if kind == 0:  # a triangle: vertex gaps under pi keep the centre inside
        angles = np.arange(3) * (2 * np.pi / 3) + rng.uniform(-0.35, 0.35, 3)
        radii = size * rng.uniform(0.6, 1.0, 3)
    elif kind == 1:  # a rectangle of half-diagonal ``size``
        half = rng.uniform(0.3, 1.27)
        angles = np.array([half, np.pi - half, np.pi + half, -half])
        radii = np.full(4, size)
    else:  # a dart: one reflex vertex pulled towards the centre
        angles = np.radians([0.0, 150.0, 180.0, 210.0])
        radii = size * np.array([1.0, 1.0, 0.3, 1.0])
    turn = rng.uniform(-np.pi, np.pi)
    ring = centre + radii[:, None] * np.stack([np.cos(angles + turn), np.sin(angles + turn)], 1)
    return [tuple(v) for v in ring]


def _place(rng, count, candidates, clear_of, keep, first_circle):
    """``(circles, polygons)``: ``count`` obstacles centred at points drawn from ``candidates``
    (P, 2) whose free size (:func:`_free` against ``clear_of``) reaches ``SIZE[0]``, each on a
    different point, circles and polygons alternating from ``first_circle``; None if there are
    too few such points."""
    free = _free(candidates, clear_of, keep)
    ok = np.flatnonzero(free >= SIZE[0])
    if len(ok) < count:
        return None
    chosen = rng.choice(ok, count, replace=False)
    # A hair inside the free size, so that rounding cannot bring one closer than ``keep``.
    sizes = np.minimum(rng.uniform(*SIZE, count), free[chosen] - 1e-9)
    circles, polygons = [], []
    for k, (i, size) in enumerate(zip(chosen, sizes)):
        if (k % 2 == 0) == first_circle:
            circles.append((candidates[i, 0], candidates[i, 1], size))
        else:
            polygons.append(_polygon(rng, candidates[i], size))
    return circles, polygons


def _near_links(rng, lengths, poses, count, away):
    """(count, 2) points near the links of random poses of ``poses`` (M, n): a point of a
    link away from its joints, moved ``away = (least, most)`` in a random direction."""
    points = sd.joint_points(lengths, poses[rng.integers(len(poses), size=count)])
    link = rng.integers(len(lengths), size=count)
    t = rng.uniform(0.1, 0.9, count)[:, None]
    rows = np.arange(count)
    on = points[rows, link] + t * (points[rows, link + 1] - points[rows, link])
    turn = rng.uniform(-np.pi, np.pi, count)
    return on + rng.uniform(*away, count)[:, None] * np.stack([np.cos(turn), np.sin(turn)], 1)


def _self_clear(lengths, q, link_radius, keep):
    """Whether every pose of ``q`` (..., n) keeps its non-neighbour links ``keep`` apart."""
    alone = planarik.Scene(link_radius=link_radius, self_collision=True)
    return bool((planarik.clearance(lengths, q, alone).distance >= keep).all())


def _obstacles(rng, lengths, obstacles, clear_of_poses, blocked_poses, link_radius, clearance):
    """The scene: obstacles clear of ``clear_of_poses`` (by ``clearance + MARGIN``), a share of
    them across ``blocked_poses``; None when there is no room."""
    across = max(1, round(ACROSS * obstacles)) if obstacles else 0
    segments = _segments(lengths, clear_of_poses)
    keep = float(np.max(link_radius)) + clearance + MARGIN  # the widest capsule, to be safe
    # Across: a hair off the blocked links (an obstacle centred exactly on a link puts its
    # distance at a kink, a zero gradient, for no reason); the first is a circle, of radius at
    # least SIZE[0] > ACROSS_AWAY[1], so it always holds the link.
    on = _near_links(rng, lengths, blocked_poses, 200, ACROSS_AWAY)
    first = _place(rng, across, on, segments, keep, first_circle=True)
    near = _near_links(rng, lengths, clear_of_poses, 200, AROUND_AWAY)
    rest = _place(rng, obstacles - across, near, segments, keep, first_circle=across % 2 == 0)
    if first is None or rest is None:
        return None
    return planarik.Scene(
        circles=first[0] + rest[0],
        polygons=first[1] + rest[1],
        link_radius=link_radius,
        clearance=clearance,
    )


def _confirmed(lengths, clear_of_poses, scene):
    """Whether ``planarik.clearance`` agrees that the planted poses keep ``clearance + MARGIN``
    from every obstacle (and ``clearance`` between their own links)."""
    apart = planarik.Scene(
        circles=scene.circles,
        polygons=scene.polygons,
        link_radius=scene.link_radius,
        self_collision=False,
    )
    near = planarik.clearance(lengths, clear_of_poses, apart).distance
    whole = planarik.clearance(lengths, clear_of_poses, scene).distance
    return bool((near >= scene.clearance + MARGIN).all() and (whole >= scene.clearance).all())


def planted_scene(rng, n, obstacles=8, link_radius=0.0, clearance=0.0):
    """``(lengths (n,), q_clear (n,), target (2,), scene)``: unit links, a pose ``q_clear``
    clear of the scene's obstacles and of itself, its end effector, and a scene in which the
    plain sweep's answer from straight collides."""
    lengths = np.ones(n)
    for _ in range(ATTEMPTS):
        theta = np.r_[rng.uniform(-np.pi, np.pi), rng.uniform(-SPREAD, SPREAD, n - 1)]
        q_clear = np.cumsum(theta)
        if not _self_clear(lengths, q_clear, link_radius, clearance + MARGIN):
            continue
        target = sd.joint_points(lengths, q_clear)[-1]
        plain = planarik.solve_batch(lengths, np.zeros(n), target[None]).link_angles
        scene = _obstacles(rng, lengths, obstacles, q_clear[None], plain, link_radius, clearance)
        if scene is None:
            continue
        blocked = planarik.clearance(lengths, plain[0], scene).distance < clearance
        if _confirmed(lengths, q_clear[None], scene) and blocked:
            return lengths, q_clear, target, scene
    raise RuntimeError(f"no planted scene for n={n} in {ATTEMPTS} attempts")


def smooth_motion(rng, n, points):
    """(points, n) link angles of a random smooth joint motion: each joint angle is a constant
    plus two sinusoids of 1/2 and 1 period over the motion with random phases and amplitudes up
    to 0.4 and 0.2 rad."""
    s = np.linspace(0.0, 1.0, points)[:, None]
    centre = np.r_[rng.uniform(-np.pi, np.pi), rng.uniform(-SPREAD, SPREAD, n - 1)]
    theta = centre + sum(
        rng.uniform(-amp, amp, n) * np.sin(np.pi * f * s + rng.uniform(-np.pi, np.pi, n))
        for f, amp in ((1, 0.4), (2, 0.2))
    )
    return np.cumsum(theta, axis=1)


def densely(q_motion, substeps=SUBSTEPS):
    """(substeps (M - 1) + 1, n) the straight motions in link angles between consecutive poses,
    sampled ``substeps`` per step (the poses themselves included)."""
    s = np.arange(substeps)[:, None, None] / substeps
    inner = q_motion[:-1] + s * (q_motion[1:] - q_motion[:-1])  # (substeps, M - 1, n)
    return np.concatenate([inner.transpose(1, 0, 2).reshape(-1, q_motion.shape[1]), q_motion[-1:]])


def planted_path(rng, n, points=50, obstacles=8):
    """``(lengths (n,), q_motion (M, n), path (M, 2), scene)``: unit links, a smooth motion
    clear of the scene (every pose and, sampled, every straight step between), its end
    effectors, and a scene some of whose obstacles lie across the plain "previous" plan."""
    lengths = np.ones(n)
    for _ in range(ATTEMPTS):
        q_motion = smooth_motion(rng, n, points)
        dense = densely(q_motion)
        if not _self_clear(lengths, dense, 0.0, MARGIN):
            continue
        path = sd.joint_points(lengths, q_motion)[:, -1]
        plain = planarik.plan_batch(lengths, q_motion[0], path, seeding="previous").link_angles[0]
        scene = _obstacles(rng, lengths, obstacles, dense, plain, 0.0, 0.0)
        if scene is None:
            continue
        if _confirmed(lengths, dense, scene):
            return lengths, q_motion, path, scene
    raise RuntimeError(f"no planted path for n={n} in {ATTEMPTS} attempts")


#: The capsule settings benchmark scenes alternate between: ``(link_radius, clearance)``.
CAPSULES = ((0.0, 0.0), (0.05, 0.02))


def scene_cases(n, count, seed):
    """``count`` :func:`planted_scene` cases of ``n`` links from ``seed``, alternating
    :data:`CAPSULES` (bare segments, then capsules of radius 0.05 kept 0.02 apart)."""
    rng = np.random.default_rng(seed)
    return [
        planted_scene(rng, n, link_radius=CAPSULES[k % 2][0], clearance=CAPSULES[k % 2][1])
        for k in range(count)
    ]


def path_cases(n, count, seed, points=50):
    """``count`` :func:`planted_path` cases of ``n`` links and ``points`` points from ``seed``."""
    rng = np.random.default_rng(seed)
    return [planted_path(rng, n, points) for _ in range(count)]
