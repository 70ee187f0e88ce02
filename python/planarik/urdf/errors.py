"""The refusal of a URDF, and how close to parallel and to zero length it tolerates."""

from __future__ import annotations

from ..errors import PlanarikError

TOLERANCE = 1e-9
"""How far from parallel (radians) two joint axes may be, and how short (relative to the reach) a
link may be, before the chain is refused."""


class URDFError(PlanarikError, ValueError):
    """A URDF that planarik cannot read as a planar arm.

    Attributes
    ----------
    joint : str or None
        The joint (or link) at fault, when there is one.
    """

    def __init__(self, message: str, joint: str | None = None) -> None:
        super().__init__(message)
        self.joint = joint


LISTED = 5
"""How many names a refusal lists before it only counts the rest."""


def listed(names: list[str]) -> str:
    """The first :data:`LISTED` names quoted, then how many more: a file with 200,000 loose links
    gets a message of one line, not of 200,000 names."""
    shown = ", ".join(f"'{name}'" for name in names[:LISTED]) or "none"
    rest = len(names) - LISTED
    return f"{shown} and {rest:,} more" if rest > 0 else shown
