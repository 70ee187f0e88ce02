"""What a pose is chosen for among the infinitely many exact poses of a target.

An :class:`Objective` is a frozen, validated value. Passed to :func:`planarik.solve_batch`,
:func:`planarik.plan_batch` or :meth:`planarik.PlanarArm.solve` (with or without joint limits),
it makes the core return, among the exact solutions of each target, a local optimum of

    log m(q) + limit_margin * margin(q) - rest_weight * |theta(q) - theta(rest)|^2

where ``m`` is the manipulability in the chosen parametrisation (left out when ``manipulability``
is None), ``margin`` is ``-sum(((theta_k - centre_k) / half_span_k) ** 2)`` over the joints with
two finite limits (0 at every centre, -1 at a bound), and joint-angle differences are wrapped.
See docs/redundancy.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._convert import as_float_array
from .errors import InvalidInputError

__all__ = ["Objective"]

_MEASURES = ("link", "joint", None)


@dataclass(frozen=True)
class Objective:
    """What to maximise over the exact poses of a target.

    Parameters
    ----------
    manipulability : {"link", "joint", None}
        Maximise the log of the manipulability with respect to the link angles (the paper's
        measure) or the joint angles; None leaves manipulability out.
    limit_margin : float
        Weight (>= 0) of the smooth distance-to-limits term (needs joint limits to matter).
    rest : (n,) float64 or None
        A rest pose, link angles, radians (kept as a tuple of floats).
    rest_weight : float
        Weight (>= 0) of the squared joint-angle distance to ``rest``.
    """

    manipulability: str | None = "link"
    limit_margin: float = 0.0
    rest: Any = None
    rest_weight: float = 0.0

    def __post_init__(self) -> None:
        if self.manipulability not in _MEASURES:
            raise InvalidInputError(
                "objective.manipulability: expected 'link', 'joint' or None, "
                f"got {self.manipulability!r}"
            )
        for field in ("limit_margin", "rest_weight"):
            value = getattr(self, field)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)):
                raise InvalidInputError(f"objective.{field}: expected a number, got {value!r}")
            if not (math.isfinite(value) and value >= 0):
                raise InvalidInputError(
                    f"objective.{field}: must be a finite number >= 0, got {value!r}"
                )
            object.__setattr__(self, field, float(value))
        if self.rest is not None:
            rest = np.array(as_float_array("objective.rest", self.rest), dtype=np.float64)
            if rest.ndim != 1:
                raise InvalidInputError(f"objective.rest: expected shape (n,), got {rest.shape}")
            bad = np.flatnonzero(~np.isfinite(rest))
            if bad.size:
                k = bad[0]
                raise InvalidInputError(
                    f"objective.rest: entry [{k}] is {rest[k]}; every entry must be finite"
                )
            # A tuple, so that objectives compare and hash like the values they are.
            object.__setattr__(self, "rest", tuple(float(v) for v in rest))

    def _core_args(self) -> tuple:
        """The tuple the core takes."""
        rest = None if self.rest is None else np.array(self.rest, dtype=np.float64)
        return (self.manipulability, self.limit_margin, rest, self.rest_weight)


def core_objective(objective: Objective | None) -> tuple | None:
    """``objective`` as the core takes it, or an error if it is not an :class:`Objective`."""
    if objective is None:
        return None
    if not isinstance(objective, Objective):
        raise InvalidInputError(
            f"objective: expected a planarik.Objective or None, got {type(objective).__name__}"
        )
    return objective._core_args()


def check_starts(starts: Any) -> int:
    """``starts`` as an integer in 1..1024, or an error naming it."""
    if isinstance(starts, bool) or not isinstance(starts, (int, np.integer)):
        raise InvalidInputError(f"starts: expected an integer in 1..1024, got {starts!r}")
    if not 1 <= int(starts) <= 1024:
        raise InvalidInputError(f"starts: expected an integer in 1..1024, got {starts!r}")
    return int(starts)
