"""Ctrl-C during a long job: the child that runs the job, and the driver that interrupts it.

Shared by ``tests/test_engine_faults.py`` (which checks that the job stops long before it could
have finished) and ``benches/interrupt_latency.py`` (which prints how long the stop took; the
goal is 0.2 s, measured there and not asserted in tests).

Run as a script, this file is the child: ``python interrupt_cases.py CASE THREADS SECONDS``. It
sizes the job to take about ``SECONDS`` on one core (timing smaller jobs of the same kind),
estimates how long it takes with ``THREADS``, prints ``start <estimate>`` just before it
starts, and when the job ends prints ``interrupted <t>`` (``KeyboardInterrupt`` arrived at
``time.monotonic() = t``) or ``finished <t>``. Then it checks that a small call still gives the
same result as before the interrupt (``after ok`` or ``after wrong``).
"""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass

CASES = ("solve", "plan-previous", "plan-initial", "one-row", "one-arm-solve")
"""``one-row``: a single optimised row (``solve_batch``, n = 1000, joint manipulability) whose
size is its number of starts; ``one-arm-solve``: the same through ``PlanarArm.solve``, which
keeps the GIL. Both stop inside the row, between the optimiser's iterations and starts."""
SOLVE_LINKS, PLAN_LINKS, PLAN_POINTS = 1000, 100, 100
CALIBRATION_SECONDS = 0.3


def make_job(case: str, size: int, threads: int | None):
    """A callable running ``case`` at ``size`` (targets or paths), and its inputs' rng seed."""
    import numpy as np

    import planarik

    rng = np.random.default_rng(size)
    if case.startswith("one-"):
        lengths = np.random.default_rng(5).uniform(0.5, 2.0, SOLVE_LINKS)
        seed = np.zeros(SOLVE_LINKS)
        target = np.array([0.3, 0.2]) * lengths.sum()
        objective = planarik.Objective("joint")
        starts = min(size, 1024)  # the most planarik takes; about 13 s here
        if case == "one-row":

            def job():
                return planarik.solve_batch(
                    lengths, seed, target[None], objective=objective, starts=starts, threads=threads
                )

            return job
        arm = planarik.PlanarArm(lengths)

        def job():
            return (arm.solve(target, seed, objective=objective, starts=starts).link_angles,)

        return job
    if case == "solve":
        lengths = rng.uniform(0.5, 2.0, SOLVE_LINKS)
        seed = rng.uniform(-np.pi, np.pi, SOLVE_LINKS)
        targets = rng.uniform(-0.5, 0.5, (size, 2)) * lengths.sum()

        def job():
            return planarik.solve_batch(lengths, seed, targets, threads=threads)

        return job
    seeding = case.split("-", 1)[1]
    lengths = rng.uniform(0.5, 2.0, PLAN_LINKS)
    q0 = rng.uniform(-np.pi, np.pi, PLAN_LINKS)
    angle = rng.uniform(-np.pi, np.pi, (size, 1)) + np.linspace(0.0, 1.0, PLAN_POINTS)
    radius = 0.5 * lengths.sum()
    paths = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)

    def job():
        return planarik.plan_batch(lengths, q0, paths, seeding=seeding, threads=threads)

    return job


def seconds_per_unit(case: str, threads: int | None) -> float:
    """Time per target (or path) of ``case``, from jobs grown until one takes long enough."""
    size = 8
    while True:
        job = make_job(case, size, threads)
        start = time.perf_counter()
        job()
        elapsed = time.perf_counter() - start
        if elapsed >= CALIBRATION_SECONDS:
            return elapsed / size
        size *= 2


def child(case: str, threads_arg: str, seconds_arg: str) -> None:
    import numpy as np

    threads = None if threads_arg == "None" else int(threads_arg)
    size = max(1, int(float(seconds_arg) / seconds_per_unit(case, 1)))
    estimate = size * seconds_per_unit(case, threads)
    small = make_job(case, 64, threads)
    before = small()
    job = make_job(case, size, threads)
    print(f"start {estimate:.3f} {size}", flush=True)
    try:
        job()
    except KeyboardInterrupt:
        print(f"interrupted {time.monotonic():.6f}", flush=True)
    else:
        print(f"finished {time.monotonic():.6f}", flush=True)
    after = small()
    same = all(np.array_equal(a, b, equal_nan=True) for a, b in zip(before, after))
    print("after ok" if same else "after wrong", flush=True)


@dataclass
class Outcome:
    """What happened to one interrupted job."""

    case: str
    threads: int | None
    estimate: float
    """Seconds the job would have taken, from the child's calibration."""
    interrupted: bool
    """The child got ``KeyboardInterrupt`` (rather than the job finishing)."""
    latency: float
    """Seconds from the SIGINT to the end of the job (exception or return)."""
    after_ok: bool
    returncode: int
    stderr: str


def _lines(stream) -> queue.Queue:
    """A queue that receives the lines of ``stream`` (then None at its end)."""
    lines: queue.Queue = queue.Queue()

    def pump():
        for line in stream:
            lines.put(line.strip())
        lines.put(None)

    threading.Thread(target=pump, daemon=True).start()
    return lines


def _next(lines: queue.Queue, timeout: float, what: str) -> list[str]:
    try:
        line = lines.get(timeout=timeout)
    except queue.Empty:
        raise TimeoutError(f"the child said nothing within {timeout:.0f} s ({what})") from None
    if line is None:
        raise EOFError(f"the child exited before {what}")
    return line.split()


def interrupt(case: str, threads: int | None, seconds: float = 10.0, delay: float = 0.5) -> Outcome:
    """Start ``case`` in a child, send SIGINT ``delay`` seconds after it starts, and report."""
    process = subprocess.Popen(
        [sys.executable, os.path.abspath(__file__), case, str(threads), str(seconds)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    lines = _lines(process.stdout)
    try:
        try:
            words = _next(lines, 300.0, "the job started")
            assert words[0] == "start", f"unexpected child output {words!r}"
            estimate = float(words[1])
            time.sleep(delay)
            sent = time.monotonic()
            os.kill(process.pid, signal.SIGINT)
            end = _next(lines, 3 * estimate + 60.0, "the job ended")
            after = _next(lines, 60.0, "the call after the job")
            process.wait(timeout=60)
        except (TimeoutError, EOFError, AssertionError) as error:
            process.kill()
            process.wait()
            raise AssertionError(f"{error}; stderr:\n{process.stderr.read()[-3000:]}") from None
        stderr = process.stderr.read()
    finally:
        if process.poll() is None:
            process.kill()
        process.wait()
        process.stdout.close()
        process.stderr.close()
    return Outcome(
        case,
        threads,
        estimate,
        end[0] == "interrupted",
        float(end[1]) - sent,
        after == ["after", "ok"],
        process.returncode,
        stderr,
    )


if __name__ == "__main__":
    child(*sys.argv[1:])
