"""Saving a figure: the file appears only once complete."""

from __future__ import annotations

from pathlib import Path

from .._files import write_atomically


def save(fig, path, dpi=100):
    """Save ``fig`` to ``path`` (format from the suffix) at ``dpi``; the file appears complete.

    Returns
    -------
    pathlib.Path
    """
    out = Path(path)
    fmt = out.suffix.lstrip(".").lower() or None
    write_atomically(out, lambda tmp: fig.savefig(tmp, dpi=dpi, format=fmt))
    return out
