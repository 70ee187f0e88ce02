"""Obstacles and self-collision: the :class:`Scene` an arm works in, and how near a pose comes
to it (:func:`clearance`).

``Scene(circles=(), polygons=(), link_radius=0.0, clearance=0.0, self_collision=True)`` is a
frozen value made and checked by the core (``planarik._core``):

- ``circles``: ``(k, 3)`` rows ``(x, y, r)``, ``r >= 0``;
- ``polygons``: a sequence of ``(m, 2)`` vertex arrays, each a simple polygon (convex or not,
  either orientation, ``m >= 3``, not closed by repeating the first vertex);
- ``link_radius``: links are capsules of this radius, a number or one per link ``(n,)``
  (checked against the arm's ``n`` when used); the base is the point ``(0, 0)``;
- ``clearance``: the gap every link is to keep from every obstacle and, with
  ``self_collision``, from every link that is not its neighbour (``radius_i + radius_j +
  clearance`` apart). It is what a constraint asks of the distances :func:`clearance` reports,
  not subtracted from them.

Obstacles are numbered circles first, then polygons. A bad entry raises
:class:`planarik.InvalidInputError` naming the field and the obstacle and vertex
(``err.arg == "scene.polygons"``, ``err.index == (2, 5)``): NaN or inf, a negative radius,
fewer than 3 vertices, a repeated consecutive vertex, a polygon that meets or folds back on
itself (decided with exact predicates). Scenes compare, hash and pickle as the values they are.

Distances are signed, in the arm's units. A capsule's distance to an obstacle is its segment's
minus the radius; a segment's distance to an obstacle is the least signed distance of its
points (negative inside a circle or polygon), so a link that enters one is at minus the depth
of its deepest point. Two links' segments that cross are at minus the least translation that
pulls them apart (the least of the four endpoint-to-segment distances).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._core import Scene

__all__ = ["KIND_LINK", "KIND_OBSTACLE", "Clearance", "Scene", "clearance"]

#: :attr:`Clearance.kind` of a pose nearest to an obstacle.
KIND_OBSTACLE = 0
#: :attr:`Clearance.kind` of a pose nearest to itself (two links).
KIND_LINK = 1


@dataclass(frozen=True)
class Clearance:
    """How near each pose of a batch ``(...)`` comes to a scene, and to what.

    ``distance``: the least signed distance between a link's capsule and an obstacle or
    (with ``self_collision``) another link's, negative where they overlap; ``inf`` where there is
    nothing to measure. ``kind``: :data:`KIND_OBSTACLE`, :data:`KIND_LINK` or -1 for nothing.
    ``link``: the link (the lower of a pair, from 0). ``other``: the obstacle's number (circles
    first, then polygons) or the other link; -1 for nothing. Ties go to the first found: links
    in order, each against the circles then the polygons, then the link pairs in order.
    """

    distance: np.ndarray
    kind: np.ndarray
    link: np.ndarray
    other: np.ndarray


def clearance(
    lengths: np.ndarray, q: np.ndarray, scene: Scene, *, threads: int | None = None
) -> Clearance:
    """:meth:`PlanarArm.clearance` of the arm of ``lengths`` ``(n,)``: link angles ``q``
    ``(..., n)`` against ``scene``."""
    from .arm import PlanarArm

    return PlanarArm(lengths).clearance(q, scene, threads=threads)
