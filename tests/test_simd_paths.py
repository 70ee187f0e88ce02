"""Every SIMD path gives bitwise the same results, at every thread count.

``planarik.simd_paths()`` lists the paths this CPU can run; ``planarik._core.set_simd_path``
makes every later call use one. Each of "avx512" (8 lanes), "avx2" and "portable" (4 lanes) is a
test case of its own: a path this CPU cannot run is skipped by name ("this CPU cannot run
avx512"), so ``pytest -ra`` says what was not checked, and the list of runnable paths is itself
checked against the CPU's flags in ``/proc/cpuinfo``, so a path is never skipped on a CPU that has
it. On each path the same inputs are solved with ``solve_batch`` (one seed per row and one for
all, policies "nan" and "clamp"), ``plan_batch`` (both seedings, shared and per-path ``q0``),
``manipulability`` (both ``wrt``) and ``forward_kinematics``, on arms of 2, 3, 5 and 17 links with
and without a dominant link, with targets inside, on and outside the workspace: the origin,
subnormal targets, points exactly on the reach circles (and on the axes). The arrays are compared
byte for byte (NaN payloads and the sign of zero included): ``threads=1`` against ``threads=2``
on every path, and every wide path against the portable one.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

import planarik
from planarik import _core

KNOWN_PATHS = ("avx512", "avx2", "portable")
WIDE_PATHS = ("avx512", "avx2")
#: The x86-64 features each wide path's detection asks for (``pulp::x86::V3`` and ``V4``), by
#: their names in ``/proc/cpuinfo`` (which calls SSE3 "pni" and LZCNT "abm").
_V3_FLAGS = {"sse", "sse2", "fxsr", "pni", "ssse3", "sse4_1", "sse4_2", "popcnt", "avx", "avx2"}
_V3_FLAGS |= {"bmi1", "bmi2", "fma", "abm"}
REQUIRED_FLAGS = {
    "avx2": _V3_FLAGS,
    "avx512": _V3_FLAGS | {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"},
}

ARMS = {
    "n2": [1.0, 0.7],
    "n2-dominant": [3.0, 0.7],
    "n3": [1.0, 0.8, 0.5],
    "n3-dominant": [0.6, 4.0, 0.5],
    "n5": [4.0, 3.5, 3.0, 2.5, 2.0],
    "n5-dominant": [16.0, 3.5, 3.0, 2.5, 2.0],
    "n17": list(np.random.default_rng(17).uniform(0.5, 2.0, 17)),
    "n17-dominant": [*np.random.default_rng(18).uniform(0.5, 2.0, 8), 40.0]
    + list(np.random.default_rng(19).uniform(0.5, 2.0, 8)),
}
LINK_SOLVES = 80_000
"""Rows per solve are about this over n: a few of today's blocks, so threads=2 splits the work."""
PATHS, POINTS = 60, 40


def special_targets(lengths: np.ndarray) -> np.ndarray:
    """The origin, subnormal and tiny targets, axis points and points exactly on the reach
    circles of the whole arm (outer and inner) and of its partial chains."""
    outer = np.cumsum(lengths)
    inner = np.maximum(0.0, 2.0 * np.maximum.accumulate(lengths) - outer)
    angles = np.linspace(-np.pi, np.pi, 13)
    rows = [[0.0, 0.0], [-0.0, 0.0], [5e-324, 0.0], [0.0, -1e-310], [1e-160, 1e-160]]
    for radius in sorted({*outer.tolist(), *inner.tolist(), 1e-300}):
        rows += [[radius, 0.0], [0.0, radius], [-radius, 0.0], [0.0, -radius]]
        rows += np.column_stack([radius * np.cos(angles), radius * np.sin(angles)]).tolist()
        rows += [[radius * np.nextafter(1.0, 2.0), 0.0], [np.nextafter(radius, 0.0), 0.0]]
    return np.array(rows)


def make_inputs(rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Every input array, keyed ``<arm>__<what>``."""
    inputs = {}
    for arm, lengths in ARMS.items():
        lengths = np.array(lengths, dtype=float)
        n, reach = lengths.size, float(lengths.sum())
        rows = LINK_SOLVES // n
        radius = reach * np.sqrt(rng.uniform(0.0, 1.44, rows))  # about 30% outside
        angle = rng.uniform(-np.pi, np.pi, rows)
        targets = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
        targets = np.vstack([special_targets(lengths), targets])
        seeds = rng.uniform(-np.pi, np.pi, (len(targets), n))
        seeds[:50] *= 1e3  # large angles go through argument reduction
        seeds[50:60] = 0.0  # stretched seeds
        q = rng.uniform(-4.0, 4.0, (len(targets), n))
        q[:20] = q[:20, :1]  # stretched: manipulability exactly singular
        q[20:40, 1::2] = q[20:40, :1] + np.pi  # folded back and forth
        path_radius = reach * np.sqrt(rng.uniform(0.0, 1.44, (PATHS, POINTS)))
        path_angle = np.cumsum(rng.normal(0.0, 0.3, (PATHS, POINTS)), axis=1)
        paths = np.stack([path_radius * np.cos(path_angle), path_radius * np.sin(path_angle)], -1)
        paths[:, 0] = special_targets(lengths)[:PATHS]
        inputs.update(
            {
                f"{arm}__lengths": lengths,
                f"{arm}__targets": targets,
                f"{arm}__seeds": seeds,
                f"{arm}__seed": rng.uniform(-np.pi, np.pi, n),
                f"{arm}__q": q,
                f"{arm}__q_grid": q[: (len(q) // 10) * 10].reshape(-1, 10, n),
                f"{arm}__paths": paths,
                f"{arm}__q0s": rng.uniform(-np.pi, np.pi, (PATHS, n)),
            }
        )
    return inputs


def run_cases(inputs, threads: int):
    """Yield ``(name, array)`` for every result, computed with ``threads``."""
    for arm in ARMS:
        get = {key.split("__", 1)[1]: inputs[key] for key in inputs if key.startswith(arm + "__")}
        lengths = get["lengths"]
        for policy in ("nan", "clamp"):
            for seeding, seeds in (("per-row", get["seeds"]), ("shared", get["seed"])):
                result = planarik.solve_batch(
                    lengths, seeds, get["targets"], unreachable=policy, threads=threads
                )
                for field, array in zip(result._fields, result):
                    yield f"{arm}.solve.{policy}.{seeding}.{field}", array
            for seeding in ("initial", "previous"):
                for start, q0 in (("shared", get["seed"]), ("per-path", get["q0s"])):
                    result = planarik.plan_batch(
                        lengths,
                        q0,
                        get["paths"],
                        seeding=seeding,
                        unreachable=policy,
                        threads=threads,
                    )
                    for field, array in zip(result._fields, result):
                        yield f"{arm}.plan.{seeding}.{start}.{policy}.{field}", array
        for wrt in ("link", "joint"):
            for shape in ("q", "q_grid"):
                value = planarik.manipulability(lengths, get[shape], wrt=wrt, threads=threads)
                yield f"{arm}.manipulability.{wrt}.{shape}", value
        yield f"{arm}.fk", planarik.forward_kinematics(lengths, get["q"], threads=threads)
        yield f"{arm}.fk.seeds", planarik.forward_kinematics(lengths, get["seeds"], threads=threads)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def describe_difference(name: str, a: np.ndarray, b: np.ndarray) -> str:
    if a.dtype != b.dtype or a.shape != b.shape:
        return f"{name}: {a.dtype}{a.shape} against {b.dtype}{b.shape}"
    if a.dtype == np.float64:
        bits_a, bits_b = a.view(np.uint64), b.view(np.uint64)
    else:
        bits_a, bits_b = a, b
    differ = np.flatnonzero((bits_a != bits_b).ravel())
    first = np.unravel_index(differ[0], a.shape)
    return (
        f"{name}: {differ.size} of {a.size} elements differ, first at {tuple(map(int, first))}: "
        f"{a[first]!r} against {b[first]!r}"
    )


def skip_unless_runnable(path: str) -> None:
    if path not in planarik.simd_paths():
        pytest.skip(f"this CPU cannot run {path}")


@contextmanager
def on_path(path: str) -> Iterator[None]:
    """Every call inside uses SIMD ``path``; the default again afterwards."""
    _core.set_simd_path(path)
    try:
        yield
    finally:
        _core.set_simd_path(None)


@pytest.fixture(scope="module")
def inputs() -> dict[str, np.ndarray]:
    return make_inputs(np.random.default_rng(2024))


@pytest.fixture(scope="module")
def single_threaded(inputs):
    """``threads=1`` results of a path, computed once per path: ``single_threaded(path)``."""
    cache: dict[str, dict[str, np.ndarray]] = {}

    def results(path: str) -> dict[str, np.ndarray]:
        if path not in cache:
            with on_path(path):
                assert planarik.simd_path() == path
                cache[path] = dict(run_cases(inputs, threads=1))
        return cache[path]

    return results


def test_the_paths_this_cpu_runs_are_listed_and_one_is_in_use():
    paths = planarik.simd_paths()
    assert isinstance(paths, tuple) and "portable" in paths, paths
    assert list(paths) == [p for p in KNOWN_PATHS if p in paths], "widest first, no repeats"
    assert planarik.simd_path() in paths


def test_the_listed_paths_are_those_the_cpu_flags_allow():
    """So that a path is skipped only where the CPU really lacks it."""
    cpuinfo = Path("/proc/cpuinfo")
    if not cpuinfo.exists() or os.uname().machine != "x86_64":
        pytest.skip("needs /proc/cpuinfo on x86-64 to know the CPU's flags")
    line = next(ln for ln in cpuinfo.read_text().splitlines() if ln.startswith("flags"))
    flags = set(line.split(":", 1)[1].split())
    expected = [p for p in WIDE_PATHS if REQUIRED_FLAGS[p] <= flags] + ["portable"]
    assert list(planarik.simd_paths()) == expected


@pytest.mark.parametrize("path", KNOWN_PATHS)
def test_the_path_gives_the_same_bits_at_threads_1_and_2(path, inputs, single_threaded):
    skip_unless_runnable(path)
    expected = single_threaded(path)
    mismatches = []
    with on_path(path):
        assert planarik.simd_path() == path
        for name, array in run_cases(inputs, threads=2):
            if not same_bits(expected[name], array):
                mismatches.append(describe_difference(name, expected[name], array))
    assert not mismatches, f"{len(mismatches)} arrays differ:\n" + "\n".join(mismatches[:20])


@pytest.mark.parametrize("path", WIDE_PATHS)
def test_the_wide_path_gives_the_portable_paths_bits(path, single_threaded):
    skip_unless_runnable(path)
    wide, portable = single_threaded(path), single_threaded("portable")
    assert list(wide) == list(portable)
    mismatches = [
        describe_difference(name, portable[name], wide[name])
        for name in portable
        if not same_bits(portable[name], wide[name])
    ]
    assert not mismatches, f"{len(mismatches)} arrays differ:\n" + "\n".join(mismatches[:20])


def import_with(path: str) -> subprocess.CompletedProcess:
    code = (
        "import sys\n"
        "try:\n"
        "    import planarik\n"
        "except Exception as error:\n"
        "    names = [c.__module__ + '.' + c.__name__ for c in type(error).__mro__]\n"
        "    print('raised', ' '.join(names), '|', error)\n"
        "else:\n"
        "    print('imported', planarik.simd_path())\n"
    )
    env = dict(os.environ, PLANARIK_SIMD=path)
    return subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60
    )


@pytest.mark.parametrize("path", ["sse9", "neon", "avx1024"])
def test_an_unknown_path_is_refused_at_import(path):
    done = import_with(path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("raised") and "PlanarikError" in done.stdout, done.stdout
    assert "panicked" not in done.stderr, done.stderr


@pytest.mark.parametrize("path", KNOWN_PATHS)
def test_planarik_simd_forces_a_runnable_path_and_refuses_the_others(path):
    done = import_with(path)
    assert done.returncode == 0, done.stderr
    if path in planarik.simd_paths():
        assert done.stdout.split() == ["imported", path], done.stdout
    else:
        assert done.stdout.startswith("raised") and "PlanarikError" in done.stdout, done.stdout
        with pytest.raises(planarik.PlanarikError, match=path):
            _core.set_simd_path(path)
        assert planarik.simd_path() in planarik.simd_paths()
