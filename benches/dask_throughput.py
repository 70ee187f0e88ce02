"""planarik.dask on a 2-worker LocalCluster against one in-process ``threads=2`` call.

    python benches/dask_throughput.py                 # 2e7 targets, chunks of 1e6, best of 3
    python benches/dask_throughput.py --count 2e6 --rounds 1

A script, not a pytest module. The paper's arm, targets uniform in the square [-16, 16]^2 (about
31% out of reach, NaN rows), from a fixed seed, written once to a .npy file; each dask task
reads its rows through a memory map (from the page cache after the first round). Three
measurements, best of ``--rounds``:

- **in-process**: ``planarik.solve_batch(..., threads=2)`` on the array in memory (loaded
  before the clock starts), outputs allocated by the call;
- **dask, reduced**: ``planarik.dask.solve_batch`` (one thread per task, one task per worker at
  a time), of which only the status counts and each chunk's first row of angles leave the
  workers (checked against the in-process result): the engine's throughput on the cluster;
- **dask, to zarr**: the same, every row written to a zarr store (zarr's default compression),
  as ``examples/dask_1e8.py`` does: the whole pipeline.

Per worker it reports the peak resident memory during the round (``VmHWM``, reset before it)
above the worker's resident memory just before, next to the size of one chunk's input and
output. Both seedings of the rows are measured: one seed shared by all targets (planarik's fast
path) and one random seed per target.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

LENGTHS = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
Q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    import dask
    import dask.array as da
    from distributed import Client, LocalCluster

    import planarik
    import planarik.dask

    count, chunk = int(args.count), int(args.chunk)
    folder = Path(tempfile.mkdtemp(prefix="planarik-bench-dask-"))
    try:
        rng = np.random.default_rng(2026)
        files = {
            "targets": _write(folder / "targets.npy", rng, count, chunk, 2, -16.0, 16.0),
            "seeds": _write(folder / "seeds.npy", rng, count, chunk, 5, -np.pi, np.pi),
        }
        chunk_mb = chunk * 8 * (2 + 5 + 5) / 2**20 + chunk / 2**20
        print(
            f"{count:.0e} targets, chunks of {chunk:.0e} ({chunk_mb:.0f} MiB in and out with "
            f"per-row seeds), best of {args.rounds}; {planarik.simd_path()} kernel"
        )
        cluster = LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        )
        with cluster, Client(cluster) as client:
            warm = planarik.dask.solve_batch(LENGTHS, Q0, _memmapped(da, files["targets"], chunk))
            dask.compute(warm.status[: 2 * chunk].sum())  # the workers import planarik
            for seeding in ("shared", "per-row"):
                targets_np = np.load(files["targets"])
                seeds_np = Q0 if seeding == "shared" else np.load(files["seeds"])
                eager = _best(
                    args.rounds,
                    lambda t=targets_np, s=seeds_np: planarik.solve_batch(LENGTHS, s, t, threads=2),
                )
                reference = planarik.solve_batch(LENGTHS, seeds_np, targets_np, threads=2)
                want_counts = np.bincount(reference.status, minlength=3)
                want_firsts = reference.link_angles
                del targets_np, seeds_np
                targets = _memmapped(da, files["targets"], chunk)
                seeds = Q0 if seeding == "shared" else _memmapped(da, files["seeds"], chunk)
                result = planarik.dask.solve_batch(LENGTHS, seeds, targets)
                # Per chunk: the status counts and the first row of angles (every chunk's
                # task solves all of its rows; only these few numbers leave the worker).
                counts = da.bincount(result.status, minlength=3)
                blocks = ((1,) * len(targets.chunks[0]), (LENGTHS.size,))
                firsts = result.link_angles.map_blocks(_first_row, chunks=blocks, dtype=float)

                def reduced(counts=counts, firsts=firsts):
                    return dask.compute(counts, firsts)

                lazy, memory, got = _on_cluster(client, args.rounds, reduced)
                starts = np.cumsum((0,) + targets.chunks[0][:-1])
                same = got[1].tobytes() == want_firsts[starts].tobytes()
                if not (np.array_equal(got[0], want_counts) and same):
                    raise SystemExit("dask's result differs from the in-process one")

                def to_zarr(result=result):
                    store = folder / "result.zarr"
                    shutil.rmtree(store, ignore_errors=True)
                    writes = [
                        da.to_zarr(
                            result.link_angles,
                            str(store),
                            "link_angles",
                            compute=False,
                            **uncompressed(),
                        ),
                        da.to_zarr(result.status, str(store), "status", compute=False),
                    ]
                    return dask.compute(*writes)

                stored, stored_memory, _ = _on_cluster(client, args.rounds, to_zarr)
                print(f"\nseeds {seeding}:")
                _line("in-process threads=2", count, eager)
                _line("dask 2 workers, reduced", count, lazy, eager, memory)
                _line("dask 2 workers, to zarr", count, stored, eager, stored_memory)
        return 0
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _first_row(block):
    return block[:1].copy()


def _best(rounds, run):
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        out = run()
        best = min(best, time.perf_counter() - start)
        del out
    return best


def _on_cluster(client, rounds, run):
    """Best time of ``run()`` on the cluster, the largest peak memory growth per worker, and the
    last result."""
    best, growth, result = float("inf"), {}, None
    for _ in range(rounds):
        before = client.run(_reset_peak)
        start = time.perf_counter()
        result = run()
        best = min(best, time.perf_counter() - start)
        peaks = client.run(_peak)
        for worker, peak in peaks.items():
            growth[worker] = max(growth.get(worker, 0), peak - before[worker])
    return best, growth, result


def _line(label, count, seconds, eager=None, memory=None):
    text = f"  {label:26s} {seconds:7.3f} s  {count / seconds:.3e} targets/s"
    if eager is not None:
        text += f"  {eager / seconds:.2f}x in-process"
    if memory:
        text += "  peak per worker +" + ", +".join(
            f"{v / 2**20:.0f} MiB" for _, v in sorted(memory.items())
        )
    print(text)


def _write(path, rng, count, chunk, width, lo, hi):
    out = np.lib.format.open_memmap(path, mode="w+", dtype=np.float64, shape=(count, width))
    for start in range(0, count, chunk):
        stop = min(count, start + chunk)
        out[start:stop] = rng.uniform(lo, hi, (stop - start, width))
    out.flush()
    del out
    return path


def _memmapped(da, path, chunk):
    shape = np.load(path, mmap_mode="r").shape
    rows = [chunk] * (shape[0] // chunk) + ([shape[0] % chunk] if shape[0] % chunk else [])
    return da.map_blocks(
        _read_rows,
        chunks=(tuple(rows), (shape[1],)),
        dtype=np.float64,
        meta=np.empty((0, 0)),
        path=str(path),
    )


def uncompressed() -> dict:
    """zarr's keyword for no compression (random angles do not compress; it would only cost)."""
    import zarr

    major = int(zarr.__version__.split(".")[0])
    return {"compressors": None} if major >= 3 else {"compressor": None}


def _read_rows(path, block_info=None):
    (start, stop), _ = block_info[None]["array-location"]
    return np.array(np.load(path, mmap_mode="r")[start:stop])


def _reset_peak():
    Path("/proc/self/clear_refs").write_text("5")  # Linux: peak RSS := current RSS
    return _status("VmRSS")


def _peak():
    return _status("VmHWM")


def _status(field):
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1]) * 1024
    raise RuntimeError(f"no {field} in /proc/self/status")


def _parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--count", type=float, default=2e7)
    p.add_argument("--chunk", type=float, default=1e6)
    p.add_argument("--rounds", type=int, default=3)
    return p


if __name__ == "__main__":
    sys.exit(main())
