"""Writing output files all at once: a failure part-way never leaves a partial file behind.

Two ways in: :func:`open_atomically` hands the writer an open binary file (the writer cannot
choose another name, so what lands is exactly the named file), and :func:`write_atomically`
hands it a temporary path, for writers that only take a file name (matplotlib's animations).
Either way the data goes to a new hidden file beside the target, which is flushed to disk and
renamed over the target only when complete; a failure or Ctrl-C part-way removes it.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO, Callable


def _temporary_name(out: Path) -> Path:
    # Hidden, unique, and ending in the target's suffix in lower case, so a writer that picks
    # its format from the name (or appends a suffix it does not see, as np.savez does to a name
    # ending in ".NPZ") still writes this very file. Not named after the target: a long name
    # would make too long a name.
    return out.with_name(f".planarik.{secrets.token_hex(6)}.tmp{out.suffix.lower()}")


def _create(path: Path) -> int:
    """A new file (mode 0o666 less the umask, like any new file); its descriptor."""
    flags = os.O_CREAT | os.O_EXCL | os.O_WRONLY | getattr(os, "O_BINARY", 0)
    try:
        return os.open(path, flags, 0o666)
    except FileExistsError:
        raise
    except BaseException:  # an interrupt just after the file was made: do not leave it
        _remove(path)
        raise


def _remove(path: Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        path.unlink()


@contextlib.contextmanager
def open_atomically(out: str | os.PathLike) -> Iterator[BinaryIO]:
    """Yield a new binary file; on a clean exit it is synced and renamed to ``out``.

    On an exception (or Ctrl-C) inside the block the file is removed and ``out`` is left as it
    was. The result has the usual permissions of a new file.
    """
    out = Path(out)
    tmp = _temporary_name(out)
    fd = _create(tmp)
    try:
        with os.fdopen(fd, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, out)
    except BaseException:
        _remove(tmp)
        raise


def write_atomically(out: str | os.PathLike, write: Callable[[str], object]) -> Path:
    """Call ``write(tmp)`` on a new temporary path beside ``out``, then move it there.

    ``tmp`` ends in ``out``'s suffix in lower case. Prefer :func:`open_atomically` for writers
    that take a file object: a writer given a name may write somewhere else (``np.savez``
    appends ``.npz`` to a name that does not end in it). A failure (or Ctrl-C) part-way leaves
    neither a partial ``out`` nor the temporary file; a writer that leaves the temporary file
    empty is an error, not an empty ``out``.
    """
    out = Path(out)
    tmp = _temporary_name(out)
    os.close(_create(tmp))
    try:
        write(str(tmp))
        if tmp.stat().st_size == 0:
            raise OSError(f"writing {out} produced no data")
        os.replace(tmp, out)
    except BaseException:
        _remove(tmp)
        raise
    return out


def check_writable(out: str | os.PathLike, option: str = "--out") -> Path:
    """Fail unless a file can be written at ``out``: checked before any work, nothing left.

    Refuses an existing directory, a missing or non-folder parent, an existing file that is
    not writable, and a folder where a new file cannot be made (tried with a hidden probe file
    that is removed at once). Raises OSError with a one-line message naming ``option``.
    """
    out = Path(out)
    folder = out.parent
    if out.is_dir():
        raise IsADirectoryError(f"{option} {out}: is a directory")
    if not folder.exists():
        raise FileNotFoundError(f"{option} {out}: folder {folder} does not exist")
    if not folder.is_dir():
        raise NotADirectoryError(f"{option} {out}: {folder} is not a folder")
    if out.exists() and not os.access(out, os.W_OK):
        raise PermissionError(f"{option} {out}: the existing file is read-only")
    _probe(folder, f"{option} {out}")
    return out


def check_folder(out: str | os.PathLike, option: str = "--out") -> Path:
    """Fail unless files can be written in folder ``out`` (made later if it is missing):
    checked before any work, nothing left.

    Refuses a path that is, or runs through, something other than a folder, and a place where
    no file (or missing folder) can be made, tried with a hidden probe file in ``out`` or in
    its nearest existing parent. Raises OSError with a one-line message naming ``option``.
    """
    out = Path(out)
    existing = next(folder for folder in (out, *out.parents) if folder.exists())
    if not existing.is_dir():
        raise NotADirectoryError(f"{option} {out}: {existing} is not a folder")
    _probe(existing, f"{option} {out}")
    return out


def _probe(folder: Path, what: str) -> None:
    """Fail unless a new file can be made in ``folder``: a hidden probe file, removed at once.

    The probe is not named after the output: "." and "/" have no name, and a long one would
    make too long a name.
    """
    probe = folder / f".planarik.{secrets.token_hex(6)}.probe"
    try:
        os.close(_create(probe))
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise PermissionError(f"{what}: cannot write in folder {folder} ({reason})") from None
    finally:
        _remove(probe)
