"""How long Ctrl-C takes to stop a long job: SIGINT to KeyboardInterrupt, per case and thread count.

    python benches/interrupt_latency.py                 # each case 3 times, jobs of ~10 s
    python benches/interrupt_latency.py --repeat 5 --seconds 20

Each run starts a child (``tests/interrupt_cases.py``) that sizes its job to take about
``--seconds`` on one core (``solve_batch`` at n = 1000 with one seed, ``plan_batch`` at
n = 100 with each seeding), sends it SIGINT 0.5 s after the job starts, and measures in the
child, on the system-wide monotonic clock, when ``KeyboardInterrupt`` arrived. The goal is
0.2 s whatever the job's size and thread count; the tests only check that the job stops long
before it could have finished (they assert no wall-clock bound).
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from interrupt_cases import CASES, interrupt  # noqa: E402

GOAL = 0.2
"""Seconds from SIGINT to KeyboardInterrupt."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per case (default 3)")
    parser.add_argument("--seconds", type=float, default=10.0, help="job size on one core")
    parser.add_argument("--threads", default="1,2", help="thread counts (default 1,2)")
    args = parser.parse_args(argv)
    counts = [None if t == "None" else int(t) for t in args.threads.split(",")]
    header = f"{'case':<15}{'thr':>5}{'job (s)':>10}{'median (s)':>12}{'worst (s)':>11}  goal"
    print(header)
    print("-" * len(header))
    failed = 0
    for case in CASES:
        for threads in counts:
            outcomes = [interrupt(case, threads, args.seconds) for _ in range(args.repeat)]
            latencies = [o.latency for o in outcomes]
            stopped = all(o.interrupted and o.after_ok and o.returncode == 0 for o in outcomes)
            worst = max(latencies)
            ok = stopped and worst <= GOAL
            failed += not ok
            verdict = "PASS" if ok else ("FAIL" if stopped else "FAIL (no KeyboardInterrupt)")
            print(
                f"{case:<15}{threads!s:>5}{statistics.median(o.estimate for o in outcomes):>10.2f}"
                f"{statistics.median(latencies):>12.3f}{worst:>11.3f}  {verdict} (<= {GOAL} s)",
                flush=True,
            )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
