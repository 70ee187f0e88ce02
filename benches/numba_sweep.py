"""The geometric sweep (docs/method.md) as one scalar kernel, run two ways: compiled by Numba
(:func:`sweep_numba`, the strongest pure-Python rival) and by the interpreter
(:func:`sweep_python`, the plain per-target loop). Both are speed peers, not test oracles: the
tests check the core against ``tests/reference.py`` (NumPy, vectorised over targets) and
``tests/mpmath_sweep.py`` (50 digits), and never import this module.

Written as a careful user would: ``@njit(parallel=True)`` with ``prange`` over blocks of rows,
one ``(n+1)``-point work array per block (never per row), angles written straight into the
output, and lengths as ``sqrt(x*x + y*y)`` (libm's ``hypot`` is slower; the core avoids it
too). ``fastmath=False`` keeps IEEE semantics. The kernel uses only ``math`` on scalars, which
Numba compiles and the interpreter runs as they are, so the formulas are written once here.
Numba is imported lazily; check :func:`available` first.
"""

from __future__ import annotations

import math

import numpy as np

#: Targets this far (relative to R_n) outside the annulus still count as reachable.
REACH_TOL = 1e-12
_KERNEL = None
#: Blocks per thread: enough to balance uneven rows, few enough to amortise the work arrays.
_BLOCKS_PER_THREAD = 4


def _kernels(helper, row):
    """The sweep of one row: ``annuli`` and ``solve_row``, the small functions wrapped by
    ``helper`` and the two entry points by ``row`` (Numba's ``njit``, or nothing)."""

    @helper
    def length(dx, dy):
        # As planarik's core does: libm's hypot would cost this rival a fifth of its time.
        return math.sqrt(dx * dx + dy * dy)

    @helper
    def along(radius, dx, dy):
        """The point at ``radius`` in direction ``(dx, dy)``, or on +x if that is zero."""
        norm = length(dx, dy)
        if norm == 0:
            return radius * 1.0, 0.0
        return radius * (dx / norm), radius * (dy / norm)

    @helper
    def intersect(r1, cx, cy, r2, ox, oy):
        """Circle(0, r1) and circle(c, r2): the crossing nearer to ``o`` (the counter-clockwise
        one on a tie; ``c == 0`` keeps ``o``'s direction)."""
        d = length(cx, cy)
        if d == 0:
            return along(r1, ox, oy)
        a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d)
        h = math.sqrt(max((r1 - a) * (r1 + a), 0.0))
        ux, uy = cx / d, cy / d
        px, py = a * ux - h * uy, a * uy + h * ux
        mx, my = a * ux + h * uy, a * uy - h * ux
        dp = (px - ox) * (px - ox) + (py - oy) * (py - oy)
        dm = (mx - ox) * (mx - ox) + (my - oy) * (my - oy)
        if dp <= dm:
            return px, py
        return mx, my

    @helper
    def fold(out, lengths, k, x, y, outer, inner, rho):
        """Whether joint ``k`` at ``(x, y)``, ``rho`` from the base, is on a reach circle; then
        links ``1..k`` get their one pose: all along it on the outer circle, on the inner one
        the longest link (the first of equal ones) along it and the others back."""
        if rho >= outer:
            toward = math.atan2(y, x)
            for j in range(k):
                out[j] = toward
            return True
        if inner > 0 and rho <= inner:
            longest = 0
            for j in range(1, k):
                if lengths[j] > lengths[longest]:
                    longest = j
            toward, back = math.atan2(y, x), math.atan2(-y, -x)
            for j in range(k):
                out[j] = toward if j == longest else back
            return True
        return False

    @row
    def annuli(lengths, outer, inner):
        """``R_k = l_1 + ... + l_k`` and ``r_k = max(0, 2 max(l_1..l_k) - R_k)`` into the two."""
        total, longest = 0.0, 0.0
        for k in range(len(lengths)):
            total, longest = total + lengths[k], max(longest, lengths[k])
            outer[k], inner[k] = total, max(0.0, 2.0 * longest - total)

    @row
    def solve_row(lengths, outer, inner, seed, cx, cy, clamp, tol, ox, oy, out):
        """Sweep target ``(cx, cy)`` from ``seed`` into ``out``; ``ox, oy`` (n+1) are scratch.
        Returns the status: 0 solved, 1 clamped, 2 unreachable (``out`` all NaN)."""
        n = len(lengths)
        ox[0], oy[0] = 0.0, 0.0
        for i in range(n):
            ox[i + 1] = ox[i] + lengths[i] * math.cos(seed[i])
            oy[i + 1] = oy[i] + lengths[i] * math.sin(seed[i])
        rho = length(cx, cy)
        far, near = rho > outer[n - 1] + tol, rho < inner[n - 1] - tol
        status, goal_rho = 0, rho
        if far or near:
            if not clamp:
                for i in range(n):
                    out[i] = math.nan
                return 2
            status = 1
            goal_rho = outer[n - 1] if far else inner[n - 1]
            if rho > 0:
                cx, cy = cx * (goal_rho / rho), cy * (goal_rho / rho)
            else:  # the seed's end-effector direction, or +x
                cx, cy = along(goal_rho, ox[n], oy[n])
        if fold(out, lengths, n, cx, cy, outer[n - 1], inner[n - 1], goal_rho):
            return status
        for k in range(n - 1, 1, -1):  # joint k (1-based); link k+1 is lengths[k]
            step = lengths[k]
            dx, dy = ox[k] - cx, oy[k] - cy
            dist = length(dx, dy)
            if dist == 0:  # no direction: keep the old link's
                dx, dy = ox[k] - ox[k + 1], oy[k] - oy[k + 1]
                dist = length(dx, dy)
            nx, ny = cx + step * (dx / dist), cy + step * (dy / dist)
            rho = length(nx, ny)
            if rho > outer[k - 1] or rho < inner[k - 1]:
                radius = outer[k - 1] if rho > outer[k - 1] else inner[k - 1]
                nx, ny = intersect(radius, cx, cy, step, ox[k], oy[k])
            out[k] = math.atan2(cy - ny, cx - nx)
            if fold(out, lengths, k, nx, ny, outer[k - 1], inner[k - 1], rho):
                return status
            cx, cy = nx, ny
        x1, y1 = intersect(lengths[0], cx, cy, lengths[1], ox[1], oy[1])
        out[1] = math.atan2(cy - y1, cx - x1)
        out[0] = math.atan2(y1, x1)
        return status

    return annuli, solve_row


_annuli_py, _solve_row_py = _kernels(lambda f: f, lambda f: f)


def available() -> bool:
    """Whether numba can be imported."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _policy(unreachable: str) -> bool:
    """Whether ``unreachable`` asks to clamp."""
    if unreachable not in ("nan", "clamp"):
        raise ValueError(f"unreachable: expected 'nan' or 'clamp', got {unreachable!r}")
    return unreachable == "clamp"


def sweep_python(lengths, seed, target, unreachable="nan"):
    """Solve one target with the kernel run by the interpreter (lists and ``math`` only).

    Parameters
    ----------
    lengths, seed : (n,) sequences of float
    target : (2,) sequence of float
    unreachable : {"nan", "clamp"}

    Returns
    -------
    link_angles : list of n floats
    status : int
    """
    clamp = _policy(unreachable)
    lengths, seed = [float(v) for v in lengths], [float(v) for v in seed]
    n = len(lengths)
    outer, inner, out = [0.0] * n, [0.0] * n, [0.0] * n
    _annuli_py(lengths, outer, inner)
    tx, ty = float(target[0]), float(target[1])
    tol = REACH_TOL * outer[-1]
    status = _solve_row_py(
        lengths, outer, inner, seed, tx, ty, clamp, tol, [0.0] * (n + 1), [0.0] * (n + 1), out
    )
    return out, status


def _build():
    """Compile-on-first-call kernel (numba is imported only here)."""
    import numba
    from numba import njit, prange

    annuli, solve_row = _kernels(
        njit(fastmath=False, cache=False, inline="always"), njit(fastmath=False, cache=False)
    )

    @njit(parallel=True, fastmath=False, cache=False)
    def kernel(lengths, seeds, targets, clamp, out, status):
        rows, n = seeds.shape
        outer, inner = np.empty(n), np.empty(n)
        annuli(lengths, outer, inner)
        tol = REACH_TOL * outer[n - 1]
        blocks = min(rows, _BLOCKS_PER_THREAD * numba.get_num_threads())
        for b in prange(blocks):
            ox, oy = np.empty(n + 1), np.empty(n + 1)
            for r in range(b * rows // blocks, (b + 1) * rows // blocks):
                tx, ty = targets[r, 0], targets[r, 1]
                status[r] = solve_row(
                    lengths, outer, inner, seeds[r], tx, ty, clamp, tol, ox, oy, out[r]
                )

    return kernel


def sweep_numba(lengths, seeds, targets, unreachable="nan", threads=None):
    """Solve ``targets`` from per-row ``seeds`` with the Numba kernel.

    Parameters
    ----------
    lengths : (n,) float64
    seeds : (B, n) float64
        One seed per row (no shared-seed shortcut: this is the per-row baseline).
    targets : (B, 2) float64
    unreachable : {"nan", "clamp"}
    threads : int, optional
        Passed to ``numba.set_num_threads`` before the call; None leaves it unchanged.

    Returns
    -------
    link_angles : (B, n) float64
    status : (B,) uint8
    """
    global _KERNEL
    import numba

    clamp = _policy(unreachable)
    if _KERNEL is None:
        _KERNEL = _build()
    if threads is not None:
        numba.set_num_threads(threads)
    lengths = np.ascontiguousarray(lengths, dtype=np.float64)
    seeds = np.ascontiguousarray(seeds, dtype=np.float64)
    targets = np.ascontiguousarray(targets, dtype=np.float64)
    if seeds.ndim != 2 or seeds.shape[1] != lengths.size or targets.shape != (len(seeds), 2):
        raise ValueError(
            f"seeds (B, n) and targets (B, 2) expected, got {seeds.shape}, {targets.shape}"
        )
    out = np.empty(seeds.shape)
    status = np.empty(len(seeds), dtype=np.uint8)
    _KERNEL(lengths, seeds, targets, clamp, out, status)
    return out, status
