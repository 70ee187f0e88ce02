"""Argument and file helpers shared by the ``planarik`` subcommands: parse flags, load
``.npy``/``.npz``/``.csv`` inputs with messages that name the file and the first bad row, and
turn errors into a one-line message with exit status 2."""

from __future__ import annotations

import argparse
import sys
import warnings
import zipfile
from pathlib import Path

import numpy as np

from ..errors import PlanarikError

# Rows checked for NaN at a time, so a memory-mapped .npy is never read whole.
SCAN_ROWS = 1 << 20


class InputFileError(PlanarikError, ValueError):
    """A command-line input file is missing, unreadable, or holds the wrong data."""


def guarded(command, body, args) -> int:
    """``body(args)``, or exit status 2 with a one-line message for bad input (no traceback)."""
    try:
        return body(args)
    except (PlanarikError, ValueError, OSError) as exc:
        return fail(command, exc)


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
