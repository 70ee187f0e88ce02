"""plan_batch with seeding="initial" (shared work: one seed for every point of every path).

planarik and the NumPy reference get the paths and the one ``q0``; numba, having no shared-seed
shortcut, solves the same points from a per-row copy of ``q0``.
"""

from __future__ import annotations

import numpy as np
import pytest
from cases import FULL, measure, plan_case, tag

N, PATHS, POINTS = 5, (10_000 if FULL else 100), 101
IMPLS = [("planarik", 1), ("planarik", 2), ("numba", 1), ("numba", 2), ("numpy", 1)]


def _planner(request, impl, threads, lengths, q0, paths):
    """A no-argument callable returning ``(link_angles (P, M, n), status (P, M))``."""
    if impl == "planarik":
        pk = request.getfixturevalue("pk")

        def run():
            res = pk.plan_batch(lengths, q0, paths, seeding="initial", threads=threads)
            return res.link_angles, res.status

        return run
    if impl == "numba":
        nb = request.getfixturevalue("nb")
        targets = paths.reshape(-1, 2)
        seeds = np.ascontiguousarray(np.broadcast_to(q0, (len(targets), q0.size)))

        def run():
            q, status = nb(lengths, seeds, targets, threads=threads)
            return q.reshape(*paths.shape[:2], -1), status.reshape(paths.shape[:2])

        return run
    ref = request.getfixturevalue("ref")

    def run():
        q, _, status = ref.plan_numpy(lengths, q0, paths, seeding="initial")
        return q, status

    return run


@pytest.mark.parametrize(("impl", "threads"), IMPLS, ids=[f"{i}-t{t}" for i, t in IMPLS])
def test_plan_initial(benchmark, request, impl, threads):
    lengths, q0, paths = plan_case(N, PATHS, POINTS)
    run = _planner(request, impl, threads, lengths, q0, paths)
    tag(
        benchmark,
        f"plan initial n={N} {PATHS}x{POINTS}",
        impl,
        threads,
        kind="plan",
        n=N,
        B=PATHS,
        points=PATHS * POINTS,
        seeding="per-row" if impl == "numba" else "shared",
    )
    q, status = measure(benchmark, run, N * PATHS * POINTS)
    assert q.shape == (PATHS, POINTS, N)
    assert (status == 0).all()
