"""The ``planarik`` command's entry point, outside the ``planarik`` package on purpose.

Importing ``planarik`` takes a noticeable moment (NumPy, the Rust core). A Ctrl-C in that moment
happens before :mod:`planarik.cli` can catch it, and Python would print a traceback. This module
imports nothing heavy, so it can catch that Ctrl-C too and end as the command line always does
after one: ``interrupted`` on stderr, exit status 130.
"""

from __future__ import annotations

import sys

EXIT_INTERRUPTED = 130
"""Exit status after Ctrl-C: 128 + SIGINT, as a shell reports a process that SIGINT ended."""


def main() -> int:
    """Import and run :func:`planarik.cli.main`; Ctrl-C at any moment ends with status 130."""
    try:
        from planarik.cli import main as run

        return run()
    except KeyboardInterrupt:
        return interrupted()


def interrupted() -> int:
    """Say ``interrupted`` on stderr; the exit status to end with."""
    try:
        print("interrupted", file=sys.stderr)
    except (OSError, ValueError):  # stderr closed or gone: the status still says it
        pass
    return EXIT_INTERRUPTED
