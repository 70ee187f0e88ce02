"""Fixed cost of one target, and batched manipulability, each beside its reference."""

from __future__ import annotations

import numpy as np
import pytest
from cases import FULL, label, measure, tag
from numba_sweep import sweep_python

SINGLE_IMPLS = ["planarik-arm", "planarik-batch", "numpy", "python"]
MANIP_SIZES = [(5, 10**5 if FULL else 10**3), (100, 10**5 if FULL else 10**3)]


def _paper_arm():
    """The paper's 5-link arm (docs/paper.md), q0 in rad, and its path's last point."""
    lengths = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
    return lengths, np.radians([150.0, 90.0, 80.0, 60.0, 40.0]), np.array([3.0, 8.744])


@pytest.mark.parametrize("impl", SINGLE_IMPLS)
def test_single_target(benchmark, request, impl):
    lengths, q0, target = _paper_arm()
    if impl == "planarik-arm":
        solver = request.getfixturevalue("pk").PlanarArm(lengths)

        def run():
            return solver.solve(target, q0)
    elif impl == "planarik-batch":
        pk = request.getfixturevalue("pk")

        def run():
            return pk.solve_batch(lengths, q0, target[None], threads=1)
    elif impl == "numpy":
        ref = request.getfixturevalue("ref")

        def run():
            return ref.sweep_numpy(lengths, q0, target[None])
    else:
        seed, point = q0.tolist(), target.tolist()

        def run():
            return sweep_python(lengths, seed, point)

    tag(benchmark, "single target n=5", impl, 1, kind="single", n=5, B=1, points=1)
    result = benchmark(run)
    if impl == "planarik-arm":
        assert int(result.status) == 0
        assert np.allclose(np.asarray(result.joint_points)[-1], target, atol=1e-9)
    elif impl == "planarik-batch":
        assert int(result.status[0]) == 0
    else:
        assert int(np.ravel(result[1])[0]) == 0


@pytest.mark.parametrize("impl", ["planarik", "numpy"])
@pytest.mark.parametrize(
    ("n", "batch"), MANIP_SIZES, ids=[f"n{n}-B{label(b)}" for n, b in MANIP_SIZES]
)
def test_manipulability(benchmark, request, n, batch, impl):
    q = np.random.default_rng(n + batch).uniform(-np.pi, np.pi, (batch, n))
    lengths = np.random.default_rng(1000 + n).uniform(0.5, 2.0, n)
    if impl == "planarik":
        pk = request.getfixturevalue("pk")

        def run():
            return pk.manipulability(lengths, q)
    else:
        ref = request.getfixturevalue("ref")

        def run():
            return ref.manipulability_numpy(lengths, q)

    tag(
        benchmark,
        f"manipulability n={n} B={label(batch)}",
        impl,
        None,
        kind="manip",
        n=n,
        B=batch,
        points=batch,
    )
    m = measure(benchmark, run, n * batch)
    assert m.shape == (batch,)
    assert np.isfinite(m).all() and (m >= 0).all()
