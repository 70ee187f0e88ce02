"""The independent references (tests/reference.py) against each other, geometry and the paper."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import reference
from reference import (
    annuli,
    manipulability_numpy,
    plan_numpy,
    sweep_numpy,
    sweep_python,
)

PAPER = json.loads((Path(__file__).parent / "data" / "paper_tables.json").read_text())
POLICIES = ["nan", "clamp"]


def _fk(lengths, q):
    """``(..., n+1, 2)`` joint points of link angles by a plain cumulative sum."""
    steps = np.stack([lengths * np.cos(q), lengths * np.sin(q)], axis=-1)
    zero = np.zeros((*steps.shape[:-2], 1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def _angle_gap(a, b):
    """Largest absolute difference of two angle arrays, modulo 2 pi (NaN where both are NaN)."""
    d = np.abs(np.asarray(a) - np.asarray(b)) % (2 * np.pi)
    return np.nanmax(np.minimum(d, 2 * np.pi - d), initial=0.0)


def _random_cases(seed, count=60, batch=120):
    """Random arms (some with a large inner hole), targets in and outside the annulus, seeds."""
    rng = np.random.default_rng(seed)
    for i in range(count):
        n = int(rng.integers(2, 9))
        lengths = rng.uniform(0.5, 2.0, n)
        if i % 3 == 0:
            lengths[rng.integers(n)] *= 4.0
        outer = lengths.sum()
        radius = rng.uniform(0.0, 1.3 * outer, batch)
        angle = rng.uniform(-np.pi, np.pi, batch)
        targets = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1)
        targets[:2] = 0.0
        yield lengths, rng.uniform(-np.pi, np.pi, (batch, n)), targets


def _paper_path():
    """The paper's arm, q0 and its 11-point line y = a + b x from the initial end effector."""
    lengths = np.array(PAPER["lengths"])
    q0 = np.radians(PAPER["q0_deg"])
    start = _fk(lengths, q0)[-1]
    b = PAPER["slope_b"]
    x = np.linspace(start[0], PAPER["target_x"], 11)
    return lengths, q0, np.stack([x, start[1] - b * start[0] + b * x], axis=1)


@pytest.mark.parametrize("policy", POLICIES)
def test_numpy_matches_python_bit_for_bit_with_the_same_hypot(monkeypatch, policy):
    # With libm's hypot in both, the two evaluate identical operations: only atan2 may differ,
    # by an ulp. This holds on the ill-conditioned (tangent) rows too.
    monkeypatch.setattr(reference, "_hypot", lambda x, y: float(np.hypot(x, y)))
    for lengths, seeds, targets in _random_cases(1):
        q, status = sweep_numpy(lengths, seeds, targets, unreachable=policy)
        for row in range(len(targets)):
            q_py, status_py = sweep_python(lengths, seeds[row], targets[row], policy)
            assert status_py == status[row]
            assert np.array_equal(np.isnan(q_py), np.isnan(q[row]))
            assert _angle_gap(q_py, q[row]) <= 1e-12


@pytest.mark.parametrize("policy", POLICIES)
def test_numpy_matches_python_with_math_hypot(policy):
    # math.hypot rounds correctly, libm's not always; where a joint lands on a reach circle the
    # rest follows by tangent intersections, which turn that ulp into ~1e-8 (docs/method.md).
    gaps = []
    for lengths, seeds, targets in _random_cases(2, count=30):
        q, status = sweep_numpy(lengths, seeds, targets, unreachable=policy)
        for row in range(len(targets)):
            q_py, status_py = sweep_python(
                lengths, seeds[row].tolist(), targets[row].tolist(), policy
            )
            assert status_py == status[row]
            gaps.append(_angle_gap(q_py, q[row]))
    gaps = np.array(gaps)
    assert gaps.max() <= 1e-6
    assert np.mean(gaps > 1e-12) < 0.05


@pytest.mark.parametrize("policy", POLICIES)
def test_end_effector_lands_on_the_target(policy):
    for lengths, seeds, targets in _random_cases(3):
        outer, inner = annuli(lengths)
        q, status = sweep_numpy(lengths, seeds, targets, unreachable=policy)
        rho = np.hypot(targets[:, 0], targets[:, 1])
        reachable = (rho >= inner[-1]) & (rho <= outer[-1])
        assert (status[reachable] == 0).all()
        assert (status[~reachable] == (1 if policy == "clamp" else 2)).all()
        end = _fk(lengths, q)[:, -1]
        tol = 1e-12 * outer[-1]
        assert np.hypot(*(end[reachable] - targets[reachable]).T).max(initial=0) <= tol
        if policy == "nan":
            assert np.isnan(q[~reachable]).all()
            continue
        # Clamped: on the nearest workspace circle, in the target's direction (or the seed's).
        bound = np.where(rho > outer[-1], outer[-1], inner[-1])[~reachable]
        assert np.abs(np.hypot(*end[~reachable].T) - bound).max(initial=0) <= tol
        toward = np.where((rho > 0)[:, None], targets, _fk(lengths, seeds)[:, -1])[~reachable]
        cross = toward[:, 0] * end[~reachable, 1] - toward[:, 1] * end[~reachable, 0]
        dot = (toward * end[~reachable]).sum(axis=1)
        assert (np.abs(cross) <= 1e-9 * np.hypot(*toward.T) * outer[-1]).all()
        assert (dot > 0).all()


def test_shared_seed_and_chunking_do_not_change_results(monkeypatch):
    lengths, seeds, targets = next(_random_cases(4, count=1, batch=1000))
    q_row, _ = sweep_numpy(lengths, np.broadcast_to(seeds[0], seeds.shape), targets)
    q_shared, _ = sweep_numpy(lengths, seeds[0], targets)
    q_whole, _ = sweep_numpy(lengths, seeds, targets)
    monkeypatch.setattr(reference, "_CHUNK_ELEMS", 64)  # 256-row chunks
    q_chunked, _ = sweep_numpy(lengths, seeds, targets)
    assert np.array_equal(q_row, q_shared, equal_nan=True)
    assert np.array_equal(q_whole, q_chunked, equal_nan=True)


def test_exact_tie_takes_the_counter_clockwise_branch():
    # Old joint 1 at (1, 0) is equidistant from both closure candidates (0.5, +-sqrt(0.75)).
    for solve in (
        lambda: sweep_numpy([1.0, 1.0], [0.0, 0.0], [[1.0, 0.0]])[0][0],
        lambda: sweep_python([1.0, 1.0], [0.0, 0.0], [1.0, 0.0])[0],
    ):
        assert np.allclose(solve(), [np.pi / 3, -np.pi / 3], atol=1e-15)


def test_no_direction_keeps_the_old_links():
    # The target is the seed's joint 2, so new_3 == old_2: link 3 keeps its old direction.
    lengths, seed = np.array([1.0, 1.0, 1.0]), np.array([0.3, 1.1, 2.0])
    target = _fk(lengths, seed)[2]
    for q in (
        sweep_numpy(lengths, seed, target[None])[0][0],
        sweep_python(lengths, seed, target)[0],
    ):
        assert _angle_gap(q[2], seed[2]) <= 1e-12
        assert np.allclose(_fk(lengths, q)[-1], target, atol=1e-12)


def test_closure_through_the_base_keeps_joint_one():
    # l1 == l2 and new_2 lands on the base: joint 1 keeps its old direction.
    for q in (
        sweep_numpy([1.0, 1.0, 1.0], [0.0, np.pi, 0.0], [[0.0, 1.0]])[0][0],
        sweep_python([1.0, 1.0, 1.0], [0.0, np.pi, 0.0], [0.0, 1.0])[0],
    ):
        assert _angle_gap(q, [0.0, np.pi, np.pi / 2]) <= 1e-12


def test_reach_tolerance_is_relative_to_the_arm():
    lengths, seed = [1.0, 2.0, 1.5], [0.0, 0.0, 0.0]
    for scale, expected in [(1 + 0.5e-12, 0), (1 + 1e-11, 2)]:
        target = [4.5 * scale / math.sqrt(2), 4.5 * scale / math.sqrt(2)]
        assert sweep_python(lengths, seed, target)[1] == expected
        assert sweep_numpy(lengths, seed, [target])[1][0] == expected


def test_paper_table_initial_seeding():
    lengths, q0, path = _paper_path()
    q, m, status = plan_numpy(lengths, q0, path, seeding="initial")
    assert q.shape == (1, 11, 5) and (status == 0).all()
    assert np.abs(q[0] - PAPER["initial_seeding"]["q_rad"]).max() <= 0.003
    assert np.abs(m[0] - PAPER["initial_seeding"]["manipulability"]).max() <= 0.012
    assert round(float(m[0, 0]), 4) == 22.5004


def test_paper_table_previous_seeding():
    lengths, q0, path = _paper_path()
    q, m, _ = plan_numpy(lengths, q0, path, seeding="previous")
    assert np.abs(q[0] - PAPER["previous_seeding"]["q_rad"]).max() <= 0.017
    assert np.abs(m[0] - PAPER["previous_seeding"]["manipulability"]).max() <= 0.017


def test_previous_seeding_skips_unreachable_points():
    lengths, q0, path = _paper_path()
    path[4] = [100.0, 0.0]
    q, _, status = plan_numpy(lengths, q0, path, seeding="previous")
    assert status[0, 4] == 2 and np.isnan(q[0, 4]).all()
    expected, _ = sweep_numpy(lengths, q[0, 3], path[5:6])
    assert np.array_equal(q[0, 5], expected[0])


def test_manipulability_values():
    lengths, q0, _ = _paper_path()
    assert round(float(manipulability_numpy(lengths, q0)), 4) == 22.5004
    # Link directions whose doubled angles cancel reach the maximum sum(l^2) / 2.
    spread = np.array([0.0, np.pi / 2, 0.0, np.pi / 2])
    assert np.isclose(manipulability_numpy([1.0, 1.0, 2.0, 2.0], spread), 5.0, atol=1e-14)
    stretched = manipulability_numpy(lengths, np.full((3, 5), 0.7))
    assert np.isfinite(stretched).all() and np.abs(stretched).max() <= 1e-13


@pytest.mark.parametrize("wrt", ["link", "joint"])
def test_manipulability_matches_the_jacobian_determinant(wrt):
    rng = np.random.default_rng(5)
    lengths, q = rng.uniform(0.5, 2.0, 6), rng.uniform(-np.pi, np.pi, (4, 7, 6))
    cols = lengths * np.stack([-np.sin(q), np.cos(q)], axis=-2)  # (..., 2, n) link Jacobian
    if wrt == "joint":
        cols = np.cumsum(cols[..., ::-1], axis=-1)[..., ::-1]
    det = np.linalg.det(cols @ np.swapaxes(cols, -1, -2))
    m = manipulability_numpy(lengths, q, wrt=wrt)
    assert m.shape == (4, 7)
    assert np.allclose(m, np.sqrt(det), rtol=1e-12, atol=1e-12)


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="unreachable"):
        sweep_numpy([1.0, 1.0], [0.0, 0.0], [[1.0, 0.0]], unreachable="raise")
    with pytest.raises(ValueError, match="lengths"):
        sweep_python([1.0, -1.0], [0.0, 0.0], [1.0, 0.0])
    with pytest.raises(ValueError, match="seeds"):
        sweep_numpy([1.0, 1.0], np.zeros((3, 2)), [[1.0, 0.0]])
    with pytest.raises(ValueError, match="seeding"):
        plan_numpy([1.0, 1.0], [0.0, 0.0], [[1.0, 0.0]], seeding="next")
