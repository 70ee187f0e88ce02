"""Reading back the markdown table ``planarik plan`` prints (a test helper)."""

from __future__ import annotations


def table(out):
    """``(columns, {metric: [cells]})`` of the markdown table in ``out``."""
    lines = [line for line in out.splitlines() if line.startswith("|")]
    columns = [c.strip() for c in lines[0].split("|")[2:-1]]
    rows = {}
    for line in lines[2:]:
        cells = [c.strip() for c in line.split("|")[1:-1]]
        rows[cells[0]] = cells[1:]
    return columns, rows
