"""A 50-digit mpmath oracle of the geometric sweep, written from the method's description alone.

This is a test oracle (no tests in it): ``tests/test_exact_scale.py`` checks the core against it
on arms whose links differ by up to eight decades. It implements the sweep as the project
describes it, sharing no code with the core or with ``reference.py``:

1. Seed forward kinematics: the seed's joint points ``old_0 = 0, ..., old_n``.
2. Target check: ``|t|`` outside ``[r_n - tol, R_n + tol]`` (``tol = 1e-12 R_n``) is unreachable,
   and is either refused (status 2) or clamped to its nearest workspace circle (status 1; a
   target at the origin goes along the seed's end-effector direction, or +x). Here
   ``R_k = l_1 + ... + l_k`` and ``r_k = max(0, 2 max(l_1..l_k) - R_k)``.
3. Walk back from ``new_n = t``: for ``k = n-1 .. 2``, ``new_k`` is the point at ``l_{k+1}`` from
   ``new_{k+1}`` toward ``old_k`` (along the old link ``old_k - old_{k+1}`` if ``old_k`` is
   ``new_{k+1}``). If it lies outside ``R_k`` or inside ``r_k`` it is replaced by the
   intersection of circle(``new_{k+1}``, ``l_{k+1}``) with circle(0, that radius) nearer to
   ``old_k``.
4. Fold: once a joint ``k`` lies on a reach circle (the target on ``|t| >= R_n`` or
   ``|t| <= r_n``, or a joint that step 3 put on a circle, or whose step landed exactly on one),
   the pose of links ``1..k`` is unique and is written down: all along ``new_k`` on the outer
   circle; on the inner circle the longest link (the first of equal ones) along ``new_k`` and
   the others back toward the base.
5. Closure: ``new_1`` is the intersection of circle(0, ``l_1``) and circle(``new_2``, ``l_2``)
   nearer to ``old_1``; on an exact tie the counter-clockwise one (left of the ray from 0 to
   ``new_2``); if ``new_2 = 0``, ``l_1`` along ``old_1``.

Besides the joint points, :func:`sweep` reports how well-conditioned the row is, so that a test
can leave out rows where no float64 implementation can be expected to follow the exact one:

- ``margin``: the smallest distance, in units of ``R_n``, between a quantity the sweep compares
  and the threshold it compares it with (a joint's distance from the base against its reach
  radii, the target's against the tolerance band, the two branches of an intersection against
  each other). Within a few ulps of a threshold a float64 run may branch the other way, and the
  two branches differ by up to ``sqrt(margin)``.
- ``gain``: an estimate of how many roundings of size ``eps R_n`` the joint points accumulate.
  A step toward the old joint amplifies the error of ``new_{k+1}`` across the step by
  ``|l_{k+1} / |old_k - new_{k+1}| - 1|``; a circle intersection by ``1 / sin`` of the angle
  between the circles (near tangency that is ``sqrt(R / gap)``).

The same code runs in float64 (``arithmetic="float"``), with a circle intersection that stays
accurate when one radius is far smaller than the other: the test uses that twin to show that the
tolerances it asks of the core are reachable in double precision.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import mpmath

__all__ = ["DIGITS", "REACH_TOL", "Sweep", "annulus", "end_effector", "forward", "sweep"]

DIGITS = 50
"""Significant digits of the oracle."""
REACH_TOL = 1e-12
"""A target this far (times ``R_n``) outside the workspace still counts as on its boundary."""
SOLVED, CLAMPED, UNREACHABLE = 0, 1, 2


@dataclass(frozen=True)
class _Arithmetic:
    num: Callable[[float], Any]
    sqrt: Callable[[Any], Any]
    hypot: Callable[[Any, Any], Any]
    cos: Callable[[Any], Any]
    sin: Callable[[Any], Any]


_MP = _Arithmetic(mpmath.mpf, mpmath.sqrt, mpmath.hypot, mpmath.cos, mpmath.sin)
_FLOAT = _Arithmetic(float, math.sqrt, math.hypot, math.cos, math.sin)


@dataclass(frozen=True)
class Sweep:
    """One target swept by the oracle.

    Attributes
    ----------
    points : list of (x, y)
        ``n + 1`` joint points, base first (mpmath numbers, or floats for the float64 twin);
        empty when the target is unreachable under ``unreachable="nan"``.
    status : int
        0 solved, 1 clamped, 2 unreachable.
    goal : (x, y)
        Where the end effector must be: the target, its clamped point, or (a target within
        the tolerance outside the workspace) the point of the reach circle in its direction.
    margin : float
        Smallest distance of a branch decision from its threshold, in units of ``R_n``.
    gain : float
        Estimated number of ``eps R_n`` roundings the joint points carry (see the module doc).
    fold : tuple of (int, str) or None
        ``(k, "outer" | "inner")`` where the pose was folded onto a reach circle, else None.
    """

    points: list
    status: int
    goal: tuple
    margin: float
    gain: float
    fold: tuple | None


def annulus(lengths: Sequence[float], arithmetic: _Arithmetic = _MP) -> tuple[list, list]:
    """``R_k`` and ``r_k`` for ``k = 1..n`` (exact sums at 50 digits)."""
    outer, inner, total, longest = [], [], arithmetic.num(0.0), arithmetic.num(0.0)
    for length in lengths:
        value = arithmetic.num(float(length))
        total, longest = total + value, max(longest, value)
        outer.append(total)
        inner.append(max(arithmetic.num(0.0), 2 * longest - total))
    return outer, inner


def forward(lengths: Sequence[float], q: Sequence[float], arithmetic: _Arithmetic = _MP) -> list:
    """Joint points ``(n + 1)`` of link angles ``q``, base first, evaluated at 50 digits."""
    with mpmath.workdps(DIGITS):
        x, y = arithmetic.num(0.0), arithmetic.num(0.0)
        points = [(x, y)]
        for length, angle in zip(lengths, q):
            value, angle = arithmetic.num(float(length)), arithmetic.num(float(angle))
            x, y = x + value * arithmetic.cos(angle), y + value * arithmetic.sin(angle)
            points.append((x, y))
        return points


def end_effector(lengths: Sequence[float], q: Sequence[float]) -> tuple:
    """End effector of link angles ``q`` at 50 digits."""
    return forward(lengths, q)[-1]


class _Row:
    """The running state of one sweep: arithmetic, scale, margin and gain."""

    def __init__(self, arithmetic: _Arithmetic, reach) -> None:
        self.ar = arithmetic
        self.reach = reach
        self.margin = math.inf
        self.gain = 1.0

    def note(self, distance) -> None:
        """A decision was taken ``distance`` away from its threshold."""
        self.margin = min(self.margin, float(abs(distance) / self.reach))

    def amplify(self, factor: float) -> None:
        """The previous joint's error is multiplied by ``factor``; one more rounding is added."""
        self.gain = self.gain * max(1.0, factor) + 1.0

    def along(self, radius, dx, dy) -> tuple:
        """The point at ``radius`` in direction ``(dx, dy)``, or on +x if that is zero."""
        norm = self.ar.hypot(dx, dy)
        if norm == 0:
            return radius, radius * 0
        return radius * (dx / norm), radius * (dy / norm)

    def intersect(self, r1, cx, cy, r2, ox, oy) -> tuple:
        """Intersection of circle(0, ``r1``) and circle(``c``, ``r2``) nearer to ``o``.

        The chord's foot is measured from the centre of the smaller circle, so that neither
        ``r1 - a`` nor ``r2 - b`` loses the small radius to cancellation.
        """
        ar = self.ar
        d = ar.hypot(cx, cy)
        if d == 0:  # only when r1 == r2: keep the old joint's direction
            self.gain = math.inf
            return self.along(r1, ox, oy)
        ux, uy = cx / d, cy / d
        if r1 <= r2:
            a = (r1 * r1 + (d - r2) * (d + r2)) / (2 * d)
            h = ar.sqrt(max((r1 - a) * (r1 + a), 0 * a))
            fx, fy = a * ux, a * uy
        else:
            b = (r2 * r2 + (d - r1) * (d + r1)) / (2 * d)
            h = ar.sqrt(max((r2 - b) * (r2 + b), 0 * b))
            fx, fy = cx - b * ux, cy - b * uy
        px, py = fx - h * uy, fy + h * ux  # counter-clockwise of the ray 0 -> c
        mx, my = fx + h * uy, fy - h * ux
        dp = (px - ox) ** 2 + (py - oy) ** 2
        dm = (mx - ox) ** 2 + (my - oy) ** 2
        if 2 * h > 1e-13 * self.reach:  # the branches differ: how near a tie was the choice
            self.note((ox - fx) * -uy + (oy - fy) * ux)
        sine = float(h * d / (r1 * r2))
        self.amplify(math.inf if sine == 0 else 1.0 / sine)
        return (px, py) if dp <= dm else (mx, my)

    def fold(self, lengths, k, x, y, outer_k, inner_k, rho, *, decided=False) -> tuple | None:
        """If joint ``k`` at ``(x, y)`` (distance ``rho``) is on a reach circle: the unique pose
        of joints ``0..k`` and which circle, else None. ``decided``: ``rho`` is a circle's
        radius by construction (a clamped target), not a computed distance."""
        ar = self.ar
        if not decided:
            self.note(rho - outer_k)
            if inner_k > 0:
                self.note(rho - inner_k)
        if rho >= outer_k:
            signs, kind = [1] * k, "outer"
        elif inner_k > 0 and rho <= inner_k:
            longest = max(range(k), key=lambda j: (lengths[j], -j))
            signs, kind = [1 if j == longest else -1 for j in range(k)], "inner"
        else:
            return None
        ux, uy = self.along(ar.num(1.0), x, y)
        px, py = ar.num(0.0), ar.num(0.0)
        points = [(px, py)]
        for j in range(k):
            px, py = px + signs[j] * lengths[j] * ux, py + signs[j] * lengths[j] * uy
            points.append((px, py))
        return points, kind


def sweep(
    lengths: Sequence[float],
    seed: Sequence[float],
    target: Sequence[float],
    *,
    unreachable: str = "nan",
    arithmetic: str = "mp",
) -> Sweep:
    """Sweep one target from ``seed`` (link angles), at 50 digits or (``"float"``) in float64.

    Parameters
    ----------
    lengths : (n,) floats
    seed : (n,) floats
        Seed link angles, radians.
    target : (2,) floats
    unreachable : {"nan", "clamp"}
    arithmetic : {"mp", "float"}

    Returns
    -------
    Sweep
    """
    ar = {"mp": _MP, "float": _FLOAT}[arithmetic]
    with mpmath.workdps(DIGITS):
        return _sweep(ar, lengths, seed, target, unreachable)


def _sweep(ar: _Arithmetic, lengths, seed, target, unreachable) -> Sweep:
    n = len(lengths)
    ls = [ar.num(float(v)) for v in lengths]
    outer, inner = annulus(lengths, ar)
    reach = outer[-1]
    row = _Row(ar, reach)
    old = forward(lengths, seed, ar)
    cx, cy = ar.num(float(target[0])), ar.num(float(target[1]))
    rho = ar.hypot(cx, cy)
    tol = ar.num(REACH_TOL) * reach
    row.note(rho - (reach + tol))
    if inner[-1] > 0:
        row.note(rho - (inner[-1] - tol))
    status = SOLVED
    if rho > reach + tol or rho < inner[-1] - tol:
        if unreachable != "clamp":
            return Sweep([], UNREACHABLE, (math.nan, math.nan), row.margin, row.gain, None)
        status = CLAMPED
        rho = reach if rho > reach + tol else inner[-1]
        if ar.hypot(cx, cy) > 0:
            cx, cy = row.along(rho, cx, cy)
        else:
            cx, cy = row.along(rho, *old[n])
    new = [None] * (n + 1)
    new[n] = (cx, cy)
    folded = row.fold(ls, n, cx, cy, outer[-1], inner[-1], rho, decided=status == CLAMPED)
    k = n
    while folded is None and k > 2:
        k -= 1  # place joint k; link k+1 is ls[k]
        step, (ox, oy) = ls[k], old[k]
        dx, dy = ox - cx, oy - cy
        dist = ar.hypot(dx, dy)
        if dist == 0:  # no direction: keep the old link's direction
            dx, dy = ox - old[k + 1][0], oy - old[k + 1][1]
            dist = ar.hypot(dx, dy)
        row.amplify(abs(float(step / dist) - 1.0))
        nx, ny = cx + step * (dx / dist), cy + step * (dy / dist)
        rho = ar.hypot(nx, ny)
        if rho > outer[k - 1] or rho < inner[k - 1]:
            radius = outer[k - 1] if rho > outer[k - 1] else inner[k - 1]
            nx, ny = row.intersect(radius, cx, cy, step, ox, oy)
        new[k] = (nx, ny)
        folded = row.fold(ls, k, nx, ny, outer[k - 1], inner[k - 1], rho)
        cx, cy = nx, ny
    if folded is None:
        new[1] = row.intersect(ls[0], cx, cy, ls[1], *old[1])
        new[0] = (ar.num(0.0), ar.num(0.0))
        fold = None
    else:
        base, kind = folded
        new[: k + 1] = base
        fold = (k, kind)
    return Sweep(new, status, new[n], row.margin, row.gain, fold)
