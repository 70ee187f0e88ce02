"""Inputs and measuring helpers shared by the benchmarks.

Every input is drawn from a fixed numpy seed: random arms with lengths uniform in [0.5, 2],
reachable targets uniform in the arm's annulus ``r_n <= |t| <= R_n`` (radius sqrt-uniform).
``PLANARIK_BENCH_FULL=1`` (set by ``report.py``) enables the large sizes; without it every size
is small so ``pytest benches --benchmark-disable`` is a quick smoke test.
"""

from __future__ import annotations

import functools
import os
import platform
from pathlib import Path

import numpy as np

FULL = os.environ.get("PLANARIK_BENCH_FULL") == "1"
#: Combinations whose input plus output arrays exceed this are skipped.
MAX_BYTES = 2 * 2**30
#: Without FULL, a case may do at most this many link-solves (B * n).
SMOKE_WORK = 10**6


def label(count: int) -> str:
    """``1000000 -> '1e6'``, ``10100 -> '10100'``: short sizes for group names."""
    exp = len(str(count)) - 1
    return f"1e{exp}" if count == 10**exp else str(count)


def arm(n: int) -> np.ndarray:
    """``(n,)`` link lengths uniform in [0.5, 2], fixed per ``n``."""
    return np.random.default_rng(1000 + n).uniform(0.5, 2.0, n)


def annulus(lengths: np.ndarray) -> tuple[float, float]:
    """``(r_n, R_n)``: the inner and outer reach of the whole arm."""
    return max(0.0, 2.0 * lengths.max() - lengths.sum()), float(lengths.sum())


def annulus_points(lengths: np.ndarray, count: int, rng: np.random.Generator) -> np.ndarray:
    """``(count, 2)`` points uniform in the arm's annulus (sqrt-uniform radius)."""
    inner, outer = annulus(lengths)
    radius = np.sqrt(rng.uniform(inner**2, outer**2, count))
    angle = rng.uniform(-np.pi, np.pi, count)
    return np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1)


@functools.lru_cache(maxsize=1)
def solve_case(n: int, batch: int):
    """``lengths (n,), seeds (B, n), targets (B, 2)``; cached for the benchmarks of one group."""
    rng = np.random.default_rng(7 * n + batch)
    lengths = arm(n)
    seeds = rng.uniform(-np.pi, np.pi, (batch, n))
    return lengths, seeds, annulus_points(lengths, batch, rng)


@functools.lru_cache(maxsize=1)
def plan_case(n: int, paths: int, points: int):
    """``lengths (n,), q0 (n,), paths (P, M, 2)``: reachable spiral segments.

    Each path interpolates radius and polar angle linearly between two random annulus points, so
    every point stays in the annulus (a straight segment could cross the inner hole).
    """
    rng = np.random.default_rng(11 * n + paths)
    lengths = arm(n)
    ends = annulus_points(lengths, 2 * paths, rng).reshape(paths, 2, 2)
    radius, angle = np.hypot(ends[..., 0], ends[..., 1]), np.arctan2(ends[..., 1], ends[..., 0])
    s = np.linspace(0.0, 1.0, points)[None, :]
    rad = radius[:, :1] + s * (radius[:, 1:] - radius[:, :1])
    ang = angle[:, :1] + s * (angle[:, 1:] - angle[:, :1])
    path = np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=-1)
    return lengths, rng.uniform(-np.pi, np.pi, n), path


def too_big(n: int, batch: int) -> str | None:
    """A skip reason if the case's arrays exceed :data:`MAX_BYTES`, else None."""
    nbytes = 2 * batch * n * 8 + batch * 16  # seeds and link angles, targets
    if nbytes > MAX_BYTES:
        return f"arrays of {nbytes / 2**30:.0f} GB exceed the {MAX_BYTES / 2**30:.0f} GB limit"
    return None


def measure(benchmark, fn, work: int):
    """Run ``fn`` under ``benchmark``: calibrated when cheap, a few fixed rounds when not.

    ``work`` is the number of link-solves of one call; beyond ~5e6 a call takes ~0.1-10 s and
    pytest-benchmark's calibration would repeat it for no gain in precision.
    """
    if work >= 5 * 10**7:
        return benchmark.pedantic(fn, rounds=3, iterations=1)
    if work >= 5 * 10**6:
        return benchmark.pedantic(fn, rounds=5, iterations=1)
    return benchmark(fn)


def tag(benchmark, group: str, impl: str, threads: int | None, **info) -> None:
    """Name the group and record what ``report.py`` needs to compare rows."""
    benchmark.group = group
    benchmark.extra_info.update(case=group, impl=impl, threads=threads, **info)


def machine(libraries=("numpy", "numba")) -> str:
    """CPU model, cores, load and the versions of Python, ``libraries`` and planarik (with its
    SIMD path): the line a report starts with, so that its numbers can be put in context."""
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        model = platform.processor() or model
    versions = [f"python {platform.python_version()}"]
    for name in (*libraries, "planarik"):
        try:
            versions.append(f"{name} {__import__(name).__version__}")
        except ImportError:
            versions.append(f"{name} missing")
    try:
        import planarik

        versions.append(f"SIMD path {planarik.simd_path()} (of {', '.join(planarik.simd_paths())})")
    except ImportError:
        pass
    load = ""
    if hasattr(os, "getloadavg"):
        load = ", load average " + " ".join(f"{v:.2f}" for v in os.getloadavg())
    return f"{model}, {os.cpu_count()} cores{load}; " + ", ".join(versions)
