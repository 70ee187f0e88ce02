"""planarik.dask on a 2-worker LocalCluster against one in-process ``threads=2`` call.

    python benches/dask_throughput.py                 # 2e7 targets, chunks of 1e6, best of 5
    python benches/dask_throughput.py --count 2e6 --rounds 1

A script, not a pytest module. The paper's arm, targets uniform in the square [-16, 16]^2 (about
31% out of reach, NaN rows) and random seeds, from a fixed seed, written once to one .npy file
of rows ``(x, y, seed_1 .. seed_5)`` (and the targets alone to a second one, for the shared
seed); each dask task reads a chunk of rows through a memory map (from the page cache after the
first round), so a chunk's targets and seeds are on one worker.
Three measurements, each the best of ``--rounds`` rounds taken in turn (the machine's load
changes over a run; interleaving gives each the same):

- **in-process**: ``planarik.solve_batch(..., threads=2)`` on the arrays in memory (loaded
  before the clock starts), outputs allocated by the call;
- **dask, reduced**: ``planarik.dask.solve_batch`` (one thread per task, one task per worker at
  a time), of which only the status counts and each chunk's first row of angles leave the
  workers (checked against the in-process result): the engine's throughput on the cluster,
  reading included;
- **dask, to zarr**: the same, every row written to a zarr store (the angles uncompressed), with
  ``examples/dask_1e8.py``'s helpers (imported from it): the whole pipeline.

Per worker it reports the largest peak resident memory of a round (``VmHWM``, reset before it)
above the worker's resident memory just before, next to the size of one chunk's input and
output. Both seedings of the rows are measured: one seed shared by all targets (planarik's fast
path) and one seed per target.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from dask_1e8 import (  # noqa: E402 - the example's cluster, rows, writes and memory probes
    local_cluster,
    memmapped_rows,
    peak_memory,
    reset_peak,
    zarr_writes,
)

LENGTHS = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
Q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    import dask
    import dask.array as da
    from distributed import Client

    import planarik
    import planarik.dask

    count, chunk = int(args.count), int(args.chunk)
    folder = Path(tempfile.mkdtemp(prefix="planarik-bench-dask-"))
    try:
        # One file of rows (x, y, seed_1 .. seed_5): a task reads a chunk's targets and seeds
        # together, so they are on one worker (two files would be read by two tasks, often on
        # two workers, and one of the chunks would cross between them).
        rows = _write(folder / "rows.npy", np.random.default_rng(2026), count, chunk)
        only_targets = folder / "targets.npy"  # the same targets alone, for the shared seed
        np.save(only_targets, np.load(rows, mmap_mode="r")[:, :2])
        chunk_mb = chunk * 8 * (2 + 5 + 5) / 2**20 + chunk / 2**20
        print(
            f"{count:.0e} targets, chunks of {chunk:.0e} ({chunk_mb:.0f} MiB in and out with "
            f"per-row seeds), best of {args.rounds} interleaved rounds; "
            f"{planarik.simd_path()} kernel; load average {_load()}"
        )
        with local_cluster(2) as cluster, Client(cluster) as client:
            table = memmapped_rows(rows, chunk)
            warm = planarik.dask.solve_batch(LENGTHS, Q0, table[: 2 * chunk, :2])
            dask.compute(warm.status.sum())  # the workers import planarik
            for seeding in ("shared", "per-row"):
                loaded = np.load(rows)
                targets_np = np.ascontiguousarray(loaded[:, :2])
                seeds_np = Q0 if seeding == "shared" else np.ascontiguousarray(loaded[:, 2:])
                del loaded
                reference = planarik.solve_batch(LENGTHS, seeds_np, targets_np, threads=2)
                starts = np.cumsum((0,) + table.chunks[0][:-1])
                want = (np.bincount(reference.status, minlength=3), reference.link_angles[starts])
                del reference
                if seeding == "shared":
                    targets, seeds = memmapped_rows(only_targets, chunk), Q0
                else:
                    targets, seeds = table[:, :2], table[:, 2:]
                result = planarik.dask.solve_batch(LENGTHS, seeds, targets)
                # Per chunk: the status counts and the first row of angles (every chunk's
                # task solves all of its rows; only these few numbers leave the worker).
                counts = da.bincount(result.status, minlength=3)
                blocks = ((1,) * len(targets.chunks[0]), (LENGTHS.size,))
                firsts = result.link_angles.map_blocks(_first_row, chunks=blocks, dtype=float)

                def in_process(t=targets_np, s=seeds_np):
                    return planarik.solve_batch(LENGTHS, s, t, threads=2)

                def reduced(counts=counts, firsts=firsts):
                    return dask.compute(counts, firsts)

                def to_zarr(result=result):
                    return dask.compute(*zarr_writes(result, folder / "result.zarr"))

                best = {"in-process": float("inf"), "reduced": float("inf"), "zarr": float("inf")}
                memory: dict = {"reduced": {}, "zarr": {}}
                for _ in range(args.rounds):  # interleaved: each sees the machine's load alike
                    best["in-process"] = min(best["in-process"], _timed(in_process)[0])
                    for label, run in (("reduced", reduced), ("zarr", to_zarr)):
                        seconds, growth, got = _on_cluster(client, run)
                        best[label] = min(best[label], seconds)
                        for worker, grew in growth.items():
                            memory[label][worker] = max(memory[label].get(worker, 0), grew)
                        if label == "reduced":
                            same = got[1].tobytes() == want[1].tobytes()
                            if not (np.array_equal(got[0], want[0]) and same):
                                raise SystemExit("dask's result differs from the in-process one")
                del targets_np, seeds_np
                eager = best["in-process"]
                print(f"\nseeds {seeding}:")
                _line("in-process threads=2", count, eager)
                _line("dask 2 workers, reduced", count, best["reduced"], eager, memory["reduced"])
                _line("dask 2 workers, to zarr", count, best["zarr"], eager, memory["zarr"])
        print(f"\nload average afterwards {_load()}")
        return 0
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _load():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def _first_row(block):
    return block[:1].copy()


def _timed(run):
    start = time.perf_counter()
    out = run()
    return time.perf_counter() - start, out


def _on_cluster(client, run):
    """The time of ``run()`` on the cluster, each worker's peak memory growth, the result."""
    before = client.run(reset_peak)
    seconds, result = _timed(run)
    peaks = client.run(peak_memory)
    return seconds, {w: peak - before[w] for w, peak in peaks.items()}, result


def _line(label, count, seconds, eager=None, memory=None):
    text = f"  {label:26s} {seconds:7.3f} s  {count / seconds:.3e} targets/s"
    if eager is not None:
        text += f"  {eager / seconds:.2f}x in-process"
    if memory:
        text += "  peak per worker +" + ", +".join(
            f"{v / 2**20:.0f} MiB" for _, v in sorted(memory.items())
        )
    print(text)


def _write(path, rng, count, chunk):
    """``(count, 7)`` rows: a target uniform in [-16, 16]^2 and a seed uniform in [-pi, pi)^5."""
    out = np.lib.format.open_memmap(path, mode="w+", dtype=np.float64, shape=(count, 7))
    for start in range(0, count, chunk):
        stop = min(count, start + chunk)
        out[start:stop, :2] = rng.uniform(-16.0, 16.0, (stop - start, 2))
        out[start:stop, 2:] = rng.uniform(-np.pi, np.pi, (stop - start, 5))
    out.flush()
    del out
    return path


def _parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--count", type=float, default=2e7)
    p.add_argument("--chunk", type=float, default=1e6)
    p.add_argument("--rounds", type=int, default=5)
    return p


if __name__ == "__main__":
    sys.exit(main())
