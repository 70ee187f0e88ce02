"""An independent reference for the geometric sweep (docs/method.md): a test oracle, not API.

A NumPy implementation vectorised over targets (a Python loop over links, arrays of shape ``(b,)``
inside) that shares no code with the Rust core: ``tests/test_parity.py`` checks the core against
it. It is also a speed peer of the core in the benchmarks, which import it from here (benches
depend on tests, never the other way round); the benchmarks' scalar peers, Numba and the plain
interpreter loop, are ``benches/numba_sweep.py``. The other oracle of the sweep,
``tests/mpmath_sweep.py``, is written at 50 digits from the method's description.

It rounds differently from the core (libm ``hypot`` against ``sqrt(x^2 + y^2)``, glibc ``atan2``
against the core's). Once a joint is put on a reach circle the remaining joints follow by tangent
circle intersections, where ``h = sqrt((r - a)(r + a))`` turns a one-ulp difference into ~1e-8:
on such rows the two agree to ~1e-9 rad, on all others to ~1e-12 (``tests/test_parity.py``).

This module lives beside the tests and is not part of the installed package: ``tests/conftest.py``
and ``benches/conftest.py`` put ``tests/`` on ``sys.path``, so both import it as ``reference``.

Conventions: link angles ``q`` (absolute, from the x-axis), joint points
``p_i = p_{i-1} + l_i (cos q_i, sin q_i)``, statuses 0 solved, 1 clamped, 2 unreachable.
"""

from __future__ import annotations

import numpy as np

__all__ = ["annuli", "manipulability_numpy", "plan_numpy", "sweep_numpy"]

SOLVED, CLAMPED, UNREACHABLE = 0, 1, 2
#: Targets this far (relative to R_n) outside the annulus still count as reachable.
REACH_TOL = 1e-12
#: Rows per NumPy chunk are chosen so one chunk's joint arrays stay cache-sized.
_CHUNK_ELEMS = 1 << 18


def _lengths(lengths) -> np.ndarray:
    """Validate link lengths; return them as a float64 ``(n,)`` array."""
    lengths = np.asarray(lengths, dtype=np.float64)
    if lengths.ndim != 1 or lengths.size < 2:
        raise ValueError(f"lengths: expected shape (n,) with n >= 2, got {lengths.shape}")
    bad = np.flatnonzero(~np.isfinite(lengths) | (lengths <= 0))
    if bad.size:
        raise ValueError(f"lengths: must be finite and > 0, bad index {bad[0]}")
    return lengths


def _policy(unreachable: str) -> str:
    if unreachable not in ("nan", "clamp"):
        raise ValueError(f"unreachable: expected 'nan' or 'clamp', got {unreachable!r}")
    return unreachable


def annuli(lengths) -> tuple[np.ndarray, np.ndarray]:
    """Reach annuli of the partial chains.

    Returns
    -------
    outer, inner : (n,) float64
        ``R_k = l_1 + ... + l_k`` and ``r_k = max(0, 2 max(l_1..l_k) - R_k)``.
    """
    lengths = _lengths(lengths)
    outer = np.cumsum(lengths)
    inner = np.maximum(0.0, 2.0 * np.maximum.accumulate(lengths) - outer)
    return outer, inner


def _intersect(r1, cx, cy, r2, ox, oy):
    """Intersection of circle(0, r1) and circle(c, r2) nearer to the old joint ``o``.

    All arguments broadcast to ``(b,)``. Returns the point ``(x, y)``. The '+' candidate (counter-
    clockwise of the ray 0 -> c) wins exact ties; ``c == 0`` keeps the old joint's direction.
    """
    d = np.hypot(cx, cy)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d)
        # (r - a)(r + a) rather than r^2 - a^2: near tangency this is the only accurate form.
        h = np.sqrt(np.maximum((r1 - a) * (r1 + a), 0.0))
        ux, uy = cx / d, cy / d
    px, py = a * ux - h * uy, a * uy + h * ux
    mx, my = a * ux + h * uy, a * uy - h * ux
    dp = (px - ox) * (px - ox) + (py - oy) * (py - oy)
    dm = (mx - ox) * (mx - ox) + (my - oy) * (my - oy)
    plus = dp <= dm
    x, y = np.where(plus, px, mx), np.where(plus, py, my)
    centred = d == 0
    if np.any(centred):
        x, y = _along(np.broadcast_to(r1, d.shape), ox, oy, centred, x, y)
    return x, y


def _along(radius, dx, dy, mask, x, y):
    """Where ``mask``: the point at ``radius`` in direction ``(dx, dy)`` (+x if that is 0)."""
    dx, dy = np.broadcast_to(dx, mask.shape)[mask], np.broadcast_to(dy, mask.shape)[mask]
    norm = np.hypot(dx, dy)
    zero = norm == 0
    norm[zero], dx[zero], dy[zero] = 1.0, 1.0, 0.0
    x, y = x.copy(), y.copy()
    x[mask] = radius[mask] * (dx / norm)
    y[mask] = radius[mask] * (dy / norm)
    return x, y


def _sweep_chunk(lengths, outer, inner, seeds, tx, ty, goal_rho):
    """Sweep one chunk. ``seeds`` is ``(b, n)`` or ``(1, n)``; targets ``(b,)``; returns ``(n, b)``.

    Arrays are kept link-major (``(n+1, b)``) so every step of the loop over links reads
    contiguous rows. A row whose joint lands on a reach circle is finished by :func:`_fold`;
    ``goal_rho`` ``(b,)`` is the distance that decides it for the target (a clamped target is on
    its circle by definition, whatever the rounding of its coordinates).
    """
    n = lengths.size
    old = np.zeros((2, n + 1, seeds.shape[0]))
    qt = seeds.T
    old[0, 1:] = np.cumsum(lengths[:, None] * np.cos(qt), axis=0)
    old[1, 1:] = np.cumsum(lengths[:, None] * np.sin(qt), axis=0)
    ox, oy = old
    out = np.empty((n, tx.size))
    cx, cy = tx, ty  # new_{k+1}, starting from new_n = t
    folded = _fold(out, lengths, n, np.zeros(tx.size, bool), tx, ty, outer[-1], inner[-1], goal_rho)
    for k in range(n - 1, 1, -1):  # joint k (1-based); link k+1 is lengths[k]
        step = lengths[k]
        dx, dy = ox[k] - cx, oy[k] - cy
        dist = np.hypot(dx, dy)
        flat = dist == 0
        if np.any(flat):  # no direction: keep the old link's direction old_k - old_{k+1}
            fx = np.broadcast_to(ox[k] - ox[k + 1], flat.shape)
            fy = np.broadcast_to(oy[k] - oy[k + 1], flat.shape)
            dx, dy = np.where(flat, fx, dx), np.where(flat, fy, dy)
            dist = np.where(flat, np.hypot(dx, dy), dist)
        nx, ny = cx + step * (dx / dist), cy + step * (dy / dist)
        rho = np.hypot(nx, ny)
        bad = np.flatnonzero((rho > outer[k - 1]) | (rho < inner[k - 1]))
        if bad.size:
            radius = np.where(rho[bad] > outer[k - 1], outer[k - 1], inner[k - 1])
            okx = np.broadcast_to(ox[k], cx.shape)[bad]
            oky = np.broadcast_to(oy[k], cx.shape)[bad]
            nx[bad], ny[bad] = _intersect(radius, cx[bad], cy[bad], step, okx, oky)
        out[k] = np.where(folded, out[k], np.arctan2(cy - ny, cx - nx))
        folded = _fold(out, lengths, k, folded, nx, ny, outer[k - 1], inner[k - 1], rho)
        cx, cy = nx, ny
    x1, y1 = _intersect(lengths[0], cx, cy, lengths[1], ox[1], oy[1])
    out[1] = np.where(folded, out[1], np.arctan2(cy - y1, cx - x1))
    out[0] = np.where(folded, out[0], np.arctan2(y1, x1))
    return out


def _fold(out, lengths, k, folded, x, y, outer, inner, rho):
    """Rows (not yet folded) whose joint ``k`` at ``(x, y)`` is on its reach circle get the unique
    pose of links ``1..k``: all along ``(x, y)`` on the outer circle; on the inner one the longest
    link along it and the others back. Returns the updated ``folded`` mask.
    """
    on_outer = ~folded & (rho >= outer)
    on_inner = ~folded & ~on_outer & (inner > 0) & (rho <= inner)
    if on_outer.any() or on_inner.any():
        along = np.arctan2(y, x)
        back = np.arctan2(-y, -x)
        longest = int(np.argmax(lengths[:k]))
        for j in range(k):
            out[j] = np.where(on_outer, along, out[j])
            out[j] = np.where(on_inner, along if j == longest else back, out[j])
    return folded | on_outer | on_inner


def _prepare_targets(lengths, outer, inner, seeds, targets, unreachable):
    """Statuses, the targets actually swept (unreachable ones clamped, whatever the policy) and
    their distances from the base (a clamped target's is exactly its circle's radius)."""
    tx, ty = targets[:, 0].copy(), targets[:, 1].copy()
    rho = np.hypot(tx, ty)
    tol = REACH_TOL * outer[-1]
    far, near = rho > outer[-1] + tol, rho < inner[-1] - tol
    status = np.where(far | near, CLAMPED if unreachable == "clamp" else UNREACHABLE, SOLVED)
    status = status.astype(np.uint8)
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(far, outer[-1], inner[-1]) / rho
    move = (far | near) & (rho > 0)
    tx[move] *= scale[move]
    ty[move] *= scale[move]
    zero = (far | near) & (rho == 0)
    if np.any(zero):  # t == 0: the seed end-effector direction, or +x
        ex, ey = _end_effector(lengths, seeds[zero] if seeds.shape[0] > 1 else seeds)
        rad = np.full(zero.shape, inner[-1])
        tx, ty = _along(rad, _spread(ex, zero), _spread(ey, zero), zero, tx, ty)
    goal_rho = np.where(far, outer[-1], np.where(near, inner[-1], rho))
    return tx, ty, status, goal_rho


def _end_effector(lengths, seeds):
    """End effector of ``(b, n)`` seeds by the same left-to-right sum as the sweep's FK."""
    ex = np.cumsum(lengths * np.cos(seeds), axis=1)[:, -1]
    ey = np.cumsum(lengths * np.sin(seeds), axis=1)[:, -1]
    return ex, ey


def _spread(values, mask):
    """Scatter ``values`` (one per True of ``mask``, or one for all) into a mask-shaped array."""
    full = np.zeros(mask.shape)
    full[mask] = values
    return full


def sweep_numpy(lengths, seeds, targets, unreachable="nan", *, inner_check=True):
    """Solve many targets with the geometric sweep, vectorised over targets.

    Parameters
    ----------
    lengths : (n,) float64
        Link lengths, ``n >= 2``, all ``> 0``.
    seeds : (n,) or (B, n) float64
        Seed link angles: one for all targets, or one per target.
    targets : (B, 2) float64
        End-effector targets.
    unreachable : {"nan", "clamp"}
        ``"nan"``: NaN row, status 2; ``"clamp"``: solve for the nearest workspace point, status 1.
    inner_check : bool
        Keep each joint outside its inner reach ``r_k`` (docs/method.md). ``False`` is the paper's
        method as written, with the outer check only, whose closure misses some reachable targets.

    Returns
    -------
    link_angles : (B, n) float64
    status : (B,) uint8
    """
    lengths = _lengths(lengths)
    unreachable = _policy(unreachable)
    n = lengths.size
    targets = np.asarray(targets, dtype=np.float64)
    seeds = np.asarray(seeds, dtype=np.float64)
    if targets.ndim != 2 or targets.shape[1] != 2:
        raise ValueError(f"targets: expected shape (B, 2), got {targets.shape}")
    batch = targets.shape[0]
    if seeds.shape not in ((n,), (batch, n)):
        raise ValueError(f"seeds: expected shape ({n},) or ({batch}, {n}), got {seeds.shape}")
    seeds = seeds.reshape(-1, n)
    outer, inner = annuli(lengths)
    link_angles = np.empty((batch, n))
    status = np.empty(batch, dtype=np.uint8)
    rows = max(256, _CHUNK_ELEMS // (n + 1))
    for lo in range(0, batch, rows):
        sl = slice(lo, min(lo + rows, batch))
        chunk_seeds = seeds if seeds.shape[0] == 1 else seeds[sl]
        prepared = _prepare_targets(lengths, outer, inner, chunk_seeds, targets[sl], unreachable)
        tx, ty, st, goal_rho = prepared
        joint_inner = inner if inner_check else np.zeros_like(inner)
        swept = _sweep_chunk(lengths, outer, joint_inner, chunk_seeds, tx, ty, goal_rho)
        link_angles[sl] = swept.T
        status[sl] = st
    link_angles[status == UNREACHABLE] = np.nan
    return link_angles, status


def manipulability_numpy(lengths, q, wrt="link"):
    """Yoshikawa manipulability ``sqrt(det(J J^T))`` of the end-effector position.

    Computed by Gram-Schmidt on the two rows of ``J``: ``m = |a| |b - (e.b) e|`` with
    ``e = a / |a|``. Unlike ``sqrt(|a|^2 |b|^2 - (a.b)^2)`` it keeps ~1e-14 absolute accuracy
    near singular poses and is never NaN for finite input.

    Parameters
    ----------
    lengths : (n,) float64
    q : (..., n) float64
        Link angles.
    wrt : {"link", "joint"}
        ``"link"``: column i of J is ``l_i (-sin q_i, cos q_i)`` (the paper); ``"joint"``:
        column k is the sum of link columns ``k..n`` (derivatives in joint angles).

    Returns
    -------
    m : (...) float64
    """
    lengths = _lengths(lengths)
    q = np.asarray(q, dtype=np.float64)
    if q.ndim == 0 or q.shape[-1] != lengths.size:
        raise ValueError(f"q: expected shape (..., {lengths.size}), got {q.shape}")
    # Rows of J up to sign (the sign does not change det(J J^T)).
    a, b = lengths * np.sin(q), lengths * np.cos(q)
    if wrt == "joint":
        a = np.cumsum(a[..., ::-1], axis=-1)[..., ::-1]
        b = np.cumsum(b[..., ::-1], axis=-1)[..., ::-1]
    elif wrt != "link":
        raise ValueError(f"wrt: expected 'link' or 'joint', got {wrt!r}")
    norm_a = np.sqrt(np.sum(a * a, axis=-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(norm_a[..., None] > 0, a / norm_a[..., None], 0.0)
    perp = b - np.sum(e * b, axis=-1)[..., None] * e
    return norm_a * np.sqrt(np.sum(perp * perp, axis=-1))


def plan_numpy(lengths, q0, paths, seeding="initial", unreachable="nan"):
    """Solve end-effector paths point by point.

    Parameters
    ----------
    lengths : (n,) float64
    q0 : (n,) or (B, n) float64
        Initial link angles, shared or one per path.
    paths : (M, 2) or (B, M, 2) float64
        Path points, shared or one path per batch row.
    seeding : {"initial", "previous"}
        ``"initial"``: every point from ``q0`` (the paper); ``"previous"``: each point from the
        last solved point (Sheng et al. 2006); an unreachable point (status 2) is skipped.
    unreachable : {"nan", "clamp"}

    Returns
    -------
    link_angles : (B, M, n) float64
        ``B = 1`` when neither ``q0`` nor ``paths`` has a batch axis.
    manipulability : (B, M) float64
        ``wrt="link"``; NaN where the point is unreachable.
    status : (B, M) uint8
    """
    lengths = _lengths(lengths)
    n = lengths.size
    q0, paths = np.asarray(q0, dtype=np.float64), np.asarray(paths, dtype=np.float64)
    if q0.shape[-1:] != (n,) or q0.ndim > 2:
        raise ValueError(f"q0: expected shape ({n},) or (B, {n}), got {q0.shape}")
    if paths.ndim not in (2, 3) or paths.shape[-1] != 2:
        raise ValueError(f"paths: expected shape (M, 2) or (B, M, 2), got {paths.shape}")
    shared_seed = q0.ndim == 1
    q0, paths = q0.reshape(-1, n), paths.reshape(-1, *paths.shape[-2:])
    batch, points = max(q0.shape[0], paths.shape[0]), paths.shape[1]
    if {q0.shape[0], paths.shape[0]} - {1, batch}:
        raise ValueError(f"q0 and paths: batch sizes {q0.shape[0]} and {paths.shape[0]} differ")
    paths = np.broadcast_to(paths, (batch, points, 2))
    if seeding == "initial":
        seeds = q0[0] if shared_seed else np.repeat(np.broadcast_to(q0, (batch, n)), points, 0)
        q, status = sweep_numpy(lengths, seeds, paths.reshape(-1, 2), unreachable)
        q, status = q.reshape(batch, points, n), status.reshape(batch, points)
    elif seeding == "previous":
        q, status = np.empty((batch, points, n)), np.empty((batch, points), dtype=np.uint8)
        seeds = np.array(np.broadcast_to(q0, (batch, n)))
        for j in range(points):
            q[:, j], status[:, j] = sweep_numpy(lengths, seeds, paths[:, j], unreachable)
            solved = status[:, j] != UNREACHABLE
            seeds[solved] = q[solved, j]
    else:
        raise ValueError(f"seeding: expected 'initial' or 'previous', got {seeding!r}")
    return q, manipulability_numpy(lengths, q), status
