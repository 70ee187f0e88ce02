"""The batch API (docs/method.md): shapes, dtypes, broadcasting, thread-count
independence, concurrency, input conversion, empty batches, a huge arm, previous-point seeding
across an unreachable point, angle conversions and the read-only arm.
"""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
import pytest

import planarik

L = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
Q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])
N = len(L)


def random_targets(count: int, seed: int, spread: float = 17.0) -> np.ndarray:
    """Targets in a square that covers the workspace (|t| <= 15) and much outside it."""
    return np.random.default_rng(seed).uniform(-spread, spread, (count, 2))


def random_seeds(count: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (count, N))


def assert_same(a, b) -> None:
    """Bitwise equal, NaN where NaN, same dtype and shape."""
    for x, y in zip(a, b):
        assert x.dtype == y.dtype and x.shape == y.shape
        np.testing.assert_array_equal(x, y, strict=True)


# shapes and dtypes


def test_solve_batch_shapes_and_dtypes():
    q, status = planarik.solve_batch(L, Q0, random_targets(7, 0))
    assert q.shape == (7, N) and q.dtype == np.float64
    assert status.shape == (7,) and status.dtype == np.uint8
    assert set(status.tolist()) <= {0, 2}
    result = planarik.solve_batch(L, Q0, random_targets(7, 0))
    assert isinstance(result, planarik.SolveBatchResult)
    assert_same(result, (q, status))


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_plan_batch_shapes_and_dtypes(seeding):
    paths = random_targets(3 * 11, 1).reshape(3, 11, 2)
    result = planarik.plan_batch(L, Q0, paths, seeding=seeding)
    assert isinstance(result, planarik.PlanBatchResult)
    q, m, status = result
    assert q.shape == (3, 11, N) and q.dtype == np.float64
    assert m.shape == (3, 11) and m.dtype == np.float64
    assert status.shape == (3, 11) and status.dtype == np.uint8
    solved = status == planarik.STATUS_SOLVED
    assert np.isnan(m[~solved]).all() and (m[solved] >= 0).all()
    # the plan's measure comes from the sweep's joint points, this one from FK of the angles
    np.testing.assert_allclose(m[solved], planarik.manipulability(L, q[solved]), rtol=0, atol=1e-12)


def test_results_are_new_writeable_arrays():
    seeds = random_seeds(5, 2)
    targets = random_targets(5, 3)
    q, status = planarik.solve_batch(L, seeds, targets)
    for out in (q, status):
        assert out.flags.writeable and out.flags.c_contiguous  # owned by Rust, not numpy
        assert not np.shares_memory(out, seeds) and not np.shares_memory(out, targets)


# broadcasting


def test_a_shared_seed_equals_the_seed_repeated_per_row():
    targets = random_targets(5000, 4)
    shared = planarik.solve_batch(L, Q0, targets, unreachable="clamp")
    repeated = planarik.solve_batch(L, np.tile(Q0, (5000, 1)), targets, unreachable="clamp")
    assert_same(shared, repeated)


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_one_path_and_one_q0_plan_one_batch_row(seeding):
    path = planarik.paths.slope_line(planarik.PlanarArm(L).end_effector(Q0), -1.0, 3.0)
    q, m, status = planarik.plan_batch(L, Q0, path, seeding=seeding)
    assert q.shape == (1, 11, N) and m.shape == (1, 11) and status.shape == (1, 11)
    plan = planarik.PlanarArm(L).plan(Q0, path, seeding=seeding)
    np.testing.assert_array_equal(q[0], plan.link_angles)
    np.testing.assert_array_equal(m[0], plan.manipulability)


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_a_shared_q0_broadcasts_over_many_paths(seeding):
    paths = random_targets(4 * 9, 5, spread=12).reshape(4, 9, 2)
    q, m, status = planarik.plan_batch(L, Q0, paths, seeding=seeding)
    assert q.shape == (4, 9, N)
    tiled = planarik.plan_batch(L, np.tile(Q0, (4, 1)), paths, seeding=seeding)
    assert_same((q, m, status), tiled)
    for b in range(4):
        one = planarik.plan_batch(L, Q0, paths[b], seeding=seeding)
        assert_same((q[b : b + 1], m[b : b + 1], status[b : b + 1]), one)


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_a_shared_path_broadcasts_over_many_q0(seeding):
    q0s = random_seeds(6, 6)
    path = random_targets(9, 7, spread=12)
    q, m, status = planarik.plan_batch(L, q0s, path, seeding=seeding)
    assert q.shape == (6, 9, N)
    tiled = planarik.plan_batch(L, q0s, np.tile(path, (6, 1, 1)), seeding=seeding)
    assert_same((q, m, status), tiled)
    for b in range(6):
        one = planarik.plan_batch(L, q0s[b], path, seeding=seeding)
        assert_same((q[b : b + 1], m[b : b + 1], status[b : b + 1]), one)


def test_plan_initial_is_solve_batch_of_every_point_from_q0():
    path = random_targets(50, 8)
    q, _, status = planarik.plan_batch(L, Q0, path, seeding="initial", unreachable="clamp")
    assert_same((q[0], status[0]), planarik.solve_batch(L, Q0, path, unreachable="clamp"))


# threads


@pytest.mark.parametrize("policy", ["nan", "clamp", "raise"])
def test_solve_batch_is_bitwise_identical_for_every_thread_count(policy):
    targets = random_targets(20_000, 9)
    seeds = random_seeds(20_000, 10)
    if policy == "raise":  # keep the reachable ones
        reachable = np.hypot(*targets.T) <= 15.0
        targets, seeds = targets[reachable], seeds[reachable]
    results = [
        planarik.solve_batch(L, seeds, targets, unreachable=policy, threads=threads)
        for threads in (1, 2, 7, None)
    ]
    status = results[0].status
    assert (status == 0).any()
    assert (status != 0).any() == (policy != "raise")  # unreachable targets are in
    for other in results[1:]:
        assert_same(results[0], other)


@pytest.mark.parametrize("seeding", ["initial", "previous"])
@pytest.mark.parametrize("policy", ["nan", "clamp"])
def test_plan_batch_is_bitwise_identical_for_every_thread_count(seeding, policy):
    paths = random_targets(20_000, 11).reshape(200, 100, 2)
    q0s = random_seeds(200, 12)
    results = [
        planarik.plan_batch(L, q0s, paths, seeding=seeding, unreachable=policy, threads=threads)
        for threads in (1, 2, 7, None)
    ]
    for other in results[1:]:
        assert_same(results[0], other)


@pytest.mark.parametrize("wrt", ["link", "joint"])
def test_manipulability_and_fk_are_bitwise_identical_for_every_thread_count(wrt):
    q = random_seeds(20_000, 13)
    m = [planarik.manipulability(L, q, wrt=wrt, threads=t) for t in (1, 2, 7, None)]
    p = [planarik.forward_kinematics(L, q, threads=t) for t in (1, 2, 7, None)]
    for other in m[1:]:
        np.testing.assert_array_equal(m[0], other, strict=True)
    for other in p[1:]:
        np.testing.assert_array_equal(p[0], other, strict=True)


@pytest.mark.timeout(120)
def test_two_python_threads_solving_at_once_both_finish_and_agree():
    targets = random_targets(1_000_000, 14)
    results: dict[int, planarik.SolveBatchResult] = {}
    errors: list[BaseException] = []

    def work(key: int) -> None:
        try:
            results[key] = planarik.solve_batch(L, Q0, targets, unreachable="clamp")
        except BaseException as error:  # reported below, in the main thread
            errors.append(error)

    workers = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join(timeout=110)
        assert not worker.is_alive()
    assert errors == []
    assert sorted(results) == [0, 1]
    assert_same(results[0], results[1])
    assert_same(results[0], planarik.solve_batch(L, Q0, targets, unreachable="clamp", threads=1))


# input conversion


def reference_inputs():
    """float32-representable inputs, so that every conversion gives the same float64 values."""
    seeds = random_seeds(64, 15).astype(np.float32).astype(np.float64)
    targets = random_targets(64, 16).astype(np.float32).astype(np.float64)
    return L.copy(), seeds, targets


CONVERSIONS = {
    "float32": lambda a: a.astype(np.float32),
    "list": lambda a: a.tolist(),
    "fortran": np.asfortranarray,
    "big-endian": lambda a: a.astype(">f8"),
    "read-only": lambda a: readonly(a.copy()),
    "non-contiguous": lambda a: np.repeat(a, 2, axis=0)[::2],
    "strided-columns": lambda a: np.repeat(a, 3, axis=-1)[..., ::3],
}


def readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@pytest.mark.parametrize("conversion", CONVERSIONS, ids=list(CONVERSIONS))
def test_converted_inputs_give_the_float64_result(conversion):
    convert = CONVERSIONS[conversion]
    lengths, seeds, targets = reference_inputs()
    expected = planarik.solve_batch(lengths, seeds, targets)
    converted = [convert(a) for a in (lengths, seeds, targets)]
    if conversion in ("fortran", "non-contiguous", "strided-columns"):
        assert not converted[1].flags.c_contiguous
    assert_same(planarik.solve_batch(*converted), expected)
    paths = targets.reshape(8, 8, 2)
    expected = planarik.plan_batch(lengths, seeds[:8], paths, seeding="previous")
    got = planarik.plan_batch(
        convert(lengths), convert(seeds[:8]), convert(paths), seeding="previous"
    )
    assert_same(got, expected)
    np.testing.assert_array_equal(
        planarik.manipulability(convert(lengths), convert(seeds)),
        planarik.manipulability(lengths, seeds),
    )


def test_integer_inputs_give_the_float64_result():
    lengths = np.array([4, 3, 3, 2, 2])
    seeds = np.array([[3, 2, 1, 0, -1], [0, 1, 2, 3, 4]])
    targets = np.array([[3, 8], [-5, 2]])
    expected = planarik.solve_batch(
        lengths.astype(float), seeds.astype(float), targets.astype(float)
    )
    for dtype in (np.int64, np.int32, np.int8):
        got = planarik.solve_batch(
            lengths.astype(dtype), seeds.astype(dtype), targets.astype(dtype)
        )
        assert_same(got, expected)
    assert_same(planarik.solve_batch(lengths.tolist(), seeds.tolist(), targets.tolist()), expected)


def test_the_inputs_are_not_modified():
    lengths, seeds, targets = reference_inputs()
    copies = [a.copy() for a in (lengths, seeds, targets)]
    planarik.solve_batch(lengths, seeds, targets, unreachable="clamp")
    planarik.plan_batch(lengths, seeds[:8], targets.reshape(8, 8, 2), seeding="previous")
    for a, b in zip((lengths, seeds, targets), copies):
        np.testing.assert_array_equal(a, b)


# empty batches


def test_an_empty_batch_of_targets():
    for seeds in (Q0, np.zeros((0, N))):
        q, status = planarik.solve_batch(L, seeds, np.zeros((0, 2)), unreachable="raise")
        assert q.shape == (0, N) and q.dtype == np.float64
        assert status.shape == (0,) and status.dtype == np.uint8


@pytest.mark.parametrize("seeding", ["initial", "previous"])
@pytest.mark.parametrize(
    ("q0_shape", "paths_shape", "batch", "points"),
    [
        ((N,), (0, 2), 1, 0),
        ((N,), (4, 0, 2), 4, 0),
        ((3, N), (0, 2), 3, 0),
        ((0, N), (7, 2), 0, 7),
        ((0, N), (0, 7, 2), 0, 7),
        ((N,), (0, 7, 2), 0, 7),
    ],
)
def test_empty_plans(seeding, q0_shape, paths_shape, batch, points):
    q0 = np.broadcast_to(Q0, q0_shape).copy() if q0_shape[0] else np.zeros(q0_shape)
    q, m, status = planarik.plan_batch(L, q0, np.zeros(paths_shape) + 1.0, seeding=seeding)
    assert q.shape == (batch, points, N) and q.dtype == np.float64
    assert m.shape == (batch, points) and m.dtype == np.float64
    assert status.shape == (batch, points) and status.dtype == np.uint8


def test_an_empty_path_plan_on_the_arm():
    plan = planarik.PlanarArm(L).plan(Q0, np.zeros((0, 2)))
    assert len(plan) == 0
    assert plan.link_angles.shape == (0, N)
    assert plan.joint_points.shape == (0, N + 1, 2)
    assert plan.manipulability.shape == (0,) and plan.status.shape == (0,)


# a huge arm


def test_a_ten_thousand_link_arm_lands_on_its_targets():
    rng = np.random.default_rng(17)
    lengths = rng.uniform(0.1, 10.0, 10_000)
    reach = float(lengths.sum())
    radius = reach * np.sqrt(rng.uniform(0, 1, 20))
    angle = rng.uniform(-np.pi, np.pi, 20)
    targets = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1)
    seeds = rng.uniform(-np.pi, np.pi, (20, 10_000))
    q, status = planarik.solve_batch(lengths, seeds, targets)
    assert (status == planarik.STATUS_SOLVED).all()
    points = planarik.forward_kinematics(lengths, q)
    np.testing.assert_allclose(points[:, -1], targets, rtol=0, atol=1e-12 * reach)
    links = np.hypot(*np.moveaxis(np.diff(points, axis=1), -1, 0))
    np.testing.assert_allclose(
        links, np.broadcast_to(lengths, links.shape), rtol=0, atol=1e-12 * reach
    )


# the unreachable policy on batches


def test_raise_names_the_first_unreachable_target():
    targets = np.full((1000, 2), 1.0)
    targets[723] = (20.0, 0.0)
    targets[900] = (30.0, 0.0)
    with pytest.raises(planarik.UnreachableTargetError, match=r"^targets: .*\[723\]") as caught:
        planarik.solve_batch(L, Q0, targets, unreachable="raise")
    assert caught.value.index == (723,)
    assert (caught.value.distance, caught.value.inner, caught.value.outer) == (20.0, 0.0, 15.0)
    paths = np.ones((2, 10, 2))
    paths[1, 7] = (0.0, -16.0)
    with pytest.raises(planarik.UnreachableTargetError, match=r"^paths: .*\[1, 7\]") as caught:
        planarik.plan_batch(L, Q0, paths, unreachable="raise")
    assert caught.value.index == (1, 7)
    with pytest.raises(planarik.UnreachableTargetError) as caught:
        planarik.plan_batch(L, Q0, paths[1], unreachable="raise")
    assert caught.value.index == (7,)


def test_plan_previous_skips_an_unreachable_point():
    arm = planarik.PlanarArm(L)
    path = planarik.paths.slope_line(arm.end_effector(Q0), -1.0, 3.0)
    outside = np.insert(path, 5, [[40.0, 40.0]], axis=0)
    with_gap = arm.plan(Q0, outside, seeding="previous")
    without = arm.plan(Q0, path, seeding="previous")
    assert with_gap.status[5] == planarik.STATUS_UNREACHABLE
    assert np.isnan(with_gap.link_angles[5]).all() and np.isnan(with_gap.manipulability[5])
    assert np.isnan(with_gap.joint_points[5]).all()
    keep = np.arange(len(outside)) != 5
    np.testing.assert_array_equal(with_gap.link_angles[keep], without.link_angles)
    np.testing.assert_array_equal(with_gap.manipulability[keep], without.manipulability)
    assert (with_gap.status[keep] == planarik.STATUS_SOLVED).all()


def test_plan_previous_seeds_from_a_clamped_point():
    arm = planarik.PlanarArm(L)
    path = np.array([[3.0, 8.0], [40.0, 0.0], [3.0, 8.0]])
    plan = arm.plan(Q0, path, seeding="previous", unreachable="clamp")
    assert plan.status.tolist() == [0, 1, 0]
    np.testing.assert_allclose(plan.end_effector[1], [15.0, 0.0], rtol=0, atol=1e-12 * 15)
    # the plan seeds from the sweep's joint points; FK of the returned angles rounds differently
    after = arm.solve(path[2], plan.link_angles[1])
    np.testing.assert_allclose(plan.link_angles[2], after.link_angles, rtol=0, atol=1e-12)
    assert np.abs(plan.link_angles[2] - plan.link_angles[0]).max() > 1e-3


# forward kinematics and the angle range


@pytest.mark.parametrize("span", [np.pi, 10.0, 1e3, 1e5, 1e6, 1e12])
def test_forward_kinematics_matches_numpy(span):
    q = np.random.default_rng(20).uniform(-span, span, (20_000, N))
    links = np.stack([L * np.cos(q), L * np.sin(q)], axis=-1)
    expected = np.concatenate([np.zeros((len(q), 1, 2)), np.cumsum(links, axis=1)], axis=1)
    got = planarik.forward_kinematics(L, q)
    assert got.shape == (20_000, N + 1, 2)
    np.testing.assert_array_equal(got[:, 0], 0.0)
    np.testing.assert_allclose(got, expected, rtol=0, atol=8 * np.finfo(float).eps * 15)


def test_solved_link_angles_are_in_minus_pi_to_pi():
    seeds = np.random.default_rng(21).uniform(-20, 20, (20_000, N))
    q, status = planarik.solve_batch(L, seeds, random_targets(20_000, 22), unreachable="clamp")
    assert (status != planarik.STATUS_UNREACHABLE).all()
    assert (np.abs(q) <= np.pi).all()


# angles and the arm


def test_joint_and_link_angles_round_trip():
    q = np.random.default_rng(18).uniform(-10, 10, (3, 4, N))
    theta = planarik.to_joint_angles(q)
    assert theta.shape == q.shape
    np.testing.assert_array_equal(theta[..., 0], q[..., 0])
    np.testing.assert_array_equal(theta[..., 1:], q[..., 1:] - q[..., :-1])
    np.testing.assert_allclose(planarik.to_link_angles(theta), q, rtol=0, atol=1e-13)
    back = planarik.to_joint_angles(planarik.to_link_angles(theta))
    np.testing.assert_allclose(back, theta, rtol=0, atol=1e-13)
    assert planarik.to_joint_angles(q[0, 0].tolist()).shape == (N,)


def test_plan_joint_angles_are_the_converted_link_angles():
    plan = planarik.PlanarArm(L).plan(Q0, random_targets(5, 19, spread=10))
    np.testing.assert_array_equal(plan.joint_angles, planarik.to_joint_angles(plan.link_angles))


def test_the_arms_lengths_are_a_read_only_copy():
    given = L.copy()
    arm = planarik.PlanarArm(given)
    with pytest.raises(ValueError):
        arm.lengths[0] = 1.0
    given[0] = 100.0  # the caller's array stays the caller's
    np.testing.assert_array_equal(arm.lengths, L)
    assert arm.lengths.dtype == np.float64
    assert arm.n == N and arm.reach == (0.0, 15.0)
    assert planarik.PlanarArm([1, 2]).lengths.dtype == np.float64


@pytest.mark.timeout(120)
def test_the_gil_is_released_while_the_core_works():
    # A worker reads how far a counting main thread has got just before and just after one long
    # solve (about a second). Were the GIL held for the job, the main thread could count only
    # while the worker runs Python around the call: a few switch intervals at most. Released, it
    # counts through the whole job. Counts are compared at the main thread's own pace.
    switch = 0.0005
    previous = sys.getswitchinterval()
    sys.setswitchinterval(switch)
    try:
        pace = count_while(threading.Thread(target=time.sleep, args=(0.05,))) / 0.05
        held_bound = pace * 20 * switch  # generous: twenty switch intervals of counting
        targets = random_targets(8_000_000, 21)
        seen = {}

        def work() -> None:
            seen["before"] = counted[0]
            planarik.solve_batch(L, Q0, targets, unreachable="clamp", threads=1)
            seen["after"] = counted[0]

        counted = [0]
        count_while(threading.Thread(target=work), counted)
    finally:
        sys.setswitchinterval(previous)
    progress = seen["after"] - seen["before"]
    assert progress > 5 * held_bound, (progress, held_bound)


def count_while(thread: threading.Thread, counted: list | None = None) -> int:
    """Start ``thread`` and count until it ends (into ``counted[0]`` as well, if given)."""
    counted = [0] if counted is None else counted
    thread.start()
    while thread.is_alive():
        counted[0] += 1
    thread.join()
    return counted[0]
