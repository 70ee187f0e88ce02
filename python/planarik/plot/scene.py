"""Drawing a :class:`planarik.Scene`: its obstacles, an arm's links as capsules of the scene's
link radius, and the marks on a pose that collides (nearer than ``scene.clearance`` to an
obstacle or to itself, as :func:`planarik.clearance` measures it).

Every function here draws nothing for ``scene=None``, so a plot without a scene is what it was.
Legend entries count links and obstacles from 1, as the joint-angle panels count joints (a
:class:`planarik.Clearance` counts from 0); obstacles are numbered circles first, then polygons.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..scene import KIND_LINK, KIND_OBSTACLE, Scene, clearance
from ._draw import BAD_COLOR, draw_arm

ARM_ZORDER = 2  # matplotlib's default for lines, which draw_arm draws
OBSTACLE_ZORDER = ARM_ZORDER - 1  # the arm shows over what it passes
MARK_ZORDER = ARM_ZORDER + 1  # a collision shows over the arm
OBSTACLE_FACE, OBSTACLE_EDGE = "0.82", "0.55"  # muted greys
MARK_STYLE = dict(linestyle="none", marker="x", color=BAD_COLOR, ms=10, mew=2.5, zorder=MARK_ZORDER)

#: Points along each half circle of a capsule's outline, 11.25 degrees apart: smooth at any size
#: a figure shows a link.
_ARC_POINTS = 17


class Collision(NamedTuple):
    """A drawn pose that collides: its row among the poses, and what :func:`clearance` found
    nearest (``kind``, ``link``, ``other`` as in :class:`planarik.Clearance`)."""

    row: int
    kind: int
    link: int
    other: int


def chosen_scene(scene, plan=None):
    """``scene`` once checked, or for None the plan's own (``plan.scene``; None when it was
    planned without one, so the figure is as before)."""
    if scene is None:
        return getattr(plan, "scene", None)
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a planarik.Scene or None, got {type(scene).__name__}")
    return scene


def collisions(lengths, q, scene):
    """The poses among link angles ``q`` ``(k, n)`` nearer to ``scene`` than its clearance.

    Asked before anything is drawn: the core checks the scene against the arm (a link radius
    per link must have ``n``) and refuses it naming ``scene.link_radius``."""
    if scene is None:
        return []
    near = clearance(lengths, np.asarray(q, dtype=np.float64), scene)
    rows = np.flatnonzero(near.distance < scene.clearance)  # inf (nothing near) never is
    return [
        Collision(int(r), int(near.kind[r]), int(near.link[r]), int(near.other[r])) for r in rows
    ]


def draw_scene(ax, scene):
    """The obstacles, filled grey one zorder below the arm; returns their patches in the
    scene's numbering (circles, then polygons)."""
    if scene is None:
        return []
    from matplotlib.patches import Circle, Polygon

    style = dict(facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE, zorder=OBSTACLE_ZORDER)
    shapes = [Circle((x, y), r, **style) for x, y, r in scene.circles]
    shapes += [Polygon(np.asarray(ring), closed=True, **style) for ring in scene.polygons]
    for k, shape in enumerate(shapes):
        shape.set_label("obstacle" if k == 0 else None)
        ax.add_patch(shape)
    return shapes


def draw_links(ax, points, scene, *, color, alpha=1.0, label=None):
    """The arm as :func:`draw_arm` draws it and, when the scene's links have a radius, each
    link's capsule round it; returns the capsules' patches."""
    capsules = draw_capsules(ax, points, scene, color=color, alpha=alpha)
    draw_arm(ax, points, color=color, alpha=alpha, label=label)
    return capsules


def draw_capsules(ax, points, scene, *, color, alpha=1.0):
    """Each link of joint points ``(n + 1, 2)`` with a radius > 0 as its capsule (in data units),
    lightly filled; returns the patches (none for ``scene=None`` or radius 0)."""
    if scene is None:
        return []
    from matplotlib.colors import to_rgba
    from matplotlib.patches import Polygon

    pts = np.asarray(points, dtype=np.float64)
    radii = np.broadcast_to(np.asarray(scene.link_radius, dtype=np.float64), (len(pts) - 1,))
    face, edge = to_rgba(color, 0.2 * alpha), to_rgba(color, alpha)
    capsules = []
    for a, b, radius in zip(pts[:-1], pts[1:], radii):
        if radius > 0:
            outline = capsule_outline(a, b, float(radius))
            capsule = Polygon(outline, closed=True, facecolor=face, edgecolor=edge, lw=1)
            capsule.set_zorder(ARM_ZORDER)
            ax.add_patch(capsule)
            capsules.append(capsule)
    return capsules


def capsule_outline(a, b, radius):
    """The vertices of the capsule of ``radius`` round segment ``ab``: a half circle round ``b``
    then one round ``a``. Each holds the points at 0, 90, 180 and 270 degrees that it spans, so
    the outline reaches the capsule's own extent: the segment's box grown by ``radius``."""
    heading = math.atan2(b[1] - a[1], b[0] - a[0])
    ends = (
        _half_circle(b, radius, heading - math.pi / 2),
        _half_circle(a, radius, heading + math.pi / 2),
    )
    return np.concatenate(ends)


def _half_circle(centre, radius, start):
    """Points of the circle round ``centre`` from angle ``start`` through ``start + pi``."""
    quarter = math.pi / 2
    axes = np.arange(math.ceil(start / quarter), math.floor((start + math.pi) / quarter) + 1)
    angles = np.sort(
        np.concatenate([start + np.linspace(0.0, math.pi, _ARC_POINTS), axes * quarter])
    )
    return np.asarray(centre) + radius * np.column_stack([np.cos(angles), np.sin(angles)])


def mark_collisions(ax, points, found, obstacles, *, label=True):
    """Mark each collision in red: its link (and the other link of a pair, or the obstacle's
    outline) and an x at the link's midpoint; the first x carries the legend entry
    (:func:`collision_label`) unless ``label`` is False. ``points``: the poses' joint points
    ``(k, n + 1, 2)``, ``found``'s rows index them; ``obstacles``: :func:`draw_scene`'s patches.
    Returns the artists added (an animation removes them for the next frame)."""
    from matplotlib.patches import PathPatch

    artists = []
    for j, hit in enumerate(found):
        pts = np.asarray(points[hit.row])
        for k in (hit.link, hit.other) if hit.kind == KIND_LINK else (hit.link,):
            artists += ax.plot(*pts[k : k + 2].T, "-", color=BAD_COLOR, lw=3, zorder=MARK_ZORDER)
        if hit.kind == KIND_OBSTACLE:
            shape = obstacles[hit.other]
            path = shape.get_patch_transform().transform_path(shape.get_path())  # data units
            outline = PathPatch(path, fill=False, edgecolor=BAD_COLOR, lw=2, zorder=MARK_ZORDER)
            ax.add_patch(outline)
            artists.append(outline)
        name = collision_label(found) if label and j == 0 else None
        artists += ax.plot(*pts[hit.link : hit.link + 2].mean(axis=0), **MARK_STYLE, label=name)
    return artists


def collision_label(found):
    """The legend entry of the collisions ``found``: what collides when there is one."""
    if len(found) > 1:
        return f"{len(found)} colliding poses"
    hit = found[0]
    if hit.kind == KIND_LINK:
        return f"collides (links {hit.link + 1} and {hit.other + 1})"
    return f"collides (link {hit.link + 1} with obstacle {hit.other + 1})"
