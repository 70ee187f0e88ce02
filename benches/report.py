"""Run the benchmarks and print one table of planarik beside its references, then the goals.

    python benches/report.py            # full sizes (PLANARIK_BENCH_FULL=1), several minutes
    python benches/report.py --quick    # the small smoke sizes, about a minute
    python benches/report.py --json F   # reprint the report of an earlier run's JSON

Times are the best round of each case: on a shared machine the fastest round is the one least
disturbed by other work, the closest to what the code costs. "x numba" etc. divide the
reference's time by planarik's at the same thread count (the NumPy and pure-Python references are
single-threaded: compared at 1 thread only).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from cases import machine  # noqa: E402

REFERENCES = ("numba", "numpy", "python")
PYTEST = "-q -p no:cacheprovider --benchmark-enable --benchmark-disable-gc".split()


def run_suite(quick: bool, out: Path) -> None:
    """Run ``benches/`` with benchmarking enabled, writing pytest-benchmark JSON to ``out``."""
    env = dict(os.environ)
    # Idle worker threads must not spin: numba's OpenMP layer and OpenBLAS busy-wait after each
    # parallel call by default, taking a core from whatever is measured next.
    env.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    if quick:
        env.pop("PLANARIK_BENCH_FULL", None)
    else:
        env["PLANARIK_BENCH_FULL"] = "1"
    cmd = [sys.executable, "-m", "pytest", str(HERE), *PYTEST, f"--benchmark-json={out}"]
    code = subprocess.run(cmd, env=env, cwd=HERE.parent).returncode
    if code != 0:
        print(f"warning: pytest exited with {code}; reporting what was measured", file=sys.stderr)


def load(path: Path) -> dict:
    """``{(case, impl, threads): row}`` with the best round's time added to each ``extra_info``."""
    rows = {}
    for bench in json.loads(path.read_text())["benchmarks"]:
        info = dict(bench["extra_info"], time=bench["stats"]["min"])
        rows[info["case"], info["impl"], info["threads"]] = info
    return rows


def ratio(rows: dict, row: dict, impl: str, threads) -> float | None:
    """Time of ``impl`` on ``row``'s case over ``row``'s time (> 1: planarik is faster)."""
    other = rows.get((row["case"], impl, threads))
    return other["time"] / row["time"] if other else None


def speedup(rows: dict, row: dict) -> float | None:
    """planarik's 1-thread time over its 2-thread time on the same case."""
    if row["threads"] != 2:
        return None
    one = rows.get((row["case"], row["impl"], 1))
    return one["time"] / row["time"] if one else None


def fmt(value: float | None, spec: str = ".2f") -> str:
    return "-" if value is None else format(value, spec)


def duration(seconds: float) -> str:
    """``0.0000123 -> '12.3 us'``."""
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def table(rows: dict) -> list[str]:
    """One line per planarik measurement: rate, ratios to each reference, speed-up, ns/link."""
    head = (
        f"{'case':<30} {'impl':<15} {'thr':>3} {'best':>9} {'points/s':>10} "
        + " ".join(f"{'x ' + r:>8}" for r in REFERENCES)
        + f" {'2t/1t':>6} {'ns/link':>8}"
    )
    lines = [head, "-" * len(head)]
    for row in rows.values():
        if not row["impl"].startswith("planarik"):
            continue
        thr = row["threads"]
        # The NumPy and Python references are single-threaded: no 2-thread comparison.
        refs = [None if thr == 2 and r != "numba" else ratio(rows, row, r, thr) for r in REFERENCES]
        lines.append(
            f"{row['case']:<30} {row['impl']:<15} {fmt(thr, 'd') if thr else '-':>3} "
            f"{duration(row['time']):>9} {row['points'] / row['time']:>10.3e} "
            + " ".join(f"{fmt(r):>8}" for r in refs)
            + f" {fmt(speedup(rows, row)):>6} {_ns(row):>8.2f}"
        )
    return lines


def _find(rows: dict, kind: str, impl: str = "planarik", threads=1, **match) -> list[dict]:
    """Rows of one kind, implementation and thread count, matching ``match`` too."""
    want = dict(match, kind=kind, impl=impl, threads=threads)
    return [r for r in rows.values() if all(r.get(k) == v for k, v in want.items())]


def _ns(row: dict) -> float:
    return row["time"] / (row["points"] * row["n"]) * 1e9


def _cost_pairs(rows: dict) -> list[tuple[str, tuple[dict, dict] | None]]:
    """1-thread solve rows to compare: n=5 against the largest n (at the largest B both have),
    n=5 at its largest B against the huge arm (n=1e5), and at n=5 the smallest B against the
    largest."""
    grid = {(r["n"], r["B"]): r for r in _find(rows, "solve")}
    n_max = max((n for n, _ in grid), default=5)
    common = [b for n, b in grid if n == n_max and (5, b) in grid]
    batches = sorted(b for n, b in grid if n == 5)
    by_n = (grid[5, max(common)], grid[n_max, max(common)]) if common and n_max != 5 else None
    by_b = (grid[5, batches[0]], grid[5, batches[-1]]) if len(batches) > 1 else None
    huge = _find(rows, "huge")
    by_huge = (grid[5, batches[-1]], huge[0]) if huge and batches else None
    return [
        (f"n=5 vs n={n_max}", by_n),
        ("n=5 vs n=1e5", by_huge),
        ("B=min vs B=max at n=5", by_b),
    ]


def _goal(name: str, value, ok, detail) -> tuple[str, bool | None, str]:
    """One goal line; ``passed`` is None when the value was not measured."""
    if value is None:
        return name, None, "not measured"
    return name, ok(value), detail(value)


def goals(rows: dict) -> list[tuple[str, bool | None, str]]:
    """``(goal, passed or None if not measured, detail)`` for each goal of the project."""
    out = []
    solve5 = _find(rows, "solve", n=5)
    big = max(solve5, key=lambda r: r["B"], default=None)
    for thr in (1, 2):
        row = rows.get((big["case"], "planarik", thr)) if big else None
        r = ratio(rows, row, "numba", thr) if row else None
        name = f"solve_batch n=5 per-row >= 3x numba (stretch 4x), {thr} thread(s)"
        out.append(_goal(name, r, lambda v: v >= 3.0, lambda v: f"{v:.2f}x ({big['case']})"))
    for kind, what in (("shared", "one seed"), ("plan", "plan_batch initial")):
        for thr in (1, 2):
            found = _find(rows, kind, threads=thr)
            r = ratio(rows, found[0], "numba", thr) if found else None
            name = f"shared work ({what}) >= 4x numba per-row, {thr} thread(s)"
            out.append(_goal(name, r, lambda v: v >= 4.0, lambda v: f"{v:.2f}x"))
    twos = [r for k in ("solve", "shared", "plan", "huge") for r in _find(rows, k, threads=2)]
    ups = [(speedup(rows, r), r["case"]) for r in twos if r["points"] * r["n"] >= 5 * 10**5]
    worst = min((u for u in ups if u[0] is not None), default=None)
    name = "2 threads >= 1.8x 1 thread for B n >= 5e5"
    out.append(_goal(name, worst, lambda v: v[0] >= 1.8, lambda v: f"worst {v[0]:.2f}x ({v[1]})"))
    for label, pair in _cost_pairs(rows):
        spread = max(map(_ns, pair)) / min(map(_ns, pair)) if pair else None
        text = f"{_ns(pair[0]):.1f} vs {_ns(pair[1]):.1f} ns" if pair else ""
        name = f"cost per link-solve within 1.5x, {label}"
        out.append(_goal(name, spread, lambda v: v <= 1.5, lambda v, t=text: f"{t}, {v:.2f}x"))
    arm = _find(rows, "single", impl="planarik-arm")
    us = arm[0]["time"] * 1e6 if arm else None
    name = "PlanarArm.solve no slower than 1.7 us per call"
    out.append(_goal(name, us, lambda v: v <= 1.7, lambda v: f"{v:.2f} us"))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    parser.add_argument("--json", type=Path, help="report an existing pytest-benchmark JSON")
    parser.add_argument("--save", type=Path, help="where to keep the JSON of a new run")
    args = parser.parse_args(argv)
    path = args.json
    if path is None:
        path = args.save or Path(tempfile.mkdtemp()) / "bench.json"
        # Other work on the machine makes the 2-thread rows meaningless: say so up front.
        if hasattr(os, "getloadavg") and os.getloadavg()[0] > 0.5:
            busy = os.getloadavg()[0]
            print(f"warning: load average {busy:.2f}: timings will be disturbed", file=sys.stderr)
        run_suite(args.quick, path)
    rows = load(path)
    print(f"\nmachine: {machine()}\n")
    print("\n".join(table(rows)))
    print("\ngoals:")
    for goal, passed, detail in goals(rows):
        print(f"  {'n/a ' if passed is None else 'PASS' if passed else 'MISS'}  {goal}: {detail}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
