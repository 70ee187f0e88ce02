"""Obstacles (issue 16): ``solve_batch(..., scene=)`` on planted scenes, n = 8, against the
plain solve on the same targets (``scene_report.py`` prints the goals).

One call per scene (each has its own target), seeds zeros, one thread. Without
``PLANARIK_BENCH_FULL`` the sizes are small.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from cases import FULL, measure, tag
from planted import scene_cases
from slsqp_scene import on_target_and_clear

N = 8
SCENES = 200 if FULL else 10


@functools.lru_cache(maxsize=1)
def _cases():
    return scene_cases(N, SCENES, seed=1608)


@pytest.mark.parametrize("starts", [1, 8])
def test_solve_scene(benchmark, pk, starts):
    cases = _cases()
    zeros = np.zeros(N)

    def run():
        return [
            pk.solve_batch(lengths, zeros, target[None], scene=scene, starts=starts, threads=1)
            for lengths, _, target, scene in cases
        ]

    tag(
        benchmark,
        f"solve scene n={N} {SCENES} scenes",
        f"planarik starts={starts}",
        1,
        kind="scene-solve",
        n=N,
        B=SCENES,
        points=SCENES,
    )
    results = measure(benchmark, run, N * SCENES * 1000 * starts)
    for (lengths, _, target, scene), r in zip(cases, results):
        q, status = r.link_angles[0], int(r.status[0])
        assert status in (0, pk.STATUS_COLLISION)
        if status == 0:  # on the target and clear, as checked here
            assert on_target_and_clear(lengths, q, target, scene)
        else:  # no clear pose found: the pose returned is not one
            assert float(pk.clearance(lengths, q, scene).distance) < scene.clearance


def test_solve_plain_same_targets(benchmark, pk):
    cases = _cases()
    zeros = np.zeros(N)

    def run():
        return [pk.solve_batch(lengths, zeros, t[None], threads=1) for lengths, _, t, _ in cases]

    tag(
        benchmark,
        f"solve scene n={N} {SCENES} scenes",
        "planarik plain",
        1,
        kind="scene-solve",
        n=N,
        B=SCENES,
        points=SCENES,
    )
    results = measure(benchmark, run, N * SCENES)
    for (lengths, _, target, scene), r in zip(cases, results):
        q = r.link_angles[0]
        assert int(r.status[0]) == 0
        end = np.array([np.sum(lengths * np.cos(q)), np.sum(lengths * np.sin(q))])
        assert np.hypot(*(end - target)) <= 1e-12 * lengths.sum()
        # The planted obstacles lie across this answer: without scene= it collides.
        assert float(pk.clearance(lengths, q, scene).distance) < scene.clearance
