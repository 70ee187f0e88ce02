"""Time laws for plans: the time-optimal motion through a plan's poses within velocity and
acceleration limits (needs ``planarik[timing]``: toppra).

A plan says where the arm is at each path point, not when. :func:`retime` gives it a time law:

1. **The joint path.** The plan's joint angles ``theta`` (``theta_1 = q_1``,
   ``theta_k = q_k - q_(k-1)``), unwrapped along the path (a step of more than pi is taken the
   short way round), are joined by a cubic spline (scipy's not-a-knot ``CubicSpline``, through
   toppra's ``SplineInterpolator``) in the path parameter ``s``: the cumulative joint-space
   chord length ``|theta_(i+1) - theta_i|``, scaled to ``[0, 1]``. The spline goes through every
   planned pose, in order; a pose within rounding of the previous one (``_MERGE_ULPS``)
   is that point again.
2. **The time law.** toppra's TOPP-RA finds the fastest ``s(t)`` from rest to rest with
   ``|d theta_k / dt| <= max_velocity_k`` and ``|d^2 theta_k / dt^2| <= max_acceleration_k`` on
   a grid of the path (every spline knot, and each spline piece cut into equal parts, about
   ``GRID_POINTS`` in all), with ``d^2 s / dt^2`` constant between grid points (toppra's
   ``ParametrizeConstAccel``) and the acceleration limits enforced at both ends of each grid
   interval (toppra's interpolation scheme).
3. **Exactly within the limits.** Between grid points the velocity and acceleration of that law
   are polynomials in ``s`` (the acceleration a quadratic, the velocity extreme where the
   acceleration is zero), so their largest values are found exactly; if they exceed a limit
   (by a fraction of a percent at most, from the grid), time is stretched uniformly by the
   smallest factor that brings them within it. The result is within the limits everywhere, not
   only at the samples, and takes ``Trajectory.duration`` seconds.

The motion starts and ends at rest (zero velocity); the acceleration jumps, as any time-optimal
law with acceleration limits does (bang-bang), and ``Trajectory.joint_accelerations`` gives the
value just after each sample time.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._convert import as_float_array
from ._time_law import GRID_POINTS, TimeLaw, time_exponent, time_law
from .angles import to_joint_angles, to_link_angles
from .errors import InvalidInputError, PlanarikError, ShapeError

__all__ = ["GRID_POINTS", "MAX_SAMPLES", "Trajectory", "retime"]

MAX_SAMPLES = 10**8
"""More samples than this (a ``dt`` far below the duration) are refused rather than allocated."""
_MERGE_ULPS = 64
"""Consecutive poses closer than this many ulps of the largest joint angle (or this many 2^-52
parts of the path's length) are one pose: the joint angles are differences of link angles, shifted
by multiples of 2 pi, so they carry a few ulps of rounding; a step that small is noise, and as a
spline piece its parameter interval would be too small for toppra's grid to resolve."""
_LARGEST_LIMIT = 2.0**1000
"""Limits are cut to this (1.07e301 rad/s or rad/s^2): the trajectory then keeps every larger
limit given too, and no speed or acceleration of it (nor of the law in the joint-space unit of
a short motion: see ``_time_law.time_law``) overflows to inf."""
_SPREAD = 200
"""log2 of how far apart per-joint limits may be (see ``_refuse_spread``)."""
_RESOLVED = 1e-7
"""The shortest step between two poses that are not merged, relative to the motion's length,
that the time law resolves: toppra found no law with steps of 1e-8 of the length, measured,
and did with 1e-7. A shorter step is refused, naming its point: merging it would move a pose the
trajectory must pass through."""
_STATUS_NAMES = {0: "solved", 1: "clamped", 3: "outside the joint limits"}


@dataclass(frozen=True)
class Trajectory:
    """A timed motion through a plan's poses (the result of :func:`retime`).

    Attributes
    ----------
    times : (K,) float64
        Sample times, seconds, from 0 to :attr:`duration`, strictly increasing.
    joint_angles : (K, n) float64
        Joint angles ``theta`` at each sample, radians, continuous (unwrapped) along the motion:
        at the planned points they equal the plan's joint angles up to multiples of 2 pi (the
        first exactly; a pose merged into its twin, that twin's).
    joint_velocities : (K, n) float64
        ``d theta / dt``, rad/s; zero at the first and last sample.
    joint_accelerations : (K, n) float64
        ``d^2 theta / dt^2``, rad/s^2, just after each sample time (the acceleration of a
        time-optimal law jumps; at the last sample, the value just before it).
    waypoints : (M,) int64
        ``times[waypoints[i]]`` is when the arm is at the plan's point ``i``; consecutive equal
        poses (to rounding) share a sample.
    """

    times: np.ndarray
    joint_angles: np.ndarray
    joint_velocities: np.ndarray
    joint_accelerations: np.ndarray
    waypoints: np.ndarray
    _law: Any = field(default=None, repr=False, compare=False)

    @property
    def duration(self) -> float:
        """Seconds from the first sample to the last."""
        return float(self.times[-1] - self.times[0])

    @property
    def link_angles(self) -> np.ndarray:
        """(K, n) float64: link angles ``q`` at each sample (``cumsum`` of the joint angles)."""
        return to_link_angles(self.joint_angles)

    def at(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint angles, velocities and accelerations ``(T, n)`` at any ``times`` ``(T,)``.

        Evaluates the time law itself (not an interpolation of the samples); times outside
        ``[0, duration]`` are clipped to it. Only a trajectory made by :func:`retime` carries
        its law.
        """
        if self._law is None:
            raise PlanarikError("this Trajectory carries no time law: make it with retime()")
        t = as_float_array("times", times)
        if t.ndim != 1:
            raise ShapeError(f"times: expected shape (T,), got {t.shape}")
        if not np.isfinite(t).all():
            k = int(np.argmax(~np.isfinite(t)))
            raise InvalidInputError(f"times: entry [{k}] is {t[k]}; every entry must be finite")
        return self._law(t)


def retime(
    plan: Any,
    *,
    max_velocity: Any,
    max_acceleration: Any,
    dt: float | None = None,
    allow_status: Any = (0, 1),
) -> Trajectory:
    """The time-optimal motion through every pose of ``plan``, from rest to rest.

    Parameters
    ----------
    plan : Plan or (M, n) array of link angles
        A plan from :meth:`PlanarArm.plan` (its ``link_angles``), or link angles, radians.
        Every row must be a pose: a plan with unreachable points (NaN rows, status 2) is
        refused; plan with ``unreachable="clamp"`` or drop those points. Poses within rounding
        of the previous one (64 ulps of the angles or of the path length) are that pose again.
    max_velocity, max_acceleration : float or (n,) float
        Limits on each joint's speed (rad/s) and acceleration (rad/s^2): one for all joints or
        one per joint, each finite and > 0.
    dt : float or None
        None: one sample per planned point (``times[waypoints]`` is all of ``times``). A
        number > 0: a sample every ``dt`` seconds from 0, the end, and every planned point
        (so each planned point is still a sample of its own).
    allow_status : collection of {0, 1, 3}
        The statuses a Plan's points may have (default solved or clamped): a point outside the
        joint limits (status 3) is refused unless 3 is in it. Not checked for arrays.

    Returns
    -------
    Trajectory

    Raises
    ------
    InvalidInputError
        A NaN or infinite row, a point whose status is not allowed, a limit that is not a finite
        number > 0, limits so far apart for this motion (``v^2 / (a L)`` under about 2^-100)
        that floating point cannot time it, per-joint limits more than ``2^200`` apart, two
        poses closer than ``1e-7`` of the motion's length but not repeats (their step is beyond
        what the time law resolves), a bad ``dt`` or ``allow_status``.
    ShapeError
        Link angles that are not (M, n), limits that are neither a number nor (n,).
    ImportError
        toppra is not installed (``pip install 'planarik[timing]'``).

    Examples
    --------
    >>> import numpy as np, planarik
    >>> from planarik import paths
    >>> arm = planarik.PlanarArm([4, 3.5, 3, 2.5, 2])
    >>> q0 = np.radians([150, 90, 80, 60, 40])
    >>> plan = arm.plan(q0, paths.slope_line(arm.end_effector(q0), -1.0, 3.0))
    >>> traj = planarik.retime(plan, max_velocity=1.0, max_acceleration=2.0)
    >>> bool(np.all(np.abs(traj.joint_velocities) <= 1.0))
    True
    """
    q = _link_angles(plan, allow_status)
    m, n = q.shape
    vmax = _limits("max_velocity", max_velocity, n)
    amax = _limits("max_acceleration", max_acceleration, n)
    _refuse_spread("max_velocity", vmax)
    _refuse_spread("max_acceleration", amax)
    step = _step(dt)
    theta = _unwrapped(to_joint_angles(q))
    keep = _distinct(theta)
    knots = theta[keep]
    point = np.cumsum(keep) - 1  # which kept knot each planned point is
    if len(knots) == 1:  # nothing moves: one sample, at rest
        law = TimeLaw.at_rest(knots[0])
        return _sampled(law, np.zeros(1), np.zeros(1, dtype=np.int64), point)
    chord = np.linalg.norm(np.diff(knots, axis=0), axis=1)
    length = np.concatenate([[0.0], np.cumsum(chord)])
    _refuse_unresolved(plan, chord, length[-1], np.flatnonzero(keep))
    s_knots = length / length[-1]
    s_knots[-1] = 1.0
    exponent = time_exponent(length[-1], vmax, amax)
    law = time_law(s_knots, knots, vmax, amax, exponent, length[-1])
    if step is None:
        times, knot_sample = law.knot_times, np.arange(len(knots))
    else:
        times, knot_sample = _grid(law.knot_times, step)
    return _sampled(law, times, knot_sample, point)


def _refuse_unresolved(plan: Any, chord: np.ndarray, length: float, kept: np.ndarray) -> None:
    """Refuses a step between kept poses shorter than ``_RESOLVED`` of the motion."""
    short = chord < _RESOLVED * length
    if short.any():
        i = int(np.argmax(short))
        name = "plan" if hasattr(plan, "link_angles") else "link_angles"
        before, at = int(kept[i]), int(kept[i + 1])
        raise InvalidInputError(
            f"{name}: points {before} and {at} are {chord[i]:.3g} rad apart, under {_RESOLVED:g} "
            f"of the {length:.3g} rad motion: too far apart to be one pose, too close for the "
            "time law to resolve; drop one of them",
            name,
            (at,),
            float(chord[i]),
        )


def _distinct(theta: np.ndarray) -> np.ndarray:
    """Which poses are knots of the spline: each one farther than the merge tolerance
    (``_MERGE_ULPS``) from the last knot; the others are that knot's pose again."""
    steps = np.linalg.norm(np.diff(theta, axis=0), axis=1)
    scale = max(float(np.abs(theta).max()), float(steps.sum()) if len(steps) else 0.0)
    tol = _MERGE_ULPS * np.finfo(np.float64).eps * scale
    keep = np.ones(len(theta), dtype=bool)
    last = theta[0]
    for i in range(1, len(theta)):  # against the last knot, so that no creep is lost
        if np.linalg.norm(theta[i] - last) <= tol:
            keep[i] = False
        else:
            last = theta[i]
    return keep


def _link_angles(plan: Any, allow_status: Any) -> np.ndarray:
    allowed = _allowed(allow_status)
    q = getattr(plan, "link_angles", plan)
    name = "plan" if hasattr(plan, "link_angles") else "link_angles"
    q = as_float_array(name, q)
    if q.ndim != 2 or q.shape[0] < 1 or q.shape[1] < 1:
        raise ShapeError(f"{name}: expected link angles of shape (M, n), got {q.shape}")
    bad = ~np.isfinite(q).all(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        what = "NaN (an unreachable point)" if np.isnan(q[k]).any() else "not finite"
        raise InvalidInputError(
            f"{name}: row {k} is {what}; retime needs a pose at every point: plan with "
            "unreachable='clamp', or drop the unreachable points",
            name,
            (k,),
        )
    status = getattr(plan, "status", None)
    if status is not None:
        bad = ~np.isin(status, allowed)
        if bad.any():
            k = int(np.argmax(bad))
            code = int(status[k])
            raise InvalidInputError(
                f"plan: point {k} has status {code} ({_STATUS_NAMES.get(code, 'unknown')}); "
                f"pass allow_status={tuple(sorted({*allowed, code}))} to time it anyway",
                "plan",
                (k,),
                code,
            )
    return q


def _allowed(allow_status: Any) -> tuple[int, ...]:
    """The allowed status codes: some of 0, 1 and 3 (status 2 rows are NaN: never a pose)."""
    try:
        codes = None if isinstance(allow_status, str) else list(allow_status)
    except TypeError:
        codes = None
    if codes is None or any(isinstance(c, bool) or c not in _STATUS_NAMES for c in codes):
        raise InvalidInputError(
            f"allow_status: expected some of the status codes 0, 1, 3 (status 2 rows are NaN "
            f"and can never be timed), got {allow_status!r}",
            "allow_status",
        )
    return tuple(int(c) for c in codes)


def _limits(name: str, value: Any, n: int) -> np.ndarray:
    array = as_float_array(name, value)
    if array.ndim == 0:
        array = np.full(n, float(array))
    elif array.shape != (n,):
        raise ShapeError(f"{name}: expected a number or shape ({n},), got {array.shape}")
    bad = ~(np.isfinite(array) & (array > 0))
    if bad.any():
        k = int(np.argmax(bad))
        where = "" if np.ndim(value) == 0 else f"entry [{k}] "
        raise InvalidInputError(
            f"{name}: {where}is {array[k]}; a limit must be finite and > 0", name, (k,), array[k]
        )
    # A limit near the largest double binds no motion, but the law's values near it would
    # round past it to inf: cut where no motion can need more.
    return np.minimum(array, _LARGEST_LIMIT)


def _refuse_spread(name: str, limits: np.ndarray) -> None:
    """Refuses per-joint limits more than ``2^_SPREAD`` apart: toppra solves the law in one time
    unit, in which the smallest and the largest of them cannot both be represented."""
    low, high = float(limits.min()), float(limits.max())
    if math.log2(high) - math.log2(low) > _SPREAD:
        raise InvalidInputError(
            f"{name}: the per-joint limits {low:g} to {high:g} are more than 2^{_SPREAD} apart, "
            "more than the time law resolves; a limit that large binds no motion: give a "
            "smaller one",
            name,
            (int(np.argmax(limits)),),
            high,
        )


def _step(dt: Any) -> float | None:
    if dt is None:
        return None
    if isinstance(dt, bool) or not isinstance(dt, numbers.Real):
        raise InvalidInputError(f"dt: expected None or a number > 0, got {dt!r}")
    step = float(dt)
    if not (math.isfinite(step) and step > 0):
        raise InvalidInputError(f"dt: expected None or a finite number > 0, got {dt!r}")
    return step


def _unwrapped(theta: np.ndarray) -> np.ndarray:
    """Joint angles plus multiples of 2 pi, so that each step along the path is the short way
    round (in ``[-pi, pi)``); the first row as it is."""
    turns = -np.floor((np.diff(theta, axis=0) + np.pi) / (2 * np.pi))
    shift = np.concatenate([np.zeros((1, theta.shape[1])), np.cumsum(turns, axis=0)])
    return theta + 2 * np.pi * shift


def _grid(knot_times: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Every ``step`` seconds from 0, the end, and the knot times; the index of each knot."""
    end = float(knot_times[-1])
    ticks_per_motion = end / step  # inf for a dt far below the duration
    if not ticks_per_motion < MAX_SAMPLES:
        raise InvalidInputError(
            f"dt: {step} s over {end:.6g} s gives more than {MAX_SAMPLES} samples", "dt"
        )
    count = math.floor(ticks_per_motion) + 1
    ticks = np.arange(count) * step
    # A tick within rounding of a knot time is that knot's sample.
    near = np.searchsorted(knot_times, ticks)
    close = np.zeros(count, dtype=bool)
    tol = 1e-9 * step
    for offset in (0, -1):
        j = np.clip(near + offset, 0, len(knot_times) - 1)
        close |= np.abs(knot_times[j] - ticks) <= tol
    times = np.union1d(ticks[~close], knot_times)
    return times, np.searchsorted(times, knot_times)


def _sampled(law, times, knot_sample, point) -> Trajectory:
    """The trajectory sampled at ``times``, knot ``j`` at ``times[knot_sample[j]]`` exactly."""
    theta, velocity, accel = law(times)
    if law.spline is not None:
        theta[knot_sample], velocity[knot_sample], accel[knot_sample] = law.at_knots()
    velocity[0] = velocity[-1] = 0.0  # from rest to rest
    return Trajectory(
        times=times,
        joint_angles=theta,
        joint_velocities=velocity,
        joint_accelerations=accel,
        waypoints=np.asarray(knot_sample[point], dtype=np.int64),
        _law=law,
    )
