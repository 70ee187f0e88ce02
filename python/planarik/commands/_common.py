"""Argument and file helpers shared by the ``planarik`` subcommands: add a subcommand, parse
flags, load ``.npy``/``.npz``/``.csv`` inputs with messages that name the file and the first bad
row, and turn errors into a one-line message with exit status 2."""

from __future__ import annotations

import argparse
import functools
import itertools
import re
import sys
from pathlib import Path

import numpy as np

from planarik_cli import interrupted_by

from .._files import check_writable
from ..errors import PlanarikError

# Rows checked for NaN at a time, so a memory-mapped .npy is never read whole.
SCAN_ROWS = 1 << 20


class InputFileError(PlanarikError, ValueError):
    """A command-line input file is missing, unreadable, or holds the wrong data."""


def add_command(subparsers, command, body, **options) -> argparse.ArgumentParser:
    """Add ``planarik <command>`` to ``subparsers`` (``options`` go to ``add_parser``) and
    return its parser; the arguments it parses run ``body(args)`` through :func:`guarded`."""
    parser = subparsers.add_parser(command, **options)
    parser.set_defaults(func=functools.partial(guarded, command, body))
    return parser


def guarded(command, body, args) -> int:
    """``body(args)``, or exit status 2 with a one-line message for bad input (no traceback)."""
    try:
        return body(args)
    except (PlanarikError, ValueError, OSError) as exc:
        if interrupted_by(exc):  # raised because of a Ctrl-C: not bad input
            raise
        return fail(command, exc)


def fail(command, exc) -> int:
    """Print ``planarik <command>: error: <message>`` on stderr; return exit status 2."""
    message = str(exc) or type(exc).__name__
    print(f"planarik {command}: error: {message}", file=sys.stderr)
    return 2


def note(message):
    """A status line, on stderr: stdout holds a command's result alone (``plan``'s table)."""
    print(message, file=sys.stderr)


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

    For ``.npz`` the array named ``key`` is used, or the only one; an archive of several arrays
    without ``key`` is an error naming the arrays it has. A ``.csv`` may start with one header
    line that is not numeric (``x,y``); every other line is a row of numbers or an error naming
    the line (see :func:`_load_csv`). Raises InputFileError naming ``name`` and the file.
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
            if not isinstance(arr, np.ndarray):
                arr.close()
                raise InputFileError(f"{what} is not an .npy file (an .npz archive?)")
        elif suffix == ".npz":
            arr = _load_npz(path, key, what)
        elif suffix == ".csv":
            arr = _load_csv(path, what)
        else:
            raise InputFileError(f"{what}: expected a .npy, .npz or .csv file")
    except InputFileError:
        raise
    except Exception as exc:  # a damaged file fails in many ways: zlib.error, MemoryError,
        # tokenize.TokenError (a .npy header), NotImplementedError (a zip compression method)
        raise InputFileError(f"{what} could not be read: {_reason(exc)}") from None
    if arr.dtype.kind not in "iuf":
        raise InputFileError(f"{what}: expected numbers, got dtype {arr.dtype}")
    return arr


def _reason(exc):
    text = " ".join(str(exc).split())  # one line
    return text if text else type(exc).__name__


def _load_npz(path, key, what):
    # Through a file we open and close: np.load leaks its own handle on some damaged archives.
    with open(path, "rb") as handle:
        archive = np.load(handle, allow_pickle=False)
        if not isinstance(archive, np.lib.npyio.NpzFile):
            raise InputFileError(f"{what} is not an .npz archive (a .npy file?)")
        with archive:
            return _named_or_only(archive, key, what)


def _named_or_only(archive, key, what):
    """The array named ``key``, or the archive's only array; any other archive is refused
    (taking its first array would solve data the user never meant)."""
    names = archive.files
    if not names:
        raise InputFileError(f"{what} holds no arrays")
    if key in names or len(names) == 1:
        return archive[key if key in names else names[0]]
    held = ", ".join(repr(name) for name in names)
    missing = "which array?" if key is None else f"no array {key!r};"
    raise InputFileError(f"{what}: {missing} it has {held}")


def _load_csv(path, what):
    """(rows, columns) float64 from a comma-separated file; every row given is a row or an error.

    Blank lines and ``#`` comments are skipped. The first other line is a header only if each
    field of it is a name, not a number (``x,y``; see :func:`_is_header`); any other line that
    is not a row of numbers as wide as the first (``1,2x``, ``0x10,2``, ``3,``) is an error
    naming the line.
    """
    header, first = _csv_start(path, what)
    if first is None:
        if header is None:
            raise InputFileError(f"{what} is empty")
        raise InputFileError(
            f"{what} has a header (line {header[0]}: {_shorten(header[1])}) but no rows of numbers"
        )
    skip = 0 if header is None else header[0]
    try:  # the fast path: numpy's parser, which skips only blank lines and comments
        arr = np.loadtxt(
            path,
            delimiter=",",
            comments="#",
            skiprows=skip,
            ndmin=2,
            dtype=np.float64,
            encoding="utf-8-sig",
        )
    except ValueError:
        arr = _parse_csv_strictly(path, what, skip)  # names the bad line, or parses it all
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        lineno, text = next(_nth(_csv_lines(path, what, skip), k))
        raise InputFileError(f"{what}: line {lineno} is not finite: {_shorten(text)}")
    return arr  # (rows, columns); a one-line seeds file is a (1, n) shared seed


# A decimal number as numpy's parser reads it (no hex, no "_" digit separators), or nan / inf.
_NUMBER = re.compile(
    r"\s*[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)\s*", re.IGNORECASE
)


def _csv_lines(path, what, skip=0):
    """(line number, text without comment) of the non-blank lines after the first ``skip``."""
    try:
        with open(path, encoding="utf-8-sig", newline=None) as handle:
            for lineno, line in enumerate(handle, start=1):
                text = line.split("#", 1)[0].strip()
                if lineno > skip and text:
                    yield lineno, text
    except UnicodeDecodeError as exc:
        raise InputFileError(
            f"{what} could not be read: not UTF-8 text (byte {exc.start})"
        ) from None


def _csv_start(path, what):
    """The header line (number, text) or None, and the first row of numbers or None."""
    lines = _csv_lines(path, what)
    first = next(lines, None)
    if first is None or not _is_header(first[1]):
        return None, first
    return first, next(lines, None)


def _is_header(text):
    """A header names its columns: each field starts with a letter (``x``, ``q1``, ``"x [m]"``)
    and is not a number (``nan``, ``inf``); ``1,2x`` and ``0x10,2`` are bad rows, not headers."""
    fields = [field.strip().strip("\"'").strip() for field in text.split(",")]
    return all(
        field and (field[0].isalpha() or field[0] == "_") and not _NUMBER.fullmatch(field)
        for field in fields
    )


def _parse_csv_strictly(path, what, skip):
    rows, width, first = [], None, None
    for lineno, text in _csv_lines(path, what, skip):
        fields = text.split(",")
        if not all(_NUMBER.fullmatch(field) for field in fields):
            raise InputFileError(
                f"{what} could not be read: line {lineno} is not a row of numbers: {_shorten(text)}"
            )
        if width is None:
            width, first = len(fields), lineno
        elif len(fields) != width:
            raise InputFileError(
                f"{what} could not be read: line {lineno} has {len(fields)} numbers, line "
                f"{first} has {width}: {_shorten(text)}"
            )
        rows.append([float(field) for field in fields])
    return np.array(rows, dtype=np.float64, ndmin=2)


def _nth(iterable, k):
    return itertools.islice(iterable, k, None)


def _shorten(text, limit=80):
    return repr(text if len(text) <= limit else text[: limit - 3] + "...")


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
    """``filename`` as a Path, checked to end in one of ``suffixes`` (in any case) and to be a
    place a file can be written (see :func:`planarik._files.check_writable`)."""
    out = Path(filename)
    if out.suffix.lower() not in suffixes:
        allowed = (
            ", ".join(suffixes[:-1]) + " or " + suffixes[-1] if len(suffixes) > 1 else suffixes[0]
        )
        raise InputFileError(f"{option} {filename}: expected a file ending in {allowed}")
    try:
        check_writable(out, option)
    except OSError as exc:
        raise InputFileError(str(exc)) from None
    return out
