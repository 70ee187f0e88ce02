"""The SciPy baseline of the obstacle benchmarks: ``scipy.optimize.minimize(method="SLSQP")``.

From a given start ``q_start`` (link angles), it minimises the motion ``|q - q_start|^2``
subject to

- the end effector on the target (2 equality rows);
- every link capsule at least ``scene.clearance`` from every obstacle, and (with
  ``self_collision``) every pair of links that are not neighbours at least ``scene.clearance``
  apart (``n K + P`` inequality rows, the signed distances of :mod:`scene_distances`).

Jacobians: the objective's and the end effector's are analytic; the distances' are central
finite differences (step :data:`STEP`), all ``2 n`` shifted poses measured in one vectorised
call, since the signed distance inside a polygon has no handy closed-form gradient.

The start matters: at the straight arm (the zero seeds planarik is given) the end effector's
Jacobian has rank 1 and SLSQP's first subproblem is singular (exit 6 on every planted scene
tried), so the report starts SLSQP from the plain sweep's answer instead (on the target,
colliding): the least motion out of collision.

Where a link crosses a polygon its distance (minus the depth of its deepest point, on the
polygon's medial axis) is often flat under small motions, so its row of the Jacobian is zero
and SLSQP cannot see the way out: it then stops with exit 8 ("Positive directional derivative
for linesearch"), or runs out of iterations (exit 9) crawling along such constraints.

A result succeeds when its end effector is within ``1e-9 x reach`` of the target and
``planarik.clearance`` finds it at least ``scene.clearance - 1e-12`` from everything: the
same judge as for planarik's poses, not SLSQP's own ``success`` flag.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scene_distances as sd

import planarik

#: Central-difference step for the distances' Jacobian, rad.
STEP = 1e-6
#: "On the target": within this fraction of the reach.
ON_TARGET = 1e-9
#: How far below ``scene.clearance`` a result may be and still count as clear.
CLEAR_SLACK = 1e-12


@dataclass(frozen=True)
class SlsqpRun:
    """One SLSQP solve: the pose, whether it succeeded (:func:`on_target_and_clear`), the time,
    and SciPy's own exit status, its message and the iteration count."""

    q: np.ndarray
    success: bool
    seconds: float
    status: int
    message: str
    iterations: int


def on_target_and_clear(lengths, q, targets, scene):
    """(...) whether each pose of ``q`` (..., n) is on its target of ``targets`` (..., 2)
    (within :data:`ON_TARGET` x reach) and, by ``planarik.clearance``, clear of ``scene`` (to
    :data:`CLEAR_SLACK`): the success rule, for SLSQP's poses and planarik's alike."""
    q = np.asarray(q, dtype=np.float64)
    miss = np.hypot(*np.moveaxis(sd.joint_points(lengths, q)[..., -1, :] - targets, -1, 0))
    gap = planarik.clearance(lengths, q, scene).distance
    on = miss <= ON_TARGET * float(np.sum(lengths))
    return np.isfinite(q).all(axis=-1) & on & (gap >= scene.clearance - CLEAR_SLACK)


def _constraints(lengths, target, scene):
    """SLSQP's constraint dicts: the end effector (analytic Jacobian) and the distances
    (central differences over one batch of shifted poses)."""
    shifts = STEP * np.concatenate([np.eye(len(lengths)), -np.eye(len(lengths))])

    def gaps(q):
        return sd.all_distances(lengths, q, scene) - scene.clearance

    def gaps_jacobian(q):
        shifted = sd.all_distances(lengths, q + shifts, scene)  # (2 n, rows)
        n = len(lengths)
        return ((shifted[:n] - shifted[n:]) / (2.0 * STEP)).T

    def miss(q):
        return sd.joint_points(lengths, q)[-1] - target

    def miss_jacobian(q):
        return np.stack([-lengths * np.sin(q), lengths * np.cos(q)])

    constraints = [{"type": "eq", "fun": miss, "jac": miss_jacobian}]
    if sd.all_distances(lengths, np.zeros(len(lengths)), scene).size:  # anything to keep from
        constraints.append({"type": "ineq", "fun": gaps, "jac": gaps_jacobian})
    return constraints


def slsqp_solve(lengths, q_start, target, scene, maxiter=300):
    """:class:`SlsqpRun` of SLSQP from ``q_start`` (n,) to ``target`` (2,) in ``scene``."""
    from scipy.optimize import minimize

    lengths = np.asarray(lengths, dtype=np.float64)
    q_start = np.asarray(q_start, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    t0 = time.perf_counter()
    res = minimize(
        lambda q: (float(np.sum((q - q_start) ** 2)), 2.0 * (q - q_start)),
        q_start,
        jac=True,
        method="SLSQP",
        constraints=_constraints(lengths, target, scene),
        options={"maxiter": maxiter, "ftol": 1e-14},
    )
    seconds = time.perf_counter() - t0
    ok = bool(on_target_and_clear(lengths, res.x, target, scene))
    return SlsqpRun(res.x, ok, seconds, int(res.status), str(res.message), int(res.nit))
