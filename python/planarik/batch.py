"""The batch API: many targets, paths and poses at once, solved in Rust on all cores.

Every function converts its inputs once (float64 C-contiguous arrays pass without a copy),
releases the GIL for the whole job, and returns new numpy arrays. Bad input raises before any
work, naming the argument and the first bad index. Results do not depend on ``threads``.
Masked arrays (``numpy.ma``), and lists holding one, are refused with ``InvalidInputError``
naming the argument, since the values under the mask would otherwise be used: pass the unmasked
rows or ``x.filled(value)``. The core reads the inputs in place while the GIL is released: do
not write to them from another thread until the call returns.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _core
from ._convert import as_float_array, check_option, check_threads
from .objective import Objective, check_starts, core_objective

STATUS_SOLVED = 0
"""Status code: the end effector is on the target."""
STATUS_CLAMPED = 1
"""Status code: the target was outside the workspace; its nearest workspace point was solved."""
STATUS_UNREACHABLE = 2
"""Status code: the target was outside the workspace; the row is NaN."""
STATUS_OUTSIDE_LIMITS = 3
"""Status code: the target is in reach but no pose within the joint limits was found; the row
holds the least-violating pose found (only with ``limits``)."""


class SolveBatchResult(NamedTuple):
    """Result of :func:`solve_batch`."""

    link_angles: np.ndarray
    """(B, n) float64: link angles, radians; NaN rows where unreachable."""
    status: np.ndarray
    """(B,) uint8: 0 solved, 1 clamped, 2 unreachable, 3 outside the joint limits."""


class PlanBatchResult(NamedTuple):
    """Result of :func:`plan_batch`."""

    link_angles: np.ndarray
    """(B, M, n) float64: link angles along each path, radians."""
    manipulability: np.ndarray
    """(B, M) float64: manipulability with respect to the link angles."""
    status: np.ndarray
    """(B, M) uint8: 0 solved, 1 clamped, 2 unreachable, 3 outside the joint limits."""


def solve_batch(
    lengths: np.ndarray,
    seeds: np.ndarray,
    targets: np.ndarray,
    *,
    unreachable: str = "nan",
    threads: int | None = None,
    objective: Objective | None = None,
    limits: np.ndarray | None = None,
    starts: int = 1,
) -> SolveBatchResult:
    """Solve many targets, each from its seed configuration.

    Parameters
    ----------
    lengths : (n,) float64
        Link lengths, all > 0, n >= 2.
    seeds : (n,) or (B, n) float64
        Seed link angles, radians: one for all targets, or one per target.
    targets : (B, 2) float64
        End-effector targets.
    unreachable : {"nan", "clamp", "raise"}
        A target outside the workspace gives a NaN row (status 2), is replaced by its nearest
        workspace point (status 1), or raises :class:`UnreachableTargetError` before any work.
    threads : int or None
        Worker threads; None uses the default pool (all cores, or ``RAYON_NUM_THREADS``).
        A count above the cores is served by the cores.
    objective : Objective or None
        Choose, among the exact poses of each target, a local optimum of this objective (see
        :class:`planarik.Objective`) instead of the plain sweep's pose.
    limits : (n, 2) float64 or None
        Joint limits (lower, upper on the joint angles, radians; two finite bounds are an arc
        from lower counter-clockwise to upper, +-inf frees a side): every pose returned keeps
        them, or has status 3 and is the least-violating pose found. Without an objective,
        the limit-satisfying pose nearest the plain sweep's.
    starts : int
        With an objective or limits: ``starts - 1`` extra starting poses (a fixed
        low-discrepancy set inside the limits), keeping the best. With neither, ignored: the
        result is bitwise the plain sweep's.

    Returns
    -------
    SolveBatchResult
        ``link_angles`` (B, n) and ``status`` (B,).
    """
    q, status = _arm(lengths, limits).solve_batch(
        as_float_array("seeds", seeds),
        as_float_array("targets", targets),
        check_option("unreachable", unreachable),
        check_threads(threads),
        core_objective(objective),
        check_starts(starts),
    )
    return SolveBatchResult(q, status)


def plan_batch(
    lengths: np.ndarray,
    q0: np.ndarray,
    paths: np.ndarray,
    *,
    seeding: str = "initial",
    unreachable: str = "nan",
    threads: int | None = None,
    objective: Objective | None = None,
    limits: np.ndarray | None = None,
    starts: int = 1,
) -> PlanBatchResult:
    """Plan many paths of end-effector points.

    Parameters
    ----------
    lengths : (n,) float64
        Link lengths.
    q0 : (n,) or (B, n) float64
        Initial link angles: one for all paths, or one per path.
    paths : (M, 2) or (B, M, 2) float64
        End-effector points: one path for all ``q0``, or one per ``q0``.
    seeding : {"initial", "previous"}
        ``"initial"`` (the paper's) solves every point from ``q0``; ``"previous"`` (the Sheng
        et al. 2006 baseline) solves each point from the previous point's solution, skipping
        unreachable points.
    unreachable : {"nan", "clamp", "raise"}
        As in :func:`solve_batch`.
    threads : int or None
        Worker threads; None uses the default pool (all cores, or ``RAYON_NUM_THREADS``).
        A count above the cores is served by the cores.
    objective, limits, starts
        As in :func:`solve_batch`, for every path point. "previous" seeding warm-starts each
        point from the previous point's chosen pose.

    Returns
    -------
    PlanBatchResult
        ``link_angles`` (B, M, n), ``manipulability`` (B, M), ``status`` (B, M); one path and
        one ``q0`` give B = 1.
    """
    q, m, status = _arm(lengths, limits).plan_batch(
        as_float_array("q0", q0),
        as_float_array("paths", paths),
        check_option("seeding", seeding),
        check_option("unreachable", unreachable),
        check_threads(threads),
        False,
        core_objective(objective),
        check_starts(starts),
    )
    return PlanBatchResult(q, m, status)


def manipulability(
    lengths: np.ndarray, q: np.ndarray, *, wrt: str = "link", threads: int | None = None
) -> np.ndarray:
    """Yoshikawa's manipulability ``sqrt(det(J J^T))`` of the end-effector position.

    Parameters
    ----------
    lengths : (n,) float64
        Link lengths.
    q : (..., n) float64
        Link angles, radians, any leading shape.
    wrt : {"link", "joint"}
        Differentiate by the link angles (the paper's; column i of J is
        ``l_i (-sin q_i, cos q_i)``, maximum ``sum(l**2) / 2``) or by the joint angles (column k
        is the sum of the link columns k..n). The two measures differ.
    threads : int or None
        Worker threads; None uses the default pool (all cores, or ``RAYON_NUM_THREADS``).
        A count above the cores is served by the cores.

    Returns
    -------
    m : (...) float64
        ``q.shape[:-1]``; 0 (never NaN) at singular poses.
    """
    values = _arm(lengths).manipulability(
        as_float_array("q", q),
        check_option("wrt", wrt),
        check_threads(threads),
    )
    return values


def forward_kinematics(
    lengths: np.ndarray, q: np.ndarray, *, threads: int | None = None
) -> np.ndarray:
    """Joint points of link angles ``q``.

    Parameters
    ----------
    lengths : (n,) float64
        Link lengths.
    q : (..., n) float64
        Link angles, radians.

    Returns
    -------
    points : (..., n + 1, 2) float64
        Base first, end effector last.
    """
    return _arm(lengths).forward_kinematics(as_float_array("q", q), check_threads(threads))


def _arm(lengths: np.ndarray, limits: np.ndarray | None = None) -> _core.Arm:
    """The core's validated arm of ``lengths`` (and ``limits``)."""
    limits = None if limits is None else as_float_array("limits", limits)
    return _core.Arm(as_float_array("lengths", lengths), limits)
