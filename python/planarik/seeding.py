"""The seedings :func:`planarik.compare.compare` plans a path with, as small typed values.

A :class:`Seeding` starts each point's solve from ``q0`` (``"initial"``, the paper's proposal) or
from the previous point's pose (``"previous"``, the Sheng et al. 2006 baseline), plain (the
paper's sweep, which ignores any limits) or optimised. Its :attr:`~Seeding.label`
(``"initial"``, ``"previous+joint"``, ...) names its plan and its column in a comparison;
:meth:`Seeding.parse` reads a label back, for the callers that name seedings by strings.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .errors import InvalidInputError
from .objective import Objective

__all__ = ["OPTIMISATIONS", "SEEDINGS", "Seeding", "seeding_label"]

SEEDINGS = ("initial", "previous")
STARTS = (*SEEDINGS, "graph")
"""Every start a seeding may have: :data:`SEEDINGS`, and ``"graph"`` (candidate poses per
point, the least joint motion through certified transitions; docs/obstacles.md), which a
comparison includes by default when it has a scene."""
OPTIMISATIONS = ("link", "joint", "limits", "objective")
"""What may follow ``+`` in a seeding's label: ``"link"`` and ``"joint"`` maximise that
manipulability (``Objective("link")``, ``Objective("joint")``), ``"limits"`` keeps the joint
limits with no objective, ``"objective"`` is the ``objective`` passed to
:func:`~planarik.compare.compare`."""


@dataclass(frozen=True)
class Seeding:
    """One way to seed a plan: where each point's solve starts, and what it optimises.

    Attributes
    ----------
    start : {"initial", "previous"}
        Every point from ``q0`` (the paper's method) or from the previous point's pose (the
        Sheng et al. 2006 baseline).
    optimisation : {"link", "joint", "limits", "objective"} or None
        None: the plain sweep, on the arm without limits. Otherwise planned with the limits
        and the starts of the comparison, maximising the manipulability wrt link or joint
        angles (``"link"``, ``"joint"``), keeping the limits alone (``"limits"``), or for the
        objective given to the comparison (``"objective"``).
    """

    start: str
    optimisation: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.start, str) or self.start not in STARTS:
            raise InvalidInputError(f"seeding: expected one of {STARTS}, got {self.start!r}")
        if self.optimisation is not None and (
            not isinstance(self.optimisation, str) or self.optimisation not in OPTIMISATIONS
        ):
            raise InvalidInputError(
                f"seeding: optimisation: expected one of {OPTIMISATIONS} or None, got "
                f"{self.optimisation!r}"
            )

    @classmethod
    def parse(cls, text: str) -> Seeding:
        """The seeding labelled ``text``: ``"initial"``, ``"previous"``, optionally followed by
        ``+`` and one of :data:`OPTIMISATIONS` (``"initial+link"``, ...)."""
        start, plus, optimisation = text.partition("+")
        if start not in STARTS or (plus and optimisation not in OPTIMISATIONS):
            raise InvalidInputError(
                f"unknown seeding {text!r}; expected one of {STARTS}, optionally "
                f"followed by '+' and one of {OPTIMISATIONS}"
            )
        return cls(start, optimisation or None)

    @classmethod
    def optimised_for(
        cls, start: str, objective: Objective | None = None, limits: bool = False
    ) -> Seeding:
        """``start`` optimised for ``objective``, as ``compare`` names its default seedings:
        ``+link`` or ``+joint`` for a plain manipulability objective, ``+objective`` for any
        other, ``+limits`` for no objective with limits, plain for neither."""
        plain = cls(start)  # a bad start is refused before the objective is read
        if objective is None:
            return cls(plain.start, "limits") if limits else plain
        return cls(plain.start, _objective_tag(objective))

    @property
    def label(self) -> str:
        """``"initial"``, ``"previous+joint"``, ...: the name of its plan in a comparison."""
        return self.start if self.optimisation is None else f"{self.start}+{self.optimisation}"

    @property
    def optimised(self) -> bool:
        """Whether it is planned with the comparison's limits, objective and starts."""
        return self.optimisation is not None

    def resolve_objective(self, given: Objective | None) -> Objective | None:
        """The objective it plans with, ``given`` being the comparison's: None plain or for
        limits alone."""
        if self.optimisation in (None, "limits"):
            return None
        if self.optimisation == "objective":
            return given
        return Objective(self.optimisation)


def seeding_label(seeding: str, objective: Objective | None = None, limits: bool = False) -> str:
    """The name :func:`~planarik.compare.compare` gives ``seeding`` optimised for ``objective``
    (with or without limits): ``"initial+link"``, ``"previous+joint"``, ``"initial+objective"``
    (an objective with other terms), ``"previous+limits"`` (no objective, limits only)."""
    return Seeding.optimised_for(seeding, objective, limits).label


def _objective_tag(objective: Objective) -> str:
    # Field by field: a dataclass == compares the rest arrays, which is ambiguous.
    measure = objective.manipulability
    plain = objective.limit_margin == 0.0 and objective.rest_weight == 0.0
    if measure is not None and plain and objective.rest is None:
        return measure
    return "objective"


def default_seedings(
    objective: Objective | None, limits: Any, scene: Any = None
) -> tuple[Seeding, ...]:
    """Both seedings plain (and ``"graph"`` with a scene), and with an objective or limits
    also both optimised."""
    plain = tuple(Seeding(start) for start in SEEDINGS)
    graph = (Seeding("graph"),) if scene is not None else ()
    if objective is None and limits is None:
        return (*plain, *graph)
    optimised = tuple(Seeding.optimised_for(s.start, objective, True) for s in plain)
    return (*plain, *graph, *optimised)


def check_seedings(
    seedings: Any, objective: Objective | None = None, limits: Any = None
) -> tuple[Seeding, ...]:
    """The seedings of ``compare(seedings=...)``: one or a sequence of labels or
    :class:`Seeding` values, at least one, no repeats, each with the limits or the objective it
    needs."""
    given = (seedings,) if isinstance(seedings, (str, Seeding)) else tuple(seedings)
    if not given:
        raise InvalidInputError("seedings must name at least one seeding")
    checked = tuple(_checked(item, objective, limits) for item in given)
    if len(set(checked)) != len(checked):
        raise InvalidInputError(f"seedings must not repeat a seeding, got {given}")
    return checked


def _checked(item: Any, objective: Objective | None, limits: Any) -> Seeding:
    if isinstance(item, Seeding):
        seeding = item
    elif isinstance(item, str):
        try:
            seeding = Seeding.parse(item)
        except InvalidInputError as exc:
            raise InvalidInputError(f"seedings: {exc}") from None
    else:
        raise InvalidInputError(f"seedings: expected names or Seeding values, got {item!r}")
    if seeding.optimisation == "limits" and limits is None:
        raise InvalidInputError(f"seedings: {seeding.label!r} needs limits (pass limits=)")
    if seeding.optimisation == "objective" and objective is None:
        raise InvalidInputError(f"seedings: {seeding.label!r} needs an objective (pass objective=)")
    return seeding
