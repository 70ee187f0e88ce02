"""Every SIMD path the CPU can run gives bitwise the same results, at every thread count.

``planarik.simd_paths()`` lists the paths this CPU can run ("avx512", "avx2", "portable");
``PLANARIK_SIMD=<path>`` set before the import forces one. For each path a child process (this
file run as a script) solves the same inputs with ``solve_batch`` (one seed per row and one for
all, policies "nan" and "clamp"), ``plan_batch`` (both seedings, shared and per-path ``q0``),
``manipulability`` (both ``wrt``) and ``forward_kinematics``, on arms of 2, 3, 5 and 17 links with
and without a dominant link, with targets inside, on and outside the workspace: the origin,
subnormal targets, points exactly on the reach circles (and on the axes). Each child saves its
``threads=1`` arrays with ``np.save`` and compares its ``threads=2`` arrays to them byte for byte;
the test then compares the saved arrays of every path byte for byte (NaN payloads and the sign of
zero included).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import planarik

KNOWN_PATHS = ("avx512", "avx2", "portable")
ROOT = Path(__file__).resolve().parent.parent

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


def child_main(inputs_file: str, out_dir: str) -> None:
    """Run in a child with ``PLANARIK_SIMD`` set: save the threads=1 results, compare threads=2."""
    out = Path(out_dir)
    out.mkdir(parents=True)
    with np.load(inputs_file) as data:
        inputs = {key: data[key] for key in data.files}
    names, thread_mismatches = [], []
    for name, array in run_cases(inputs, threads=1):
        np.save(out / f"{name}.npy", array)
        names.append(name)
    for name, array in run_cases(inputs, threads=2):
        saved = np.load(out / f"{name}.npy")
        if not same_bits(saved, array):
            thread_mismatches.append(describe_difference(name, saved, array))
    report = {
        "forced": os.environ.get("PLANARIK_SIMD"),
        "simd_path": planarik.simd_path(),
        "simd_paths": list(planarik.simd_paths()),
        "names": names,
        "thread_mismatches": thread_mismatches,
    }
    (out / "report.json").write_text(json.dumps(report))


def run_child(path: str, inputs_file: Path, out_dir: Path) -> dict:
    env = dict(os.environ, PLANARIK_SIMD=path)
    done = subprocess.run(
        [sys.executable, __file__, str(inputs_file), str(out_dir)],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )
    assert done.returncode == 0, f"child with PLANARIK_SIMD={path} failed:\n{done.stderr[-3000:]}"
    return json.loads((out_dir / "report.json").read_text())


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[dict, Path]]:
    """One child per SIMD path of this CPU: its report and the directory of its arrays."""
    paths = planarik.simd_paths()
    root = tmp_path_factory.mktemp("simd")
    inputs_file = root / "inputs.npz"
    np.savez(inputs_file, **make_inputs(np.random.default_rng(2024)))
    return {path: (run_child(path, inputs_file, root / path), root / path) for path in paths}


def test_the_paths_this_cpu_runs_are_listed_and_one_is_in_use():
    paths = planarik.simd_paths()
    assert isinstance(paths, tuple) and "portable" in paths, paths
    assert set(paths) <= set(KNOWN_PATHS) and len(set(paths)) == len(paths), paths
    assert planarik.simd_path() in paths


def test_each_child_runs_the_path_it_forced(runs):
    for path, (report, _) in runs.items():
        assert report["forced"] == path
        assert report["simd_path"] == path, f"PLANARIK_SIMD={path} ran {report['simd_path']}"
        assert tuple(report["simd_paths"]) == planarik.simd_paths()


def test_threads_1_and_2_agree_bitwise_on_every_path(runs):
    mismatches = [
        f"[{path}] {line}" for path, (r, _) in runs.items() for line in r["thread_mismatches"]
    ]
    assert not mismatches, f"{len(mismatches)} arrays differ:\n" + "\n".join(mismatches[:20])


def test_every_path_gives_bitwise_the_same_results(runs):
    if len(runs) < 2:
        pytest.skip(f"this CPU runs only the {next(iter(runs))!r} path: nothing to compare it with")
    (first, (report, first_dir)), *others = runs.items()
    mismatches = []
    for path, (other_report, directory) in others:
        assert other_report["names"] == report["names"]
        for name in report["names"]:
            a, b = np.load(first_dir / f"{name}.npy"), np.load(directory / f"{name}.npy")
            if not same_bits(a, b):
                mismatches.append(f"[{first} vs {path}] {describe_difference(name, a, b)}")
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


def test_a_path_this_cpu_cannot_run_is_refused_at_import():
    unsupported = [path for path in KNOWN_PATHS if path not in planarik.simd_paths()]
    if not unsupported:
        pytest.skip(f"this CPU runs every path ({', '.join(KNOWN_PATHS)})")
    for path in unsupported:
        done = import_with(path)
        assert done.stdout.startswith("raised") and "PlanarikError" in done.stdout, done.stdout


if __name__ == "__main__":
    child_main(*sys.argv[1:])
