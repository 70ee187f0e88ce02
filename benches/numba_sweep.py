"""The geometric sweep (docs/method.md) as a Numba kernel: the strongest pure-Python rival.

Written as a careful user would: ``@njit(parallel=True)`` with ``prange`` over blocks of rows,
one ``(n+1)``-point work array per block (never per row), angles written straight into the
output, and lengths as ``sqrt(x*x + y*y)`` (libm's ``hypot`` is slower; the core avoids it
too). ``fastmath=False`` keeps IEEE semantics so results match ``tests/reference.py``.
Numba is imported lazily; check :func:`available` first.
"""

from __future__ import annotations

import numpy as np

_KERNEL = None
#: Blocks per thread: enough to balance uneven rows, few enough to amortise the work arrays.
_BLOCKS_PER_THREAD = 4


def available() -> bool:
    """Whether numba can be imported."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _build():
    """Compile-on-first-call kernel (numba is imported only here)."""
    import numba
    from numba import njit, prange

    @njit(fastmath=False, cache=False, inline="always")
    def length(dx, dy):
        # As planarik's core does: libm's hypot would cost this rival a fifth of its time.
        return np.sqrt(dx * dx + dy * dy)

    @njit(fastmath=False, cache=False, inline="always")
    def along(radius, dx, dy):
        norm = length(dx, dy)
        if norm == 0:
            return radius * 1.0, 0.0
        return radius * (dx / norm), radius * (dy / norm)

    @njit(fastmath=False, cache=False, inline="always")
    def intersect(r1, cx, cy, r2, ox, oy):
        d = length(cx, cy)
        if d == 0:
            return along(r1, ox, oy)
        a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d)
        h = np.sqrt(max((r1 - a) * (r1 + a), 0.0))
        ux, uy = cx / d, cy / d
        px, py = a * ux - h * uy, a * uy + h * ux
        mx, my = a * ux + h * uy, a * uy - h * ux
        dp = (px - ox) * (px - ox) + (py - oy) * (py - oy)
        dm = (mx - ox) * (mx - ox) + (my - oy) * (my - oy)
        if dp <= dm:
            return px, py
        return mx, my

    @njit(fastmath=False, cache=False)
    def sweep_row(lengths, outer, inner, seed, cx, cy, ox, oy, out):
        n = lengths.size
        ox[0] = 0.0
        oy[0] = 0.0
        for i in range(n):
            ox[i + 1] = ox[i] + lengths[i] * np.cos(seed[i])
            oy[i + 1] = oy[i] + lengths[i] * np.sin(seed[i])
        for k in range(n - 1, 1, -1):
            step = lengths[k]
            dx, dy = ox[k] - cx, oy[k] - cy
            dist = length(dx, dy)
            if dist == 0:
                dx, dy = ox[k] - ox[k + 1], oy[k] - oy[k + 1]
                dist = length(dx, dy)
            nx, ny = cx + step * (dx / dist), cy + step * (dy / dist)
            rho = length(nx, ny)
            if rho > outer[k - 1] or rho < inner[k - 1]:
                radius = outer[k - 1] if rho > outer[k - 1] else inner[k - 1]
                nx, ny = intersect(radius, cx, cy, step, ox[k], oy[k])
            out[k] = np.arctan2(cy - ny, cx - nx)
            cx, cy = nx, ny
        x1, y1 = intersect(lengths[0], cx, cy, lengths[1], ox[1], oy[1])
        out[1] = np.arctan2(cy - y1, cx - x1)
        out[0] = np.arctan2(y1, x1)

    @njit(parallel=True, fastmath=False, cache=False)
    def kernel(lengths, outer, inner, seeds, targets, clamp, tol, out, status):
        rows, n = seeds.shape
        blocks = min(rows, _BLOCKS_PER_THREAD * numba.get_num_threads())
        for b in prange(blocks):
            ox, oy = np.empty(n + 1), np.empty(n + 1)
            for row in range(b * rows // blocks, (b + 1) * rows // blocks):
                cx, cy = targets[row, 0], targets[row, 1]
                rho = length(cx, cy)
                far, near = rho > outer[n - 1] + tol, rho < inner[n - 1] - tol
                status[row] = 0
                if far or near:
                    if not clamp:
                        status[row] = 2
                        out[row, :] = np.nan
                        continue
                    status[row] = 1
                    bound = outer[n - 1] if far else inner[n - 1]
                    if rho > 0:
                        scale = bound / rho
                        cx, cy = cx * scale, cy * scale
                    else:  # the seed's end-effector direction, or +x
                        ex, ey = 0.0, 0.0
                        for i in range(n):
                            ex += lengths[i] * np.cos(seeds[row, i])
                            ey += lengths[i] * np.sin(seeds[row, i])
                        cx, cy = along(bound, ex, ey)
                sweep_row(lengths, outer, inner, seeds[row], cx, cy, ox, oy, out[row])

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

    if unreachable not in ("nan", "clamp"):
        raise ValueError(f"unreachable: expected 'nan' or 'clamp', got {unreachable!r}")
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
    outer = np.cumsum(lengths)
    inner = np.maximum(0.0, 2.0 * np.maximum.accumulate(lengths) - outer)
    out = np.empty(seeds.shape)
    status = np.empty(len(seeds), dtype=np.uint8)
    _KERNEL(
        lengths,
        outer,
        inner,
        seeds,
        targets,
        unreachable == "clamp",
        1e-12 * outer[-1],
        out,
        status,
    )
    return out, status
