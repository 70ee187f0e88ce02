"""planarik's exceptions.

Every exception planarik raises on purpose derives from :class:`PlanarikError` and from the
builtin a caller would expect, so ``except ValueError`` keeps working. The core writes the
message and hands over what it is about as data: the argument (``err.arg``), the first bad
entry's index as a tuple (``err.index``) and the bad value (``err.value``), so a caller can
re-index or reformat without reading the text.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "CollisionError",
    "InvalidDTypeError",
    "JointLimitError",
    "InvalidInputError",
    "PlanarikError",
    "ShapeError",
    "UnreachableTargetError",
]


class PlanarikError(Exception):
    """Base class of planarik's exceptions.

    Attributes
    ----------
    arg : str or None
        The argument the error is about, e.g. ``"targets"`` or ``"objective.rest"``.
    index : tuple of int or None
        The first bad entry's index in that argument, e.g. ``(723, 0)``; None if no entry.
    value : object or None
        The bad value: the entry, the option or count given, or the shape that came.
    """

    _FACTS: tuple[str, ...] = ()
    """The names of a subclass's own attributes, given after ``detail``, in order."""

    def __init__(
        self,
        message: str,
        arg: str | None = None,
        index: Any = None,
        value: Any = None,
        detail: Any = None,
        *facts: Any,
    ) -> None:
        super().__init__(message)
        self.arg = arg
        self.index = None if index is None else tuple(int(i) for i in index)
        self.value = value
        self._detail = detail  # the core's error, for shifted(); not pickled
        for name, fact in zip(self._FACTS, facts):
            setattr(self, name, fact)

    def shifted(self, arg: str, starts: Any) -> PlanarikError:
        """This error with the index of ``arg`` counted from ``starts`` (one start per leading
        axis): the entry's place in the whole array when a slice of it was passed. Errors about
        another argument, or not from the core, come back unchanged."""
        if self._detail is None:
            return self
        return self._detail.shifted(arg, [int(s) for s in starts])

    def __reduce__(self) -> tuple:
        state = {k: v for k, v in self.__dict__.items() if k != "_detail"}
        return (type(self), (str(self),), state)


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
    index : tuple of int or None
        The target's index in its array, e.g. ``(3,)`` or ``(0, 7)``; None for the single
        target of ``PlanarArm.solve``.
    value : (float, float) or None
        The target.
    distance : float or None
        ``|t|``, the target's distance from the base.
    inner, outer : float or None
        The workspace annulus.
    """

    _FACTS = ("distance", "inner", "outer")
    distance: float | None = None
    inner: float | None = None
    outer: float | None = None


class JointLimitError(PlanarikError, ValueError):
    """A target is in reach, but no pose within the joint limits was found.

    Attributes
    ----------
    joint : int
        The joint the least-violating pose found breaks the most, numbered from 1 as the docs,
        plots and CLI number joints (``index`` is its 0-based index into ``theta``).
    value : float
        That joint's angle, wrapped to (-pi, pi].
    violation : float
        By how much it is outside its limits, radians.
    """

    _FACTS = ("joint", "violation")
    joint: int = 0
    violation: float = 0.0


class CollisionError(PlanarikError, ValueError):
    """A target is in reach (and within the joint limits, if any), but no pose clear of the
    scene was found.

    Attributes
    ----------
    value : float
        The least-penetrating pose's signed distance to what it comes nearest (the radii
        subtracted; below the scene's clearance, negative where they overlap).
    kind : str
        ``"obstacle"`` or ``"link"``: what that is.
    link : int
        The link that comes nearest (0-based, as :class:`planarik.Clearance` numbers links; the
        lower of a pair).
    other : int
        The obstacle's number (circles first, then polygons) or the other link.
    """

    _FACTS = ("kind", "link", "other")
    kind: str = "obstacle"
    link: int = 0
    other: int = 0
