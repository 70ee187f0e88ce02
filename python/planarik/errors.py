"""planarik's exceptions.

Every exception planarik raises on purpose derives from :class:`PlanarikError` and from the
builtin a caller would expect, so ``except ValueError`` keeps working.
"""

from __future__ import annotations

__all__ = [
    "InvalidDTypeError",
    "JointLimitError",
    "InvalidInputError",
    "PlanarikError",
    "ShapeError",
    "UnreachableTargetError",
]


class PlanarikError(Exception):
    """Base class of planarik's exceptions."""


class InvalidInputError(PlanarikError, ValueError):
    """An argument has a bad value: NaN or inf, a link length <= 0, an unknown option."""


class ShapeError(InvalidInputError):
    """An array has the wrong number of dimensions or the wrong size along one of them."""


class InvalidDTypeError(InvalidInputError, TypeError):
    """An argument is not a real numeric array (strings, objects, complex or bool)."""


class UnreachableTargetError(PlanarikError, ValueError):
    """A target lies outside the workspace annulus ``inner <= |t| <= outer``.

    Attributes
    ----------
    index : str or None
        The target's index in its array, e.g. ``"[3]"`` or ``"[0, 7]"``; None for the single
        target of ``PlanarArm.solve``.
    distance : float or None
        ``|t|``, the target's distance from the base.
    inner, outer : float or None
        The workspace annulus.
    """

    def __init__(
        self,
        message: str,
        index: str | None = None,
        distance: float | None = None,
        inner: float | None = None,
        outer: float | None = None,
    ) -> None:
        super().__init__(message)
        self.index = index
        self.distance = distance
        self.inner = inner
        self.outer = outer


class JointLimitError(PlanarikError, ValueError):
    """A target is in reach, but no pose within the joint limits was found.

    Attributes
    ----------
    joint : int
        The joint (0-based) the least-violating pose found breaks the most.
    violation : float
        By how much, radians.
    """

    def __init__(self, message: str, joint: int, violation: float) -> None:
        super().__init__(message)
        self.joint = joint
        self.violation = violation
