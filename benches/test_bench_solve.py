"""solve_batch against the references: per-row seeds over n and B, and one shared seed.

Groups are named by size so pytest-benchmark and ``report.py`` put every implementation of a
size side by side; ``extra_info`` records implementation and thread count.
"""

from __future__ import annotations

import numpy as np
import pytest
from cases import FULL, SMOKE_WORK, label, measure, solve_case, tag, too_big
from numba_sweep import sweep_python

LINKS = (5, 20, 100, 1000)
BATCHES = (10**3, 10**5, 10**6) if FULL else (10**3, 10**4)
SIZES = [(n, b) for n in LINKS for b in BATCHES if FULL or n * b <= SMOKE_WORK]
#: The NumPy reference costs ~150 ns per link-solve: beyond this it alone would take minutes.
NUMPY_MAX_WORK = 2 * 10**7
IMPLS = [("planarik", 1), ("planarik", 2), ("numba", 1), ("numba", 2), ("numpy", 1)]
# impl varies fastest, so each size's cached inputs serve all of its implementations; the
# pure-Python loop (~17 us per target) runs at the smallest size only.
CASES = [
    (n, b, impl, t)
    for n, b in SIZES
    for impl, t in IMPLS + ([("python", 1)] if (n, b) == (5, 10**3) else [])
]
SHARED = (5, 10**6 if FULL else 10**4)


def _python_loop(lengths, seeds, targets):
    """The pure-Python per-target loop, collected into arrays like the others."""
    rows = [sweep_python(lengths, s, t) for s, t in zip(seeds.tolist(), targets.tolist())]
    return np.array([q for q, _ in rows]), np.array([st for _, st in rows], dtype=np.uint8)


def _solver(request, impl, threads, lengths, seeds, targets):
    """A no-argument callable running ``impl`` on the inputs."""
    if impl == "planarik":
        pk = request.getfixturevalue("pk")

        def run():
            res = pk.solve_batch(lengths, seeds, targets, unreachable="nan", threads=threads)
            return res.link_angles, res.status

        return run
    if impl == "numba":
        nb = request.getfixturevalue("nb")
        return lambda: nb(lengths, seeds, targets, unreachable="nan", threads=threads)
    if impl == "numpy":
        ref = request.getfixturevalue("ref")
        return lambda: ref.sweep_numpy(lengths, seeds, targets, unreachable="nan")
    return lambda: _python_loop(lengths, seeds, targets)


@pytest.mark.parametrize(
    ("n", "batch", "impl", "threads"),
    CASES,
    ids=[f"n{n}-B{label(b)}-{i}-t{t}" for n, b, i, t in CASES],
)
def test_solve_batch(benchmark, request, n, batch, impl, threads):
    if reason := too_big(n, batch):
        pytest.skip(reason)
    if impl == "numpy" and n * batch > NUMPY_MAX_WORK:
        pytest.skip(f"NumPy reference limited to B*n <= {NUMPY_MAX_WORK:.0e}")
    lengths, seeds, targets = solve_case(n, batch)
    run = _solver(request, impl, threads, lengths, seeds, targets)
    tag(
        benchmark,
        f"solve n={n} B={label(batch)}",
        impl,
        threads,
        kind="solve",
        n=n,
        B=batch,
        points=batch,
        seeding="per-row",
    )
    q, status = measure(benchmark, run, n * batch)
    assert q.shape == (batch, n)
    assert (status == 0).all()


@pytest.mark.parametrize(("impl", "threads"), IMPLS, ids=[f"{i}-t{t}" for i, t in IMPLS])
def test_shared_seed(benchmark, request, impl, threads):
    """One seed ``(n,)`` for all targets; numba has no shortcut and gets it per row."""
    n, batch = SHARED
    lengths, seeds, targets = solve_case(n, batch)
    seed = seeds[0]
    per_row = np.ascontiguousarray(np.broadcast_to(seed, seeds.shape)) if impl == "numba" else seed
    run = _solver(request, impl, threads, lengths, per_row, targets)
    tag(
        benchmark,
        f"shared seed n={n} B={label(batch)}",
        impl,
        threads,
        kind="shared",
        n=n,
        B=batch,
        points=batch,
        seeding="per-row" if impl == "numba" else "shared",
    )
    q, status = measure(benchmark, run, n * batch)
    assert q.shape == (batch, n)
    assert (status == 0).all()


PATH_CASE = (5, 10**6 if FULL else 10**4)
#: A huge arm: cost per link must stay flat up to n = 1e5 (scratch streams through cache).
HUGE = (10**5, 100 if FULL else 4)


def _simd_paths():
    try:
        import planarik
    except ImportError:  # the core is not built: the pk fixture skips
        return ["portable"]
    return list(planarik.simd_paths())


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("path", _simd_paths())
def test_each_simd_path(benchmark, request, path, threads):
    """The same solve on each SIMD path this CPU has (the default is the widest)."""
    pk = request.getfixturevalue("pk")
    n, batch = PATH_CASE
    lengths, seeds, targets = solve_case(n, batch)
    run = _solver(request, "planarik", threads, lengths, seeds, targets)
    tag(
        benchmark,
        f"path n={n} B={label(batch)}",
        f"planarik-{path}",
        threads,
        kind="path",
        n=n,
        B=batch,
        points=batch,
        seeding="per-row",
    )
    pk._core.set_simd_path(path)
    try:
        q, status = measure(benchmark, run, n * batch)
    finally:
        pk._core.set_simd_path(None)
    assert q.shape == (batch, n) and (status == 0).all()


@pytest.mark.parametrize("threads", [1, 2])
def test_huge_arm(benchmark, request, threads):
    n, batch = HUGE
    lengths, seeds, targets = solve_case(n, batch)
    run = _solver(request, "planarik", threads, lengths, seeds, targets)
    tag(
        benchmark,
        f"solve n=1e5 B={label(batch)}",
        "planarik",
        threads,
        kind="huge",
        n=n,
        B=batch,
        points=batch,
        seeding="per-row",
    )
    q, status = measure(benchmark, run, n * batch)
    assert q.shape == (batch, n) and (status == 0).all()
