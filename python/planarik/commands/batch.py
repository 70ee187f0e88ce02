"""``planarik batch``: solve many targets from files, in chunks, with a progress bar.

Every input is read and checked before any solving, so a bad file costs nothing and leaves
nothing behind; the output is written to a temporary file beside ``--out`` and moved into place
only when complete. The file and argument helpers below the command (``load_array``,
``output_path``, ...) are shared with ``planarik plan``.
"""

from __future__ import annotations

import argparse
import sys
import warnings
import zipfile
from pathlib import Path

import numpy as np

import planarik

from .._files import write_atomically
from ..errors import PlanarikError

DEFAULT_CHUNK = 100_000
# Rows checked for NaN at a time, so a memory-mapped .npy is never read whole.
SCAN_ROWS = 1 << 20


class InputFileError(PlanarikError, ValueError):
    """A command-line input file is missing, unreadable, or holds the wrong data."""


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``batch`` subcommand to ``subparsers``."""
    p = subparsers.add_parser(
        "batch",
        help="solve many targets from .npy/.npz/.csv files",
        description=(
            "Solve B targets with the geometric sweep, one seed for all or one per target, "
            "and write link_angles (B, n), status (B,) (0 solved, 1 clamped, 2 unreachable), "
            "manipulability (B,) and lengths (n,) to an .npz file."
        ),
        epilog="Give negative numbers with '=', e.g. --lengths=1,2 is fine, --q0=-1,2 too.",
    )
    p.add_argument("--lengths", type=float_list, required=True, metavar="L1,L2,...")
    p.add_argument(
        "--seeds",
        required=True,
        metavar="FILE",
        help="seed link angles (radians), shape (n,) or (B, n); .npy, .npz or .csv",
    )
    p.add_argument(
        "--targets", required=True, metavar="FILE", help="targets, shape (B, 2); .npy, .npz or .csv"
    )
    p.add_argument("--out", required=True, metavar="FILE.npz", help="output .npz file")
    p.add_argument("--threads", type=positive_int, default=None, help="default: all cores")
    p.add_argument("--unreachable", choices=("nan", "clamp"), default="nan")
    p.add_argument(
        "--chunk",
        type=positive_int,
        default=DEFAULT_CHUNK,
        help=f"targets per call to the solver (default {DEFAULT_CHUNK})",
    )
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    """Run ``planarik batch``; 0 on success, 2 with a one-line message on bad input."""
    try:
        return _run(args)
    except (PlanarikError, ValueError, OSError) as exc:
        return fail("batch", exc)


def _run(args) -> int:
    arm = planarik.PlanarArm(args.lengths)
    out = output_path(args.out, (".npz",))
    targets = load_array(args.targets, "targets", key="targets")
    seeds = load_array(args.seeds, "seeds", key="seeds")
    _check_targets(targets, args.targets)
    seeds = _check_seeds(seeds, args.seeds, arm.n, targets.shape[0])
    result = _solve_in_chunks(arm, seeds, targets, args)
    write_atomically(out, lambda tmp: np.savez(tmp, **result))
    counts = np.bincount(result["status"], minlength=3)
    print(
        f"solved {counts[0]}, clamped {counts[1]}, unreachable {counts[2]} "
        f"of {targets.shape[0]} targets -> {out}"
    )
    return 0


def _solve_in_chunks(arm, seeds, targets, args):
    from tqdm import tqdm

    b, n = targets.shape[0], arm.n
    link_angles = np.empty((b, n), dtype=np.float64)
    status = np.empty(b, dtype=np.uint8)
    manip = np.full(b, np.nan)
    quiet = not sys.stderr.isatty()
    with tqdm(total=b, unit="target", desc="solving", disable=quiet) as bar:
        for lo in range(0, b, args.chunk):
            hi = min(lo + args.chunk, b)
            s = seeds if seeds.ndim == 1 else seeds[lo:hi]
            res = planarik.solve_batch(
                arm.lengths,
                np.ascontiguousarray(s, dtype=np.float64),
                np.ascontiguousarray(targets[lo:hi], dtype=np.float64),
                unreachable=args.unreachable,
                threads=args.threads,
            )
            link_angles[lo:hi], status[lo:hi] = res.link_angles, res.status
            ok = res.status != planarik.STATUS_UNREACHABLE
            if ok.any():
                q = np.asarray(res.link_angles)[ok]
                manip[lo:hi][ok] = planarik.manipulability(arm.lengths, q, wrt="link")
            bar.update(hi - lo)
    return {
        "link_angles": link_angles,
        "status": status,
        "manipulability": manip,
        "lengths": np.asarray(arm.lengths, dtype=np.float64),
    }


def _check_targets(targets, filename):
    if targets.ndim != 2 or targets.shape[1] != 2:
        raise InputFileError(f"targets file {filename}: expected shape (B, 2), got {targets.shape}")
    if targets.shape[0] == 0:
        raise InputFileError(f"targets file {filename} holds no targets")
    check_finite(targets, f"targets file {filename}")


def _check_seeds(seeds, filename, n, b):
    """Seeds as (n,) for one shared seed or (B, n); a single-row (1, n) file is shared."""
    if seeds.ndim == 2 and seeds.shape[0] == 1:
        seeds = seeds[0]
    if seeds.shape not in ((n,), (b, n)):
        raise InputFileError(
            f"seeds file {filename}: expected shape ({n},) or ({b}, {n}) for {n} links and "
            f"{b} targets, got {seeds.shape}"
        )
    check_finite(seeds.reshape(-1, n), f"seeds file {filename}")
    return seeds


# --- helpers shared with `planarik plan` --------------------------------------------------------


def fail(command, exc) -> int:
    """Print ``planarik <command>: error: <message>`` on stderr; return exit status 2."""
    message = str(exc) or type(exc).__name__
    print(f"planarik {command}: error: {message}", file=sys.stderr)
    return 2


def float_list(text):
    """argparse type: ``"4,3.5,3"`` -> ``[4.0, 3.5, 3.0]``."""
    try:
        return [float(part) for part in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None


def positive_int(text):
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def load_array(filename, name, key=None):
    """Read a numeric array from ``.npy`` (memory-mapped), ``.npz`` or ``.csv``.

    For ``.npz`` the array named ``key`` is used if present, else the first one. A ``.csv`` may
    start with one header line. Raises InputFileError naming ``name`` and the file.
    """
    path = Path(filename)
    what = f"{name} file {filename}"
    if not path.is_file():
        raise InputFileError(
            f"{what} does not exist" if not path.exists() else f"{what} is not a file"
        )
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            arr = np.load(path, mmap_mode="r", allow_pickle=False)
        elif suffix == ".npz":
            arr = _load_npz(path, key, what)
        elif suffix == ".csv":
            arr = _load_csv(path, what)
        else:
            raise InputFileError(f"{what}: expected a .npy, .npz or .csv file")
    except (OSError, EOFError, zipfile.BadZipFile, ValueError) as exc:
        if isinstance(exc, InputFileError):
            raise
        raise InputFileError(f"{what} could not be read: {exc}") from None
    if arr.dtype.kind not in "iuf":
        raise InputFileError(f"{what}: expected numbers, got dtype {arr.dtype}")
    return arr


def _load_npz(path, key, what):
    with np.load(path, allow_pickle=False) as archive:
        if not archive.files:
            raise InputFileError(f"{what} holds no arrays")
        return archive[key if key in archive.files else archive.files[0]]


def _load_csv(path, what):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an empty file is reported below, not as a warning
        try:
            arr = np.loadtxt(path, delimiter=",", ndmin=2, dtype=np.float64)
        except ValueError:
            arr = np.loadtxt(path, delimiter=",", ndmin=2, dtype=np.float64, skiprows=1)
    if arr.size == 0:
        raise InputFileError(f"{what} is empty")
    return arr  # (rows, columns); a one-line seeds file is a (1, n) shared seed


def check_finite(rows, what):
    """Raise InputFileError naming the first row of ``rows`` (R, k) that holds NaN or inf."""
    for lo in range(0, rows.shape[0], SCAN_ROWS):
        bad = ~np.isfinite(rows[lo : lo + SCAN_ROWS]).all(axis=1)
        if bad.any():
            k = lo + int(np.argmax(bad))
            raise InputFileError(
                f"{what}: row {k} (counting from 0) is not finite: {np.asarray(rows[k]).tolist()}"
            )


def output_path(filename, suffixes, option="--out"):
    """``filename`` as a Path, checked to end in one of ``suffixes`` and to be in a folder."""
    out = Path(filename)
    if out.suffix.lower() not in suffixes:
        allowed = (
            ", ".join(suffixes[:-1]) + " or " + suffixes[-1] if len(suffixes) > 1 else suffixes[0]
        )
        raise InputFileError(f"{option} {filename}: expected a file ending in {allowed}")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise InputFileError(f"{option} {filename}: folder {folder} does not exist")
    return out
