"""Exact at any scale: arms whose links differ by up to eight decades, against a 50-digit sweep.

For every reachable target the contract is: the end effector of the returned link angles is on
the target to ``1e-12 x reach`` (a), every link of the returned joint points keeps its length to
``1e-12 x reach`` (b), and the joint points are the sweep's (c). (a) is computed at 50 digits
from the returned angles, (c) against ``mpmath_sweep.sweep``, the method implemented from its
description in mpmath (see that module).

(c) leaves out the rows on which no float64 implementation can follow the exact sweep: a branch
decision within ``1e-12 x reach`` of its threshold, or an estimated error gain above
``ILL_GAIN`` roundings (a joint near tangency: a circle intersection at an angle ``s`` amplifies
a rounding by ``1 / s``). Those are rare among uniform targets (counted and checked below);
targets exactly on a reach circle are all such rows, and are still checked for (a) and (b).
The float64 twin of the oracle, with a circle intersection measured from the smaller circle's
centre, meets (b) and (c) on the same kinds of rows with about 100x to spare (measured: links
to 5e-16, joint points to 1.3e-14; ``test_the_bounds_are_reachable_in_float64``), so the
filter does not hide a float64 implementation's own errors.

Rows: each named arm solves 66,020 targets (uniform, near the circles, on them) whose end
effectors are screened in float64; the 60 worst of the screen, 300 others at random and all the
on-circle ones are measured at 50 digits, through ``solve_batch`` and ``PlanarArm.solve``.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

import mpmath
import numpy as np
import pytest
from mpmath_sweep import DIGITS, Sweep, forward, sweep

import planarik

BOUND = 1e-12
"""The contract, in units of the reach ``R_n``."""
ILL_MARGIN = 1e-12
"""Rows with a branch decision this near (x reach) its threshold are left out of (c)."""
ILL_GAIN = 100.0
"""Rows whose joint points may carry more than this many roundings are left out of (c)."""
RARE = 0.01
"""At most this fraction of uniform targets may be left out of (c)."""

NAMED = [
    [1.0, 1e-5],
    [1e3, 1.0, 1e-3, 1.0],
    [1.0, 1e-7, 1e-7],
    [1e-8, 1.0],
    [1.0, 1e-8, 1.0, 1e-8],
    [1e-4, 1.0, 1e-4],
    [1.0, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8],
]


def named_id(lengths: list) -> str:
    return "[" + ",".join(f"{v:g}" for v in lengths) + "]"


def reach_annulus(lengths: np.ndarray) -> tuple[float, float]:
    outer = math.fsum(lengths)
    return max(0.0, 2.0 * float(lengths.max()) - outer), outer


def make_targets(lengths: np.ndarray, rng: np.random.Generator, uniform: int, near: int, on: int):
    """Reachable targets: uniform by area in the annulus; within ``1e-9..1e-3 x reach`` of its
    circles; exactly on them (and the origin when it is reachable). Returns targets (B, 2) and
    a kind per row (``"uniform"``, ``"near"``, ``"on"``)."""
    inner, outer = reach_annulus(lengths)
    radii = [np.sqrt(rng.uniform(inner**2, outer**2, uniform))]
    gap = np.minimum(outer * 10.0 ** rng.uniform(-9, -3, near), (outer - inner) / 2)
    to_inner = (rng.uniform(size=near) < 0.5) & (inner > 0)
    radii.append(np.where(to_inner, inner + gap, outer - gap))
    radii.append(np.where((np.arange(on) % 2 == 1) & (inner > 0), inner, outer))
    radius = np.concatenate(radii)
    angle = rng.uniform(-np.pi, np.pi, radius.size)
    targets = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    kinds = ["uniform"] * uniform + ["near"] * near + ["on"] * on
    if inner == 0.0:
        targets = np.vstack([targets, [[0.0, 0.0]]])
        kinds.append("on")
    return targets, np.array(kinds)


@dataclass(repr=False)
class Measured:
    """Per-row errors, in units of the reach; ``point`` is NaN on rows left out of (c)."""

    lengths: np.ndarray
    seeds: np.ndarray
    targets: np.ndarray
    kinds: np.ndarray
    end: np.ndarray
    link: np.ndarray
    point: np.ndarray
    ill: np.ndarray

    def worst(self, errors: np.ndarray) -> str:
        i = int(np.nanargmax(errors))
        return (
            f"{errors[i]:.3g} x reach on lengths {self.lengths.tolist()} at row {i} "
            f"({self.kinds[i]}): target {self.targets[i].tolist()}, seed {self.seeds[i].tolist()}"
        )

    def problems(self, what: str) -> list[str]:
        """What breaks the contract, one line per check, prefixed with ``what``."""
        problems = []
        if self.end.max() > BOUND:
            problems.append(f"{what}: (a) end effector off the target by {self.worst(self.end)}")
        if self.link.max() > BOUND:
            problems.append(f"{what}: (b) a link off its length by {self.worst(self.link)}")
        if np.nanmax(self.point, initial=0.0) > BOUND:
            problems.append(
                f"{what}: (c) joint points off the exact sweep's by {self.worst(self.point)}"
            )
        return problems

    def assert_rarely_ill(self) -> None:
        uniform = self.kinds == "uniform"
        fraction = float(self.ill[uniform].mean()) if uniform.any() else 0.0
        assert fraction <= RARE, (
            f"{self.ill[uniform].sum()} of {uniform.sum()} uniform targets are ill-conditioned "
            f"on lengths {self.lengths.tolist()}: too many to leave out of (c)"
        )


def oracle(lengths, seeds, targets, arithmetic: str = "mp") -> list[Sweep]:
    return [sweep(lengths, s, t, arithmetic=arithmetic) for s, t in zip(seeds, targets)]


def is_ill(row: Sweep) -> bool:
    return row.margin < ILL_MARGIN or row.gain > ILL_GAIN


def point_gap(points_a, points_b) -> float:
    """Largest distance between corresponding joint points, at 50 digits."""
    with mpmath.workdps(DIGITS):
        return max(
            float(mpmath.hypot(mpmath.mpf(ax) - bx, mpmath.mpf(ay) - by))
            for (ax, ay), (bx, by) in zip(points_a, points_b)
        )


def link_errors(lengths: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Largest ``| |p_k - p_(k-1)| - l_k |`` per row of ``(..., n + 1, 2)`` joint points."""
    links = np.hypot(*np.moveaxis(np.diff(points, axis=-2), -1, 0))
    return np.abs(links - lengths).max(axis=-1)


def measure(lengths, seeds, targets, kinds, exact, angles, points) -> Measured:
    """Errors of returned ``angles`` (B, n) and joint ``points`` (B, n + 1, 2) against the
    exact sweeps ``exact`` (one per row)."""
    reach = math.fsum(lengths)
    end, point, ill = [], [], []
    for q, p, row in zip(angles, points, exact):
        with mpmath.workdps(DIGITS):
            ex, ey = forward(lengths, q)[-1]
            end.append(float(mpmath.hypot(ex - row.goal[0], ey - row.goal[1])) / reach)
        ill.append(is_ill(row))
        point.append(math.nan if ill[-1] else point_gap(p, row.points) / reach)
    return Measured(
        np.asarray(lengths),
        np.broadcast_to(seeds, (len(targets), len(lengths))),
        targets,
        kinds,
        np.array(end),
        link_errors(lengths, points) / reach,
        np.array(point),
        np.array(ill),
    )


def numpy_points(lengths: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Joint points ``(B, n + 1, 2)`` of link angles ``(B, n)`` in float64 (for screening)."""
    points = np.zeros((*q.shape[:-1], lengths.size + 1, 2))
    points[..., 1:, 0] = np.cumsum(lengths * np.cos(q), axis=-1)
    points[..., 1:, 1] = np.cumsum(lengths * np.sin(q), axis=-1)
    return points


def check_arm(lengths, rng, *, uniform, near, on, sample, worst, shared_seed=False):
    """Solve many targets with ``solve_batch``; screen every row's end effector in float64
    (an error of ~1e-15 x reach beside the 1e-12 bound); then measure at 50 digits the
    ``worst`` rows of the screen and ``sample`` random others, with ``solve_batch`` and
    ``PlanarArm.solve``. Returns the two :class:`Measured` and the screen's largest miss."""
    lengths = np.asarray(lengths, dtype=float)
    targets, kinds = make_targets(lengths, rng, uniform, near, on)
    shape = (lengths.size,) if shared_seed else (len(targets), lengths.size)
    seeds = rng.uniform(-np.pi, np.pi, shape)
    q, status = planarik.solve_batch(lengths, seeds, targets)
    np.testing.assert_array_equal(status, 0, err_msg=f"statuses on {lengths.tolist()}")
    miss = np.hypot(*(numpy_points(lengths, q)[:, -1] - targets).T) / math.fsum(lengths)
    order = np.argsort(-miss)
    rows = np.union1d(order[:worst], rng.choice(len(targets), sample, replace=False))
    rows = np.union1d(rows, np.flatnonzero(kinds == "on"))
    targets, kinds = targets[rows], kinds[rows]
    seeds = seeds if shared_seed else seeds[rows]
    per_row = np.broadcast_to(seeds, (len(rows), lengths.size))
    exact = oracle(lengths, per_row, targets)
    assert all(row.status == 0 for row in exact)
    batch = measure(
        lengths, per_row, targets, kinds, exact, q[rows], numpy_points(lengths, q[rows])
    )
    arm = planarik.PlanarArm(lengths)
    solutions = [arm.solve(t, s) for s, t in zip(per_row, targets)]
    assert all(sol.status == 0 for sol in solutions)
    angles = np.array([sol.link_angles for sol in solutions])
    points = np.array([sol.joint_points for sol in solutions])
    single = measure(lengths, per_row, targets, kinds, exact, angles, points)
    return batch, single, float(miss.max())


@pytest.mark.parametrize("lengths", NAMED, ids=named_id)
@pytest.mark.parametrize("shared_seed", [False, True], ids=["per-row-seeds", "shared-seed"])
def test_arms_with_very_unequal_links_solve_exactly(lengths, shared_seed):
    rng = np.random.default_rng(zlib.crc32(f"{named_id(lengths)} {shared_seed}".encode()))
    batch, single, miss = check_arm(
        lengths,
        rng,
        uniform=60_000,
        near=6_000,
        on=20,
        sample=300,
        worst=60,
        shared_seed=shared_seed,
    )
    seeding = "a shared seed" if shared_seed else "one seed per row"
    problems = batch.problems(f"solve_batch, {seeding}") + single.problems("PlanarArm.solve")
    if miss > BOUND:
        problems.insert(0, f"screen of all 66,020 rows: end effector off by {miss:.3g} x reach")
    if problems:
        pytest.fail("\n".join(problems), pytrace=False)
    batch.assert_rarely_ill()


def random_arms(count: int, seed: int):
    """Arms of 2..12 links with lengths log-uniform over eight decades."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield 10.0 ** rng.uniform(-8, 0, int(rng.integers(2, 13))), rng


def test_random_arms_over_eight_decades_solve_exactly():
    problems, ill, uniform, arms, failed = [], 0, 0, 0, 0
    for lengths, rng in random_arms(120, seed=2024):
        batch, single, miss = check_arm(
            lengths, rng, uniform=2000, near=200, on=2, sample=15, worst=5
        )
        found = batch.problems("solve_batch") + single.problems("PlanarArm.solve")
        if miss > BOUND:
            found.insert(0, f"screen: end effector off by {miss:.3g} x reach on {lengths.tolist()}")
        problems += found
        arms, failed = arms + 1, failed + bool(found)
        ill += int(batch.ill[batch.kinds == "uniform"].sum())
        uniform += int((batch.kinds == "uniform").sum())
    assert ill <= RARE * uniform, f"{ill} of {uniform} uniform targets are ill-conditioned"
    if problems:
        first = "\n".join(problems[:4])
        pytest.fail(f"{failed} of {arms} arms fail; the first problems:\n{first}", pytrace=False)


def test_the_bounds_are_reachable_in_float64():
    """The oracle's float64 twin (the same sweep, with a circle intersection measured from the
    smaller circle's centre) keeps (b) and (c) with room to spare on every row the tests compare:
    the bounds ask nothing of the core that double precision cannot do, and the filter of
    ill-conditioned rows does not hide a float64 implementation's errors.
    """
    rng = np.random.default_rng(3)
    arms = [np.array(v) for v in NAMED] + [a for a, _ in random_arms(120, seed=2025)]
    worst_link = worst_point = 0.0
    compared = rows = 0
    for lengths in arms:
        targets, _ = make_targets(lengths, rng, uniform=30, near=10, on=4)
        seeds = rng.uniform(-np.pi, np.pi, (len(targets), lengths.size))
        reach = math.fsum(lengths)
        for exact, twin in zip(
            oracle(lengths, seeds, targets), oracle(lengths, seeds, targets, "float")
        ):
            rows += 1
            points = np.array(twin.points, dtype=float)
            worst_link = max(worst_link, float(link_errors(lengths, points)) / reach)
            if not is_ill(exact):
                compared += 1
                worst_point = max(worst_point, point_gap(twin.points, exact.points) / reach)
    assert compared >= 0.8 * rows, f"only {compared} of {rows} rows are well-conditioned"
    assert worst_link <= BOUND / 100, f"float64 twin: a link off its length by {worst_link:.3g}"
    assert worst_point <= BOUND / 4, f"float64 twin: joint points off by {worst_point:.3g}"


def as_floats(points) -> list[list[float]]:
    return [[float(x), float(y)] for x, y in points]


@pytest.mark.parametrize(
    ("lengths", "seed", "target", "expected"),
    [
        # The closure picks the intersection nearer to the old joint 1 ...
        ([1.0, 1.0], [0.1, 1.6], [1.0, 1.0], [[0, 0], [1, 0], [1, 1]]),
        ([1.0, 1.0], [1.5, 0.0], [1.0, 1.0], [[0, 0], [0, 1], [1, 1]]),
        # ... and on an exact tie (old joint 1 on the ray to joint 2) the counter-clockwise one.
        ([1.0, 1.0], [0.0, 0.0], [1.0, 0.0], [[0, 0], [0.5, math.sqrt(0.75)], [1, 0]]),
        ([1.0, 1.0], [0.0, 0.0], [-1.0, 0.0], [[0, 0], [-0.5, -math.sqrt(0.75)], [-1, 0]]),
        # On the outer circle: stretched along the target; on the inner one, the longest link
        # out and the others back.
        ([1.0, 1.0], [2.0, -1.0], [2.0, 0.0], [[0, 0], [1, 0], [2, 0]]),
        ([3.0, 1.0], [2.0, -1.0], [0.0, -2.0], [[0, 0], [0, -3], [0, -2]]),
        ([1.0, 3.0, 1.0], [0.0, 2.0, 0.5], [1.0, 0.0], [[0, 0], [-1, 0], [2, 0], [1, 0]]),
        # The walk back: joint 2 at link 3's length from the target toward the old joint 2,
        # which lands it on its outer circle: links 1 and 2 stretched.
        ([1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [2.0, 1.0], [[0, 0], [1, 0], [2, 0], [2, 1]]),
    ],
)
def test_the_oracle_on_poses_known_by_hand(lengths, seed, target, expected):
    result = sweep(lengths, seed, target)
    assert result.status == 0
    np.testing.assert_allclose(as_floats(result.points), expected, atol=1e-15, rtol=0)


def test_the_oracle_returns_exact_poses_at_50_digits():
    """On random arms (some with a hole) and targets, the oracle's own poses keep every link and
    reach the goal to 1e-40 x reach: its arithmetic is not where a mismatch comes from."""
    rng = np.random.default_rng(11)
    worst = 0.0
    for lengths, _ in random_arms(40, seed=12):
        targets, _ = make_targets(lengths, rng, uniform=5, near=3, on=2)
        seeds = rng.uniform(-np.pi, np.pi, (len(targets), lengths.size))
        reach = mpmath.mpf(math.fsum(lengths))
        with mpmath.workdps(DIGITS):
            for row in oracle(lengths, seeds, targets):
                p = row.points
                links = [
                    mpmath.hypot(p[k + 1][0] - p[k][0], p[k + 1][1] - p[k][1])
                    for k in range(len(lengths))
                ]
                errors = [abs(link - mpmath.mpf(float(v))) for link, v in zip(links, lengths)]
                errors.append(mpmath.hypot(p[-1][0] - row.goal[0], p[-1][1] - row.goal[1]))
                worst = max(worst, float(max(errors) / reach))
    assert worst <= 1e-40, worst
