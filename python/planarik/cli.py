"""The ``planarik`` command line: one subcommand per module in :mod:`planarik.commands`.

Ctrl-C in any command prints one line, ``interrupted``, on stderr and exits with status 130 (no
traceback; :mod:`planarik_cli`, the ``planarik`` script's entry point, catches one while this
package is still being imported); outputs are written atomically, so no partial or temporary
file is left. A second Ctrl-C while the first is being handled is ignored, so the clean-up
cannot be cut short.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Sequence

from planarik_cli import EXIT_INTERRUPTED as EXIT_INTERRUPTED  # re-exported: part of the API
from planarik_cli import interrupted

from ._core import __version__
from .commands import batch, paper, plan

COMMANDS = (paper, plan, batch)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="planarik",
        description="Exact geometric inverse kinematics and motion planning for planar arms.",
    )
    parser.add_argument("--version", action="version", version=f"planarik {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); returns the exit code.

    0 on success, 2 with a one-line message on bad input, 130 after Ctrl-C.
    """
    previous = None
    try:
        previous = _catch_sigint_once()
        args = build_parser().parse_args(argv)
        return int(args.func(args))
    except KeyboardInterrupt:
        return interrupted()
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)


def _catch_sigint_once():
    """Make the first SIGINT raise KeyboardInterrupt and ignore any further one (so the
    clean-up it starts runs to the end); returns the handler to restore, or None if untouched.

    Only in the main thread, and only over Python's default handler (a caller's own handler,
    or SIGINT ignored by the parent, is left alone).
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    previous = signal.getsignal(signal.SIGINT)
    if previous is not signal.default_int_handler:
        return None
    signal.signal(signal.SIGINT, _interrupt)
    return previous


def _interrupt(signum, frame):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


if __name__ == "__main__":
    sys.exit(main())
