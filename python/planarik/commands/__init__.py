"""Subcommands of the ``planarik`` command line, one module each."""
