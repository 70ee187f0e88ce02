"""The Rust core against the independent NumPy reference (`tests/reference.py`), on random arms
(with and without a hole), random seeds, and targets in and out of the workspace.

Both follow the sweep of docs/method.md with different roundings (libm `hypot` against
`sqrt(x^2 + y^2)`, glibc `atan2` against fdlibm's, other formulas for the chord). Where a joint
lands within `d` of a reach circle the closure is ill-conditioned and amplifies a rounding by
about `sqrt(eps / d)`, so the bound for every row is 1e-9 rad, while almost all rows agree to
1e-12.
"""

from __future__ import annotations

import numpy as np
import pytest
from reference import manipulability_numpy, plan_numpy, sweep_numpy

import planarik

WORST = 1e-9
TYPICAL = 1e-12


def random_case(rng: np.random.Generator, rows: int, per_row_seeds: bool):
    n = int(rng.integers(2, 13))
    lengths = rng.uniform(0.2, 2.0, n)
    if rng.uniform() < 0.4:
        lengths[rng.integers(n)] *= 6.0  # a dominant link: a hole in the workspace
    reach = lengths.sum()
    radius = np.sqrt(rng.uniform(0.0, (1.2 * reach) ** 2, rows))  # about 30% unreachable
    angle = rng.uniform(-np.pi, np.pi, rows)
    targets = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    shape = (rows, n) if per_row_seeds else (n,)
    return lengths, rng.uniform(-np.pi, np.pi, shape), targets


def angle_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Largest wrapped difference per row (NaN rows must match as NaN)."""
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
    gap = np.abs(np.angle(np.exp(1j * (a - b))))
    return np.nanmax(gap, axis=-1, initial=0.0)


@pytest.mark.parametrize("policy", ["nan", "clamp"])
@pytest.mark.parametrize("per_row_seeds", [True, False])
def test_solve_batch_matches_the_numpy_reference(policy, per_row_seeds):
    rng = np.random.default_rng(100 + per_row_seeds)
    gaps = []
    for _ in range(60):
        lengths, seeds, targets = random_case(rng, 2000, per_row_seeds)
        q, status = planarik.solve_batch(lengths, seeds, targets, unreachable=policy)
        q_ref, status_ref = sweep_numpy(lengths, seeds, targets, unreachable=policy)
        np.testing.assert_array_equal(status, status_ref)
        assert (status == (1 if policy == "clamp" else 2)).any() and (status == 0).any()
        gaps.append(angle_gap(q, q_ref))
    gaps = np.concatenate(gaps)
    assert gaps.max() <= WORST
    assert np.mean(gaps <= TYPICAL) >= 0.999


def test_raise_refuses_exactly_what_the_reference_finds_unreachable():
    rng = np.random.default_rng(7)
    for _ in range(20):
        lengths, seeds, targets = random_case(rng, 50, per_row_seeds=True)
        _, status_ref = sweep_numpy(lengths, seeds, targets)
        bad = np.flatnonzero(status_ref == 2)
        if bad.size == 0:
            planarik.solve_batch(lengths, seeds, targets, unreachable="raise")
            continue
        with pytest.raises(planarik.UnreachableTargetError, match=rf"entry \[{bad[0]}\]"):
            planarik.solve_batch(lengths, seeds, targets, unreachable="raise")


def smooth_paths(rng: np.random.Generator, lengths: np.ndarray, paths: int, points: int):
    """Spiral segments between random workspace points, a tenth of the points pushed outside.

    "previous" seeding chains the solves, so a path must be a path: on random jumps a near tie
    between two intersection branches can go either way under a rounding and the two
    implementations then follow different (equally valid) branches.
    """
    reach, hole = lengths.sum(), max(0.0, 2 * lengths.max() - lengths.sum())
    radius = rng.uniform(hole + 0.05 * reach, 0.95 * reach, (paths, 2))
    angle = rng.uniform(-np.pi, np.pi, (paths, 2))
    s = np.linspace(0.0, 1.0, points)
    r = radius[:, :1] + s * (radius[:, 1:] - radius[:, :1])
    a = angle[:, :1] + s * (angle[:, 1:] - angle[:, :1])
    r = np.where(rng.uniform(size=r.shape) < 0.1, 1.3 * reach, r)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)


@pytest.mark.parametrize("seeding", ["initial", "previous"])
@pytest.mark.parametrize("policy", ["nan", "clamp"])
def test_plan_batch_matches_the_numpy_reference(seeding, policy):
    rng = np.random.default_rng(200)
    for _ in range(20):
        lengths, _, _ = random_case(rng, 1, per_row_seeds=False)
        paths = smooth_paths(rng, lengths, 8, 40)
        q0 = rng.uniform(-np.pi, np.pi, (8, lengths.size))
        got = planarik.plan_batch(lengths, q0, paths, seeding=seeding, unreachable=policy)
        ref = plan_numpy(lengths, q0, paths, seeding=seeding, unreachable=policy)
        np.testing.assert_array_equal(got.status, ref[2])
        compared = np.ones(got.status.shape, bool)
        if seeding == "previous" and policy == "clamp":
            # A clamped point leaves the arm stretched: the next seed has its joints on one line,
            # where the two circle intersections are exactly as near, and which one wins is a
            # rounding. Compare each path up to and including its first clamp.
            clamped = got.status == planarik.STATUS_CLAMPED
            compared = np.cumsum(clamped, axis=1) - clamped == 0
        gap = angle_gap(got.link_angles, ref[0])
        assert gap[compared].max() <= WORST
        m, m_ref = got.manipulability[compared], ref[1][compared]
        np.testing.assert_allclose(m, m_ref, rtol=0, atol=1e-9, equal_nan=True)


@pytest.mark.parametrize("wrt", ["link", "joint"])
def test_manipulability_matches_the_numpy_reference(wrt):
    rng = np.random.default_rng(300)
    for n in (2, 5, 17, 100):
        lengths = rng.uniform(0.2, 2.0, n)
        q = rng.uniform(-np.pi, np.pi, (3, 50, n))
        got = planarik.manipulability(lengths, q, wrt=wrt)
        np.testing.assert_allclose(
            got, manipulability_numpy(lengths, q, wrt=wrt), rtol=1e-12, atol=1e-12
        )
