"""Every reachable target is solved exactly (docs/method.md), over the whole annulus.

The paper's sweep as written (outer check only) misses about 0.5% of its own arm's reachable
targets; with the inner-boundary check none may be missed, for the paper's arm and for an arm
whose dominant first link leaves a hole of radius 2 in the workspace.
"""

from __future__ import annotations

import numpy as np
import pytest

import planarik

TARGETS = 5000


def annulus_targets(inner: float, outer: float, count: int, seed: int) -> np.ndarray:
    """Targets uniform by area in ``inner <= |t| <= outer``."""
    rng = np.random.default_rng(seed)
    radius = np.sqrt(inner**2 + rng.uniform(0, 1, count) * (outer**2 - inner**2))
    angle = rng.uniform(-np.pi, np.pi, count)
    return np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1)


def assert_all_exact(lengths: np.ndarray, seeds: np.ndarray, targets: np.ndarray) -> None:
    outer = float(np.sum(lengths))
    q, status = planarik.solve_batch(lengths, seeds, targets)
    unsolved = np.flatnonzero(status != planarik.STATUS_SOLVED)
    assert unsolved.size == 0, f"{unsolved.size} unsolved, first {targets[unsolved[:5]].tolist()}"
    points = planarik.forward_kinematics(lengths, q)
    miss = np.hypot(*(points[:, -1] - targets).T)
    assert miss.max() <= 1e-12 * outer, targets[miss.argmax()].tolist()
    links = np.hypot(points[:, 1:, 0] - points[:, :-1, 0], points[:, 1:, 1] - points[:, :-1, 1])
    assert np.abs(links - lengths).max() <= 1e-12 * outer


def test_the_papers_arm_solves_every_reachable_target_from_q0(lengths, q0):
    inner, outer = planarik.PlanarArm(lengths).reach
    assert (inner, outer) == (0.0, 15.0)
    assert_all_exact(lengths, q0, annulus_targets(inner, outer, TARGETS, seed=10))


@pytest.mark.parametrize(
    "seed_angles_deg", [(150, 90, 80, 60), (0, 0, 0, 0), (30, 120, 210, 300), (90, -90, 90, -90)]
)
def test_a_dominant_link_arm_with_a_hole_solves_every_reachable_target(seed_angles_deg):
    lengths = np.array([5.0, 1.0, 1.0, 1.0])
    inner, outer = planarik.PlanarArm(lengths).reach
    assert (inner, outer) == (2.0, 8.0)
    targets = annulus_targets(inner, outer, TARGETS, seed=11)
    assert_all_exact(lengths, np.radians(seed_angles_deg), targets)


def test_random_seeds_per_target_also_solve_everything(lengths):
    rng = np.random.default_rng(12)
    seeds = rng.uniform(-np.pi, np.pi, (TARGETS, 5))
    assert_all_exact(lengths, seeds, annulus_targets(0.0, 15.0, TARGETS, seed=13))


def outer_check_only_misses(lengths: np.ndarray, seeds: np.ndarray, targets: np.ndarray) -> int:
    """How many targets the paper's method as written (outer check only) fails to reach."""
    from reference import sweep_numpy

    q, _ = sweep_numpy(lengths, seeds, targets, inner_check=False)
    points = planarik.forward_kinematics(lengths, q)
    links = np.hypot(*np.moveaxis(np.diff(points, axis=1), -1, 0))
    miss = np.hypot(*(points[:, -1] - targets).T)
    outer = float(np.sum(lengths))
    failed = (miss > 1e-9 * outer) | (np.abs(links - lengths).max(axis=1) > 1e-9 * outer)
    return int(failed.sum())


def test_the_paper_method_as_written_misses_what_the_inner_check_solves(lengths, q0):
    # docs/method.md (section 3.3) quotes this count: the same 5000 targets as the first test.
    targets = annulus_targets(0.0, 15.0, TARGETS, seed=10)
    misses = outer_check_only_misses(lengths, q0, targets)
    print(f"outer check only: {misses} of {TARGETS} reachable targets missed")
    assert 0 < misses < TARGETS * 0.02
