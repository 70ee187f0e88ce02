"""Time laws for plans: the time-optimal motion through a plan's poses within velocity and
acceleration limits (needs ``planarik[timing]``: toppra).

A plan says where the arm is at each path point, not when. :func:`retime` gives it a time law:

1. **The joint path.** The plan's joint angles ``theta`` (``theta_1 = q_1``,
   ``theta_k = q_k - q_(k-1)``), unwrapped along the path (a step of more than pi is taken the
   short way round), are joined by a cubic spline (scipy's not-a-knot ``CubicSpline``, through
   toppra's ``SplineInterpolator``) in the path parameter ``s``: the cumulative joint-space
   chord length ``|theta_(i+1) - theta_i|``, scaled to ``[0, 1]``. The spline goes through every
   planned pose, in order; consecutive equal poses are one point of it.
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
from .angles import to_joint_angles, to_link_angles
from .errors import InvalidInputError, PlanarikError, ShapeError

__all__ = ["GRID_POINTS", "MAX_SAMPLES", "Trajectory", "retime"]

GRID_POINTS = 2000
"""About how many grid points toppra's TOPP-RA gets for a path (at least one per spline piece)."""
MAX_SAMPLES = 10**8
"""More samples than this (a ``dt`` far below the duration) are refused rather than allocated."""
_TIME_MARGIN = 1e-12
"""Relative time added on top of the exact stretch, so that rounding cannot put a sample above a
limit."""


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
        first exactly).
    joint_velocities : (K, n) float64
        ``d theta / dt``, rad/s; zero at the first and last sample.
    joint_accelerations : (K, n) float64
        ``d^2 theta / dt^2``, rad/s^2, just after each sample time (the acceleration of a
        time-optimal law jumps; at the last sample, the value just before it).
    waypoints : (M,) int64
        ``times[waypoints[i]]`` is when the arm is at the plan's point ``i``; consecutive equal
        poses share a sample.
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
) -> Trajectory:
    """The time-optimal motion through every pose of ``plan``, from rest to rest.

    Parameters
    ----------
    plan : Plan or (M, n) array of link angles
        A plan from :meth:`PlanarArm.plan` (its ``link_angles``), or link angles, radians.
        Every row must be a pose: a plan with unreachable points (NaN rows, status 2) is
        refused; plan with ``unreachable="clamp"`` or drop those points.
    max_velocity, max_acceleration : float or (n,) float
        Limits on each joint's speed (rad/s) and acceleration (rad/s^2): one for all joints or
        one per joint, each finite and > 0.
    dt : float or None
        None: one sample per planned point (``times[waypoints]`` is all of ``times``). A
        number > 0: a sample every ``dt`` seconds from 0, the end, and every planned point
        (so each planned point is still a sample of its own).

    Returns
    -------
    Trajectory

    Raises
    ------
    InvalidInputError
        A NaN or infinite row, a limit that is not a finite number > 0, a bad ``dt``.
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
    q = _link_angles(plan)
    m, n = q.shape
    vmax = _limits("max_velocity", max_velocity, n)
    amax = _limits("max_acceleration", max_acceleration, n)
    step = _step(dt)
    theta = _unwrapped(to_joint_angles(q))
    # Consecutive equal poses are one point of the spline (its parameter must increase).
    chord = np.linalg.norm(np.diff(theta, axis=0), axis=1)
    keep = np.concatenate([[True], chord > 0])
    knots = theta[keep]
    point = np.cumsum(keep) - 1  # which kept knot each planned point is
    if len(knots) == 1:  # nothing moves: one sample, at rest
        law = _TimeLaw.at_rest(knots[0])
        return _sampled(law, np.zeros(1), np.zeros(1, dtype=np.int64), point)
    length = np.concatenate([[0.0], np.cumsum(chord[keep[1:]])])
    s_knots = length / length[-1]
    s_knots[-1] = 1.0
    law = _time_law(s_knots, knots, vmax, amax)
    if step is None:
        times, knot_sample = law.knot_times, np.arange(len(knots))
    else:
        times, knot_sample = _grid(law.knot_times, step)
    return _sampled(law, times, knot_sample, point)


def _link_angles(plan: Any) -> np.ndarray:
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
            "unreachable='clamp', or drop the unreachable points"
        )
    return q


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
        raise InvalidInputError(f"{name}: {where}is {array[k]}; a limit must be finite and > 0")
    return array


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


def _toppra():
    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("planarik.retime needs toppra: pip install 'planarik[timing]'") from exc
    return toppra


def _time_law(s_knots, knots, vmax, amax) -> _TimeLaw:
    ta = _toppra()
    path = ta.SplineInterpolator(s_knots, knots)
    pieces = len(s_knots) - 1
    per_piece = max(1, math.ceil(GRID_POINTS / pieces))
    frac = np.arange(per_piece) / per_piece
    grid = (s_knots[:-1, None] + np.diff(s_knots)[:, None] * frac).ravel()
    grid = np.append(grid, 1.0)
    velocity = ta.constraint.JointVelocityConstraint(vmax)
    acceleration = ta.constraint.JointAccelerationConstraint(
        amax, discretization_scheme=ta.constraint.DiscretizationType.Interpolation
    )
    instance = ta.algorithm.TOPPRA(
        [velocity, acceleration],
        path,
        gridpoints=grid,
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    code = instance.problem_data.return_code
    if sd is None or code != ta.algorithm.ParameterizationReturnCode.Ok or np.isnan(sd).any():
        raise PlanarikError(f"retime: toppra found no time law for this path ({code})")
    sd = np.maximum(np.asarray(sd, dtype=np.float64), 0.0)
    sd[0] = sd[-1] = 0.0  # from rest to rest, exactly
    knot_index = np.arange(len(s_knots)) * per_piece
    return _TimeLaw(path.cspl, grid, sd, knot_index, knots, vmax, amax)


class _TimeLaw:
    """``theta(s(t))`` with ``s(t)`` piecewise quadratic (constant ``s''`` per grid interval),
    stretched in time by ``scale`` so that it stays within the limits everywhere."""

    def __init__(self, spline, grid, sd, knot_index, knots, vmax, amax):
        self.spline, self.grid, self.sd = spline, grid, sd
        self.knots, self.knot_index = knots, knot_index
        ds = np.diff(grid)
        x = sd**2
        self.u = (x[1:] - x[:-1]) / (2 * ds)  # s'' on each grid interval
        self.t_grid = np.concatenate([[0.0], np.cumsum(2 * ds / (sd[:-1] + sd[1:]))])
        self.scale = self._stretch(ds, x, vmax, amax) * (1 + _TIME_MARGIN)
        self.knot_times = self.scale * self.t_grid[knot_index]
        self.knot_times[0] = 0.0

    @classmethod
    def at_rest(cls, pose):
        law = cls.__new__(cls)
        law.knots = pose[None, :]
        law.knot_times = np.zeros(1)
        law.scale = 1.0
        law.spline = None
        return law

    def _stretch(self, ds, x, vmax, amax) -> float:
        """The smallest time stretch (>= 1) that brings the exact maxima within the limits.

        On grid interval ``[s_i, s_i + w_max]``: ``s'^2 = x_i + 2 u_i w`` and the spline's
        ``theta'(s_i + w) = d1 + d2 w + d3 w^2 / 2``, so the acceleration
        ``theta'' s'^2 + theta' s''`` is the quadratic ``a0 + a1 w + a2 w^2``; the speed is
        extreme at the ends and where the acceleration is zero.
        """
        s0 = self.grid[:-1]
        d1, d2, d3 = (self.spline(s0, k) for k in (1, 2, 3))
        xi, u, w_max = x[:-1, None], self.u[:, None], ds[:, None]
        a0 = d2 * xi + d1 * u
        a1 = d3 * xi + 3 * u * d2
        a2 = 2.5 * u * d3
        candidates = [np.zeros_like(a0), np.broadcast_to(w_max, a0.shape)]
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = -a1 / (2 * a2)
            disc = np.sqrt(a1 * a1 - 4 * a0 * a2)
            roots = [(-a1 + disc) / (2 * a2), (-a1 - disc) / (2 * a2), -a0 / a1]
        inside = [np.where((w > 0) & (w < w_max), w, 0.0) for w in (vertex, *roots)]
        accel_peak = np.max([np.abs(a0 + a1 * w + a2 * w * w) for w in (*candidates, inside[0])], 0)
        speed = [
            np.abs(d1 + d2 * w + 0.5 * d3 * w * w) * np.sqrt(np.maximum(xi + 2 * u * w, 0.0))
            for w in (*candidates, *inside[1:])
        ]
        speed_peak = np.max(speed, 0)
        ratio_v = float(np.max(speed_peak / vmax))
        ratio_a = float(np.max(accel_peak / amax))
        return max(1.0, ratio_v, math.sqrt(ratio_a))

    def __call__(self, times: np.ndarray):
        if self.spline is None:
            zeros = np.zeros((len(times), self.knots.shape[1]))
            return np.broadcast_to(self.knots, zeros.shape).copy(), zeros, zeros.copy()
        tu = np.clip(times, 0.0, self.knot_times[-1]) / self.scale
        last = len(self.u) - 1
        i = np.clip(np.searchsorted(self.t_grid, tu, side="right") - 1, 0, last)
        h = tu - self.t_grid[i]
        sd0, u = self.sd[i], self.u[i]
        s = np.clip(self.grid[i] + h * sd0 + 0.5 * h * h * u, self.grid[i], self.grid[i + 1])
        sdot = np.maximum(sd0 + h * u, 0.0)
        end = times >= self.knot_times[-1]  # at rest at the end, exactly
        s[end], sdot[end] = self.grid[-1], 0.0
        return self._state(s, sdot, u)

    def at_knots(self):
        """The state at the knots themselves, exactly: the planned poses, at their speed."""
        g = self.knot_index
        u = self.u[np.minimum(g, len(self.u) - 1)]  # the last knot: the value just before it
        _, velocity, accel = self._state(self.grid[g], self.sd[g], u)
        return self.knots.copy(), velocity, accel

    def _state(self, s, sdot, u):
        theta = self.spline(s)
        d1, d2 = self.spline(s, 1), self.spline(s, 2)
        k = self.scale
        velocity = d1 * (sdot / k)[:, None]
        accel = (d2 * (sdot * sdot)[:, None] + d1 * u[:, None]) / (k * k)
        return theta, velocity, accel


def _grid(knot_times: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Every ``step`` seconds from 0, the end, and the knot times; the index of each knot."""
    end = float(knot_times[-1])
    count = math.floor(end / step) + 1
    if count > MAX_SAMPLES:
        raise InvalidInputError(
            f"dt: {step} s over {end:.6g} s gives {count} samples, more than {MAX_SAMPLES}"
        )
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
