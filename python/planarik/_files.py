"""Writing output files all at once: a failure part-way never leaves a partial file behind."""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import Callable


def write_atomically(out: str | os.PathLike, write: Callable[[str], object]) -> Path:
    """Call ``write(tmp)`` on a new temporary path beside ``out`` (same suffix), then move it there.

    The temporary file is created like any new file (mode 0o666 less the umask), so the result
    has the usual permissions. A failure (or Ctrl-C) part-way leaves neither a partial ``out``
    nor the temporary file.
    """
    out = Path(out)
    tmp = out.with_name(f".{out.name}.{secrets.token_hex(6)}{out.suffix}")
    os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
    try:
        write(str(tmp))
        os.replace(tmp, out)
    except BaseException:
        if tmp.exists():
            tmp.unlink()
        raise
    return out
