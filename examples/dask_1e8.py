"""Solve 1e8 targets on a dask cluster, from a memory-mapped .npy into a zarr store, in bounded
memory (needs ``planarik[dask]``).

    python examples/dask_1e8.py                      # 1e8 targets, 2 local workers
    python examples/dask_1e8.py --count 1e6 --chunk 1e5 --dir out --keep

The targets (uniform in the square [-16, 16]^2 around the paper's arm, from a fixed seed) are
written once to ``targets.npy`` chunk by chunk; each dask task reads its rows from the file
memory-mapped (so neither the client nor a worker ever holds the whole array), solves them
with ``planarik.dask.solve_batch`` (one thread per task) and writes its rows of ``link_angles``
and ``status`` to ``result.zarr`` (the angles uncompressed: random doubles do not compress,
and compressing them costs more than the solve). dask's progress bar shows the tasks; at the
end the script
prints the status counts (read back from the store), the throughput and each worker's peak
memory above what it used before the job.

Disk: 16 bytes per target in, 41 out: about 6 GB for 1e8.

``benches/dask_throughput.py`` imports this file's helpers (the cluster, the memory-mapped
rows, the zarr writes, the peak memory), so the bench measures the pipeline run here.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

LENGTHS = [4.0, 3.5, 3.0, 2.5, 2.0]
Q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    import dask
    import dask.array as da
    from distributed import Client, progress

    import planarik.dask

    count, chunk = int(args.count), int(args.chunk)
    folder = Path(args.dir) if args.dir else Path(tempfile.mkdtemp(prefix="planarik-dask-"))
    folder.mkdir(parents=True, exist_ok=True)
    try:
        source = _targets_file(folder / "targets.npy", count, chunk, args.seed)
        cluster = None if args.scheduler else local_cluster(args.workers)
        with Client(args.scheduler or cluster) as client:
            targets = memmapped_rows(source, chunk)
            result = planarik.dask.solve_batch(LENGTHS, Q0, targets, unreachable="nan")
            store = folder / "result.zarr"
            writes = zarr_writes(result, store)
            before = client.run(reset_peak)
            start = time.perf_counter()
            futures = client.compute(writes)
            progress(futures)
            client.gather(futures)
            seconds = time.perf_counter() - start
            peaks = client.run(peak_memory)
            status = da.from_zarr(str(store), component="status")
            counts = dask.compute(*[(status == code).sum() for code in (0, 1, 2)])
        if cluster is not None:
            cluster.close()
        solved, clamped, unreachable = (int(c) for c in counts)
        print(
            f"\nsolved {solved}, clamped {clamped}, unreachable {unreachable} of {count} targets "
            f"-> {store}"
        )
        print(f"{seconds:.2f} s: {count / seconds:.3e} targets/s on {len(peaks)} workers")
        chunk_mb = chunk * (16 + 8 * len(LENGTHS) + 1) / 2**20
        for worker, peak in sorted(peaks.items()):
            grew = (peak - before[worker]) / 2**20
            print(
                f"  worker {worker}: peak {peak / 2**20:.0f} MiB, {grew:.0f} MiB above its start "
                f"(one chunk in and out: {chunk_mb:.0f} MiB)"
            )
        return 0
    finally:
        if not args.keep:
            shutil.rmtree(folder, ignore_errors=True)


def local_cluster(workers: int):
    """A ``distributed.LocalCluster`` of ``workers`` processes of one thread each, on loopback."""
    from distributed import LocalCluster

    return LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    )


def memmapped_rows(path: Path, chunk: int):
    """A dask array of the rows of a 2-d .npy file, ``chunk`` rows a chunk, each task reading
    its own rows through a memory map (the array itself never travels: only the file name
    does)."""
    import dask.array as da

    shape = np.load(path, mmap_mode="r").shape
    rows = [chunk] * (shape[0] // chunk) + ([shape[0] % chunk] if shape[0] % chunk else [])
    return da.map_blocks(
        _read_rows,
        chunks=(tuple(rows), (shape[1],)),
        dtype=np.float64,
        meta=np.empty((0, 0)),
        path=str(path),
    )


def zarr_writes(result, store: Path) -> list:
    """The lazy writes of ``result``'s ``link_angles`` and ``status`` to a new zarr ``store``,
    to compute together (the angles uncompressed: random angles do not compress, it would only
    cost)."""
    import dask.array as da
    import zarr

    shutil.rmtree(store, ignore_errors=True)
    major = int(zarr.__version__.split(".")[0])
    uncompressed = {"compressors": None} if major >= 3 else {"compressor": None}
    return [
        da.to_zarr(result.link_angles, str(store), "link_angles", compute=False, **uncompressed),
        da.to_zarr(result.status, str(store), "status", compute=False),
    ]


def _read_rows(path, block_info=None):
    (start, stop), _ = block_info[None]["array-location"]
    return np.array(np.load(path, mmap_mode="r")[start:stop])


def _targets_file(path: Path, count: int, chunk: int, seed: int) -> Path:
    """``(count, 2)`` targets in a .npy, written chunk by chunk (reused if already there)."""
    if path.exists():
        existing = np.load(path, mmap_mode="r")
        if existing.shape == (count, 2):
            return path
    rng = np.random.default_rng(seed)
    out = np.lib.format.open_memmap(path, mode="w+", dtype=np.float64, shape=(count, 2))
    for lo in range(0, count, chunk):
        hi = min(count, lo + chunk)
        out[lo:hi] = rng.uniform(-16.0, 16.0, (hi - lo, 2))
    out.flush()
    del out
    return path


def reset_peak() -> int:
    """Reset this process's peak resident memory (Linux); its current resident memory."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:  # pragma: no cover - not Linux
        pass
    return _status("VmRSS")


def peak_memory() -> int:
    return _status("VmHWM")


def _status(field: str) -> int:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover - not Linux
        pass
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--count", type=float, default=1e8, help="targets (default 1e8)")
    p.add_argument("--chunk", type=float, default=1e6, help="targets per task (default 1e6)")
    p.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="use this cluster instead")
    p.add_argument(
        "--dir", help="folder for targets.npy and result.zarr (default: a temporary one)"
    )
    p.add_argument("--keep", action="store_true", help="keep the folder afterwards")
    p.add_argument("--seed", type=int, default=0)
    return p


if __name__ == "__main__":
    sys.exit(main())
