"""The ``"graph"`` seeding: a plan that goes around obstacles where continuation gets stuck.

Continuation (``"previous"``) follows one branch of the self-motion from point to point, and
stops being able to help where an obstacle blocks that branch although another part of the
self-motion is free. The graph planner keeps several exact poses per path point instead:

1. **Candidates.** At each point, the poses resolved (with the scene, limits and objective,
   one start each) from every candidate of the previous point (continuation along several
   branches) and from :data:`EXTRA_SEEDS` fixed seeds (a low-discrepancy set over the joint
   angles, the same for every point and path); those clear of the scene and within the limits
   are kept, the continuations first, near-duplicates dropped, at most :data:`CANDIDATES`.
2. **Edges.** Between consecutive candidates, where the straight motion in link angles is
   certified clear (:func:`planarik._core.transitions`: a bound on how far each link can
   travel, halved where it is not enough). The plan starts at ``q0``: the motion from ``q0``
   into the first point counts too.
3. **The path.** The least total joint motion (the sum over transitions of ``sum_k
   |d theta_k|`` of the joint angles the motion turns) through this layered graph, by dynamic
   programming, as ROS-Industrial's Descartes plans Cartesian paths; equal totals go to the
   candidate with the higher manipulability.

Where no candidate of a point connects to the one before, that point is status 4 (its pose
is the candidate of highest manipulability, or the least-penetrating pose when none is clear)
and the graph starts afresh from it; a point whose poses all break the limits keeps status 3.
Unreachable points are skipped (NaN, status 2); the next point connects to the last reachable
one. Everything is deterministic: each path is planned alone, from fixed seeds, by calls whose
results do not depend on the thread count.

Written in Python over the core's batched calls (two per path point): each point's
candidates are solved in one batch and its edges certified in one batch.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _core
from .angles import to_joint_angles, to_link_angles, wrap
from .results import STATUS_CLAMPED, STATUS_COLLISION, STATUS_SOLVED, STATUS_UNREACHABLE
from .scene import Scene

if TYPE_CHECKING:  # pragma: no cover
    from .arm import PlanarArm
    from .objective import Objective

__all__ = ["CANDIDATES", "EXTRA_SEEDS", "plan_graph"]

#: Candidate poses kept per path point at most.
CANDIDATES = 4
#: Fixed seeds tried at every point beside the continuations.
EXTRA_SEEDS = 4
#: Candidates closer than this (the largest wrapped link-angle difference, radians) are one.
_SAME = 1e-9
#: Totals within this share of each other are equal (the manipulability decides).
_TIE = 1e-12


def extra_seeds(n: int, count: int = EXTRA_SEEDS) -> np.ndarray:
    """``(count, n)`` link angles: joint angles on a Weyl sequence over (-pi, pi] (fractional
    parts of square roots of primes per joint), fixed for every point and path."""
    primes = np.array([2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53], float)
    alpha = np.sqrt(primes[np.arange(n) % len(primes)]) % 1.0
    j = np.arange(1, count + 1)[:, None]
    theta = -np.pi + 2.0 * np.pi * ((j * alpha + 0.5) % 1.0)
    return to_link_angles(theta)


def _motion(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Total joint travel ``sum_k |d theta_k|`` of the straight link-angle motion from each
    row of ``a`` to each of ``b``: ``(len(a), len(b))``."""
    dq = wrap(b[None, :, :] - a[:, None, :])
    return np.abs(to_joint_angles(dq)).sum(axis=-1)


def plan_graph(
    arm: PlanarArm,
    q0: np.ndarray,
    path: np.ndarray,
    *,
    unreachable: str,
    objective: Objective | None,
    scene: Scene | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One path ``(M, 2)`` from ``q0`` ``(n,)``: link angles ``(M, n)``, manipulability
    ``(M,)`` and status ``(M,)``, as :meth:`PlanarArm.plan` returns them."""
    n, points = arm.n, len(path)
    check = scene if scene is not None else Scene(self_collision=False)
    seeds = extra_seeds(n)
    q = np.full((points, n), np.nan)
    status = np.full(points, STATUS_UNREACHABLE, dtype=np.uint8)
    # Per reachable point: its candidates, their best totals, the parent in the layer before
    # (-1: the layer starts afresh) and the statuses of the solves.
    layers: list[tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    previous = q0[None, :]
    totals = np.zeros(1)
    for m in range(points):
        starts = np.concatenate([previous, seeds])
        target = np.broadcast_to(path[m], (len(starts), 2))
        solved, codes = arm.solve_batch(
            starts, target, unreachable=unreachable, objective=objective, scene=scene
        )
        if (codes == STATUS_UNREACHABLE).all():
            continue
        good = (codes == STATUS_SOLVED) | (codes == STATUS_CLAMPED)
        kept = _distinct(solved, np.flatnonzero(good))[:CANDIDATES]
        if len(kept) == 0:
            # None clear: the least-penetrating pose (the first continuation's) goes on alone.
            kept = np.flatnonzero(codes != STATUS_UNREACHABLE)[:1]
        candidates = solved[kept]
        froms = np.repeat(previous, len(candidates), axis=0)
        tos = np.tile(candidates, (len(previous), 1))[:, None, :]
        clear = _core.transitions(arm._core, froms, tos, check).reshape(
            len(previous), len(candidates)
        )
        cost = np.where(clear, totals[:, None] + _motion(previous, candidates), np.inf)
        parent = np.argmin(cost, axis=0)
        best = cost[parent, np.arange(len(candidates))]
        if not np.isfinite(best).any():
            parent[:] = -1  # nothing connects: start afresh here
            best = np.zeros(len(candidates))
        layers.append((m, candidates, best, parent, codes[kept]))
        previous, totals = candidates, best
    _backtrack(arm, layers, q, status)
    solved_rows = status != STATUS_UNREACHABLE
    m_out = np.full(points, np.nan)
    if solved_rows.any():
        m_out[solved_rows] = arm.manipulability(q[solved_rows])
    return q, m_out, status


def _distinct(poses: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The rows of ``poses`` among ``rows`` that differ from every earlier one kept."""
    kept: list[int] = []
    for r in rows:
        if all(np.abs(wrap(poses[r] - poses[k])).max() > _SAME for k in kept):
            kept.append(int(r))
    return np.array(kept, dtype=np.intp)


def _backtrack(
    arm: PlanarArm,
    layers: list[tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
    q: np.ndarray,
    status: np.ndarray,
) -> None:
    """The least-total path back through ``layers`` into ``q`` and ``status``; a layer that
    starts afresh is status 4 and ends its stretch (the one before is chosen alone)."""
    pick = None
    for m, candidates, best, parent, codes in reversed(layers):
        if pick is None:
            pick = _least(arm, candidates, best)
        q[m] = candidates[pick]
        fresh = parent[pick] < 0
        code = int(codes[pick])
        if fresh and code in (STATUS_SOLVED, STATUS_CLAMPED):
            code = STATUS_COLLISION  # clear, but the motion into it is not
        status[m] = code
        pick = None if fresh else int(parent[pick])


def _least(arm: PlanarArm, candidates: np.ndarray, best: np.ndarray) -> int:
    """The candidate of least total; near-equal totals go to the higher manipulability."""
    low = best.min()
    tied = np.flatnonzero(best <= low + _TIE * max(abs(low), 1.0))
    if len(tied) == 1:
        return int(tied[0])
    measure = arm.manipulability(candidates[tied])
    return int(tied[np.argmax(measure)])
