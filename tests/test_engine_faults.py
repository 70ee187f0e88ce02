"""Faults a user hits in the engine: fork, Ctrl-C, a pool that cannot start, thread counts that
build huge pools, and Rust panics reaching Python.

Every scenario runs in a child interpreter, so a hang, a signal or a resource limit stays out of
the test process; a hang is caught by a generous guard (a hang detector, not a speed test), and
no test asserts a wall-clock bound (the Ctrl-C latency goal, 0.2 s, is measured by
``benches/interrupt_latency.py``).
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from interrupt_cases import CASES, interrupt

import planarik

PANIC_MARKERS = ("panicked", "stack backtrace", "RUST_BACKTRACE", "PanicException")
HANG_GUARD = 120
"""Seconds after which a child that has not answered is taken to hang."""
ROWS = 200_000
"""Targets per batch: many blocks, so the pools are used."""
MEMORY_LIMIT = 1 << 30
"""RLIMIT_AS for the pool-failure children: enough for numpy and planarik, not for 2000 threads."""


def run_script(code: str, *args: str, env: dict | None = None, timeout: float = 300.0):
    """Run ``code`` in a new interpreter (its own process group); kill the group if it hangs."""
    environment = dict(os.environ, RUST_BACKTRACE="1", **(env or {}))
    process = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(code), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=environment,
        start_new_session=True,
    )
    try:
        stdout, stderr = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        stdout, stderr = process.communicate()
        pytest.fail(f"the child hung for {timeout:.0f} s; stdout:\n{stdout}\nstderr:\n{stderr}")
    return process.returncode, stdout, stderr


def assert_no_panic(stderr: str) -> None:
    lines = stderr.splitlines()
    hits = [i for i, line in enumerate(lines) if any(m in line for m in PANIC_MARKERS)]
    shown = "\n".join(lines[i] + "\n  " + "".join(lines[i + 1 : i + 2]) for i in hits[:3])
    assert not hits, f"a Rust panic reached the process:\n{shown}"


def last_json(stdout: str):
    lines = [line for line in stdout.splitlines() if line.startswith(("{", "["))]
    assert lines, f"the child printed no report:\n{stdout}"
    return json.loads(lines[-1])


def write_inputs(tmp_path: Path, rows: int = ROWS) -> tuple[Path, planarik.SolveBatchResult]:
    """Inputs of a many-block batch on the paper's arm, saved for the child, and the result
    of solving them here with one thread (what every thread count must reproduce)."""
    rng = np.random.default_rng(0)
    lengths = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
    seeds = rng.uniform(-np.pi, np.pi, (rows, 5))
    targets = rng.uniform(-16.0, 16.0, (rows, 2))  # about 30% unreachable
    inputs = tmp_path / "inputs.npz"
    np.savez(inputs, lengths=lengths, seeds=seeds, targets=targets)
    return inputs, planarik.solve_batch(lengths, seeds, targets, threads=1)


def saved_equals(directory: Path, label: str, expected: planarik.SolveBatchResult) -> bool:
    q, status = np.load(directory / f"{label}-q.npy"), np.load(directory / f"{label}-status.npy")
    return (
        q.tobytes() == expected.link_angles.tobytes()
        and status.tobytes() == expected.status.tobytes()
    )


# A script's common start: the inputs, a solve, and saving a result under a label.
PRELUDE = """
import hashlib, json, os, sys
import numpy as np
import planarik

data = np.load(sys.argv[1])
lengths, seeds, targets = data["lengths"], data["seeds"], data["targets"]
out = sys.argv[2] if len(sys.argv) > 2 else None

def solve(threads):
    return planarik.solve_batch(lengths, seeds, targets, threads=threads)

def digest(result):
    return [hashlib.sha256(a.tobytes()).hexdigest() for a in result]

def save(label, result):
    np.save(os.path.join(out, label + "-q.npy"), result[0])
    np.save(os.path.join(out, label + "-status.npy"), result[1])
"""

# ---------------------------------------------------------------------------------------------
# fork: a child forked after the parent used the pools must not inherit dead pools

FORK_PROCESS = (
    PRELUDE
    + """
import multiprocessing, warnings
warnings.simplefilter("ignore", DeprecationWarning)  # Python 3.12+: fork with threads running
parent = {threads: digest(solve(threads)) for threads in (2, None, 1)}  # the pools now exist

def child():
    for threads in (None, 2, 1):
        save(f"child-{threads}", solve(threads))

process = multiprocessing.get_context("fork").Process(target=child)
process.start()
process.join(timeout=int(sys.argv[3]))
hung = process.is_alive()
if hung:
    process.kill()
    process.join()
print(json.dumps({"hung": hung, "exitcode": process.exitcode, "parent": parent}))
"""
)


def test_a_forked_child_solves_after_the_parent_used_the_pools(tmp_path):
    inputs, expected = write_inputs(tmp_path)
    code, stdout, stderr = run_script(FORK_PROCESS, str(inputs), str(tmp_path), str(HANG_GUARD))
    assert_no_panic(stderr)
    assert code == 0, stderr[-3000:]
    report = last_json(stdout)
    assert not report["hung"], (
        f"the forked child hung for {HANG_GUARD} s in solve_batch (threads=None, 2, 1) after "
        "the parent had used the global pool and threads=2 and 1"
    )
    assert report["exitcode"] == 0, stderr[-3000:]
    want = [hashlib.sha256(a.tobytes()).hexdigest() for a in expected]
    assert report["parent"] == {"2": want, "null": want, "1": want}
    for threads in (None, 2, 1):
        assert saved_equals(tmp_path, f"child-{threads}", expected), f"child, threads={threads}"


FORK_EXECUTOR = (
    PRELUDE
    + """
import multiprocessing, warnings
from concurrent.futures import ProcessPoolExecutor, TimeoutError
warnings.simplefilter("ignore", DeprecationWarning)  # Python 3.12+: fork with threads running
parent = digest(solve(2)); digest(solve(None)); digest(solve(1))

def job(threads):
    return digest(solve(threads))

context = multiprocessing.get_context("fork")
executor = ProcessPoolExecutor(max_workers=2, mp_context=context)
futures = [(threads, executor.submit(job, threads)) for threads in (None, 2, 1, None, 2)]
results, hung = [], []
for threads, future in futures:
    try:
        results.append([str(threads), future.result(timeout=int(sys.argv[3]))])
    except TimeoutError:
        hung.append(str(threads))
        break
if hung:
    for process in multiprocessing.active_children():
        process.kill()
    print(json.dumps({"hung": hung, "parent": parent, "results": results}), flush=True)
    os._exit(0)
executor.shutdown()
print(json.dumps({"hung": hung, "parent": parent, "results": results}))
"""
)


def test_a_fork_process_pool_executor_solves_after_the_parent_used_the_pools(tmp_path):
    inputs, expected = write_inputs(tmp_path)
    code, stdout, stderr = run_script(FORK_EXECUTOR, str(inputs), str(tmp_path), str(HANG_GUARD))
    assert_no_panic(stderr)
    assert code == 0, stderr[-3000:]
    report = last_json(stdout)
    assert not report["hung"], (
        f"a ProcessPoolExecutor(mp_context=fork) worker hung for {HANG_GUARD} s in solve_batch "
        f"(threads={report['hung'][0]}) after the parent had used the pools"
    )
    assert len(report["results"]) == 5
    for threads, digests in report["results"]:
        assert digests == report["parent"], f"worker result differs, threads={threads}"


# ---------------------------------------------------------------------------------------------
# Ctrl-C: a long job stops with KeyboardInterrupt long before it could have finished


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("case", CASES)
def test_ctrl_c_stops_a_long_job_with_keyboard_interrupt(case, threads):
    outcome = interrupt(case, threads, seconds=10.0, delay=0.5)
    assert_no_panic(outcome.stderr)
    assert outcome.returncode == 0, outcome.stderr[-3000:]
    assert outcome.interrupted, f"{case} ran to its end: KeyboardInterrupt never arrived"
    assert outcome.latency < outcome.estimate / 3, (
        f"{case}, threads={threads}: KeyboardInterrupt arrived {outcome.latency:.2f} s after "
        f"SIGINT, in a job estimated at {outcome.estimate:.2f} s: the signal waited for the job"
    )
    assert outcome.after_ok, "after the interrupt, a small call gave another result than before"


# ---------------------------------------------------------------------------------------------
# A pool that cannot start: a clean PlanarikError, and later calls work

POOL_FAILURE = """
import resource, sys
limit = int(sys.argv[3])
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
"""


def attempts(steps: str) -> str:
    """A script that tries each ``(label, call)`` of ``steps`` and reports what happened."""
    return (
        POOL_FAILURE
        + PRELUDE
        + """
print("imported", flush=True)
report = []
def attempt(label, call):
    try:
        result = call()
    except BaseException as error:
        names = [c.__module__ + "." + c.__qualname__ for c in type(error).__mro__]
        report.append({"label": label, "ok": False, "types": names, "message": str(error)})
    else:
        if isinstance(result, planarik.SolveBatchResult):
            save(label, result)
        report.append({"label": label, "ok": True})
"""
        + steps
        + "\nprint(json.dumps(report))\n"
    )


def run_attempts(tmp_path: Path, steps: str, env: dict | None = None):
    inputs, expected = write_inputs(tmp_path)
    code, stdout, stderr = run_script(
        attempts(steps), str(inputs), str(tmp_path), str(MEMORY_LIMIT), env=env
    )
    assert stdout.startswith("imported"), (
        f"numpy and planarik do not import under RLIMIT_AS = {MEMORY_LIMIT}:\n{stderr[-3000:]}"
    )
    assert code == 0, stderr[-3000:]
    return {step["label"]: step for step in last_json(stdout)}, expected, stderr


def is_planarik_error(step: dict) -> bool:
    return not step["ok"] and "planarik.errors.PlanarikError" in step["types"]


def describe(step: dict) -> str:
    if step["ok"]:
        return f"{step['label']}: succeeded"
    return f"{step['label']}: raised {step['types'][0]}: {step['message']}"


def test_a_global_pool_that_cannot_start_raises_planarik_error_and_later_calls_work(tmp_path):
    steps = """
paths = np.stack([targets[:100_000:50]] * 100, axis=1)  # 2000 paths of 100 points
attempt("none", lambda: solve(None))
attempt("one", lambda: solve(1))
attempt("none-again", lambda: solve(None))
attempt("plan-none", lambda: planarik.plan_batch(lengths, seeds[0], paths, threads=None))
attempt("manipulability-none", lambda: planarik.manipulability(lengths, seeds, threads=None))
attempt("one-again", lambda: solve(1))
"""
    report, expected, stderr = run_attempts(tmp_path, steps, env={"RAYON_NUM_THREADS": "2000"})
    assert is_planarik_error(report["none"]), describe(report["none"])
    for label in ("one", "one-again"):
        assert report[label]["ok"], describe(report[label])
        assert saved_equals(tmp_path, label, expected), f"{label}: a wrong result"
    for label in ("none-again", "plan-none", "manipulability-none"):
        assert report[label]["ok"] or is_planarik_error(report[label]), describe(report[label])
    if report["none-again"]["ok"]:
        assert saved_equals(tmp_path, "none-again", expected)
    assert_no_panic(stderr)


def test_explicit_thread_counts_under_a_memory_limit_fail_cleanly(tmp_path):
    steps = """
attempt("2000", lambda: solve(2000))
attempt("1024", lambda: solve(1024))
attempt("one", lambda: solve(1))
attempt("two", lambda: solve(2))
attempt("none", lambda: solve(None))
"""
    report, expected, stderr = run_attempts(tmp_path, steps)
    assert is_planarik_error(report["2000"]), describe(report["2000"])
    assert report["1024"]["ok"] or is_planarik_error(report["1024"]), describe(report["1024"])
    for label in ("one", "two", "none") + (("1024",) if report["1024"]["ok"] else ()):
        assert report[label]["ok"], describe(report[label])
        assert saved_equals(tmp_path, label, expected), f"threads={label}: a wrong result"
    assert_no_panic(stderr)


# ---------------------------------------------------------------------------------------------
# Thread counts: no 1024-thread pool for a 10 ms job, no pools piling up

THREAD_COUNT = """
import json, os
import numpy as np
import planarik

def threads_now():
    return len(os.listdir("/proc/self/task"))

rng = np.random.default_rng(1)
lengths = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
seeds = rng.uniform(-np.pi, np.pi, (60_000, 5))  # about 10 ms on one thread
targets = rng.uniform(-16.0, 16.0, (60_000, 2))
def solve(threads):
    return planarik.solve_batch(lengths, seeds, targets, threads=threads)
expected = solve(1)
def same(result):
    return all(a.tobytes() == b.tobytes() for a, b in zip(result, expected))
before = threads_now()
correct = same(solve(1024))
after_1024 = threads_now()
counts = []
for _ in range(2):
    for threads in range(3, 41):
        correct &= same(solve(threads))
        counts.append(threads_now())
print(json.dumps({"before": before, "after_1024": after_1024, "counts": counts,
                  "correct": correct, "cpus": os.cpu_count()}))
"""


def test_thread_counts_do_not_build_or_keep_huge_pools():
    code, stdout, stderr = run_script(THREAD_COUNT)
    assert_no_panic(stderr)
    assert code == 0, stderr[-3000:]
    report = last_json(stdout)
    assert report["correct"], "a thread count gave another result than threads=1"
    grown = report["after_1024"] - report["before"]
    assert grown <= 64, f"solve_batch(threads=1024) on a 10 ms job left {grown} more threads"
    cap = 64 + report["cpus"]
    peak = max(report["counts"]) - report["before"]
    assert peak <= cap, (
        f"after calls with threads=3..40 (twice) the process has {peak} more threads than at "
        f"the start (cap {cap}): pools pile up; counts {report['counts']}"
    )


# ---------------------------------------------------------------------------------------------
# No Rust panic reaches Python: odd but legal inputs work, bad ones raise planarik's errors

BATTERY = """
import json, math
import numpy as np
import planarik

report = []
def attempt(label, call):
    try:
        call()
    except planarik.PlanarikError:
        report.append([label, "planarik"])
    except BaseException as error:
        names = [c.__module__ + "." + c.__qualname__ for c in type(error).__mro__]
        report.append([label, "other", names, str(error)[:300]])
    else:
        report.append([label, "ok"])

L = np.array([1.0, 0.8, 0.5])
arms = {
    "tiny": [1e-300, 1e-300], "huge": [1e300, 1e300], "overflowing": [1.7e308, 1.7e308],
    "largest": [np.finfo(float).max, 1.0], "subnormal-first": [5e-324, 1.0],
    "subnormal-last": [1.0, 5e-324], "subnormals": [5e-324] * 3, "wide": [1e200, 1e-200],
    "ratio": [1e-150, 1e150, 1e-150], "paper": [4.0, 3.5, 3.0, 2.5, 2.0],
}
rng = np.random.default_rng(5)
for name, ls in arms.items():
    ls = np.array(ls)
    n = ls.size
    with np.errstate(over="ignore"):
        reach = float(np.sum(ls))
    reach = reach if math.isfinite(reach) else 1e308
    points = {
        "zero": [0.0, 0.0], "reach": [reach, 0.0], "inside": [reach / 2, reach / 3],
        "huge": [1e308, 1e308], "subnormal": [5e-324, 0.0], "negative-zero": [-0.0, -0.0],
    }
    for where, t in points.items():
        for policy in ("nan", "clamp", "raise"):
            attempt(f"solve_batch {name} {where} {policy}", lambda: planarik.solve_batch(
                ls, np.zeros(n), np.array([t] * 3), unreachable=policy))
            attempt(f"PlanarArm.solve {name} {where} {policy}",
                    lambda: planarik.PlanarArm(ls).solve(t, np.zeros(n), unreachable=policy))
        for seeding in ("initial", "previous"):
            attempt(f"plan_batch {name} {where} {seeding}", lambda: planarik.plan_batch(
                ls, np.zeros(n), np.array([t] * 4), seeding=seeding, unreachable="clamp"))
    many = rng.uniform(-1.5, 1.5, (100_000, 2)) * min(reach, 1e300)
    for threads in (None, 2):
        attempt(f"solve_batch {name} many threads={threads}", lambda: planarik.solve_batch(
            ls, rng.uniform(-4, 4, (100_000, n)), many, unreachable="clamp", threads=threads))
    for wrt in ("link", "joint"):
        attempt(f"manipulability {name} {wrt}",
                lambda: planarik.manipulability(ls, rng.uniform(-4, 4, (7, n)), wrt=wrt))
    attempt(f"forward_kinematics {name}",
            lambda: planarik.forward_kinematics(ls, np.full((3, n), 1e300)))
for value in (1e300, -1e300, 1e16, 5e-324, 2.0**1023):
    attempt(f"seed {value}", lambda: planarik.solve_batch(L, np.full(3, value), [[1.0, 0.5]]))
    attempt(f"fk {value}", lambda: planarik.forward_kinematics(L, np.full(3, value)))
    attempt(f"manipulability {value}", lambda: planarik.manipulability(L, np.full(3, value)))
z3, z32 = np.zeros(3), np.zeros((3, 2))
calls = {
    "empty targets": lambda: planarik.solve_batch(L, z3, np.zeros((0, 2))),
    "empty seeds": lambda: planarik.solve_batch(L, np.zeros((0, 3)), np.zeros((0, 2))),
    "empty paths": lambda: planarik.plan_batch(L, z3, np.zeros((0, 5, 2))),
    "empty path": lambda: planarik.plan_batch(L, z3, np.zeros((4, 0, 2)), seeding="previous"),
    "empty manipulability": lambda: planarik.manipulability(L, np.zeros((5, 0, 3))),
    "empty fk": lambda: planarik.forward_kinematics(L, np.zeros((0, 0, 3))),
    "0-d q": lambda: planarik.manipulability(L, np.float64(1.0)),
    "strided": lambda: planarik.solve_batch(L, np.zeros((10, 6))[:, ::2], np.ones((10, 4))[:, ::2]),
    "fortran": lambda: planarik.solve_batch(L, np.zeros((3, 10)).T, np.ones((2, 10)).T),
    "broadcast": lambda: planarik.solve_batch(
        L, np.broadcast_to(z3, (5, 3)), np.broadcast_to([1.0, 0], (5, 2))),
    "float32": lambda: planarik.solve_batch(
        L.astype(np.float32), z3.astype(np.float32), z32.astype(np.float32)),
    "ints": lambda: planarik.solve_batch([1, 1, 1], [0, 0, 0], [[1, 1]]),
    "bools": lambda: planarik.solve_batch(L, z3, np.ones((2, 2), bool)),
    "objects": lambda: planarik.solve_batch(L, z3, np.array([[1, None]], dtype=object)),
    "complex": lambda: planarik.solve_batch(L, z3, np.ones((2, 2), complex)),
    "string": lambda: planarik.solve_batch(L, z3, "ab"),
    "nan": lambda: planarik.solve_batch(L, z3, [[np.nan, 0]]),
    "inf length": lambda: planarik.solve_batch([1, np.inf], np.zeros(2), [[1, 0]]),
    "one link": lambda: planarik.solve_batch([1.0], [0.0], [[1, 0]]),
    "no links": lambda: planarik.solve_batch(np.zeros(0), np.zeros(0), [[1, 0]]),
    "negative length": lambda: planarik.solve_batch([1.0, -1.0], [0.0, 0], [[1, 0]]),
    "threads 0": lambda: planarik.solve_batch(L, z3, [[1, 0]], threads=0),
    "threads 2**70": lambda: planarik.solve_batch(L, z3, [[1, 0]], threads=2**70),
    "threads np.int64": lambda: planarik.solve_batch(L, z3, [[1, 0]], threads=np.int64(2)),
    "policy": lambda: planarik.solve_batch(L, z3, [[1, 0]], unreachable="x"),
    "seeding": lambda: planarik.plan_batch(L, z3, [[1, 0]], seeding="x"),
    "wrt": lambda: planarik.manipulability(L, z3, wrt="x"),
    "batch sizes": lambda: planarik.solve_batch(L, np.zeros((3, 3)), np.zeros((4, 2))),
    "plan sizes": lambda: planarik.plan_batch(L, np.zeros((3, 3)), np.zeros((4, 5, 2))),
    "raise": lambda: planarik.solve_batch(L, z3, [[100, 0]], unreachable="raise"),
    "plan raise": lambda: planarik.plan_batch(L, z3, [[100, 0]], unreachable="raise"),
    "100k links": lambda: planarik.solve_batch(np.ones(100_000), np.zeros(100_000), [[1, 0]]),
    "arm plan": lambda: planarik.PlanarArm(L).plan(z3, np.zeros((0, 2))),
}
for label, call in calls.items():
    attempt(label, call)
print(json.dumps(report))
"""


def test_no_rust_panic_reaches_python():
    code, stdout, stderr = run_script(BATTERY)
    assert_no_panic(stderr)
    assert code == 0, stderr[-3000:]
    report = last_json(stdout)
    others = [entry for entry in report if entry[1] == "other"]
    assert not others, f"{len(others)} calls raised something else than PlanarikError: {others[:5]}"
    assert sum(entry[1] == "ok" for entry in report) > len(report) / 2
