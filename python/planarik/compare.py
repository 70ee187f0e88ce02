"""Compare path-seeding strategies on the same arm and path.

``compare`` plans one path with every requested seeding (``"initial"``, the paper's proposal, and
``"previous"``, the Sheng et al. 2006 baseline, plain or optimised: ``"initial+link"``,
``"previous+joint"``, ...) and summarises each plan: manipulability in both parametrisations, how
far and how smoothly the joints move, how well the end effector tracks the path, the joint
limits (when there are any), and, for a closed path, how far the joints drift after going round
several times.

Joint-space metrics use joint angles ``theta`` (``theta_1 = q_1``, ``theta_k = q_k - q_{k-1}``),
the angles a motor sees, with differences wrapped to ``(-pi, pi]`` so that a step across the
``atan2`` branch cut counts as the small step it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

import planarik

from ._convert import positive_int
from ._core import LIMIT_TOLERANCE
from .arm import limit_violations
from .errors import InvalidInputError

__all__ = [
    "Comparison",
    "SeedingSummary",
    "Summary",
    "compare",
    "is_closed",
    "limit_violation",
    "repeat_loop",
    "seeding_label",
    "wrap_angle",
]

SEEDINGS = ("initial", "previous")
OPTIMISATIONS = ("link", "joint", "limits", "objective")
"""What may follow ``+`` in a seeding name: ``"link"`` and ``"joint"`` maximise that
manipulability (``Objective("link")``, ``Objective("joint")``), ``"limits"`` keeps the joint
limits with no objective, ``"objective"`` is the ``objective`` passed to :func:`compare`."""
# A path is closed when its ends agree to this fraction of the arm's outer reach.
CLOSED_RTOL = 1e-12
LIMIT_ATOL = LIMIT_TOLERANCE
"""A pose breaks a joint limit when a joint angle is beyond it by more than this (radians): the
core's :data:`planarik.LIMIT_TOLERANCE`, the one tolerance of the status and the optimiser."""


@dataclass(frozen=True)
class SeedingSummary:
    """Summary of one plan. Angles in radians, lengths in the arm's length units.

    Statistics of the manipulability and the joint motion are over the points that have a
    configuration (every status but unreachable); the end-effector error is over the points
    whose pose is on the path (solved, or status 3: outside the limits), since a clamped point
    is off the path on purpose. A statistic over no points is NaN.

    Attributes
    ----------
    seeding : str
        The seeding's name: ``"initial"``, ``"previous"``, or one of them optimised
        (``"initial+link"``, ...).
    points, solved, clamped, unreachable : int
        Number of path points, and how many of them have each status.
    manipulability_link_mean, manipulability_link_min, manipulability_link_end : float
        Yoshikawa's measure with respect to link angles (the paper's); ``_end`` is at the last
        path point (NaN if that point is unreachable).
    manipulability_joint_mean, manipulability_joint_min, manipulability_joint_end : float
        The same with respect to joint angles.
    max_joint_step : float
        Largest ``|delta theta_k|`` between consecutive configurations, over points and joints.
    joint_path_length : float
        Sum over consecutive configurations of ``||delta theta||_2``.
    max_end_effector_error : float
        Largest distance between the end effector (recomputed by forward kinematics) and its
        path point.
    drift : float or None
        For a closed path, ``max_k |theta_k(end of the last loop) - theta_k(start)|`` after
        going round ``Comparison.loops`` times; None for an open path.
    drift_per_loop : tuple of float
        The same after each loop (empty for an open path).
    outside_limits : int
        Points with status 3: in reach, but no pose within the limits found (0 without limits).
    limits_broken : int or None
        Points whose pose breaks a joint limit (checked as the core does, by more than
        :data:`LIMIT_ATOL`), whatever their status; None when the comparison has no limits.
        The plain seedings ignore the limits, so this is how often they would break them.
    max_limit_violation : float or None
        The largest amount a pose is beyond a limit, radians (0 if none is); None without
        limits.
    first_step : float
        Largest ``|delta theta_k|`` from ``q0`` to the first point's configuration: 0 for a
        plain plan of a path that starts at ``q0``'s end effector, the self-motion an optimised
        plan makes before it starts (NaN if the first point is unreachable).
    """

    seeding: str
    points: int
    solved: int
    clamped: int
    unreachable: int
    manipulability_link_mean: float
    manipulability_link_min: float
    manipulability_link_end: float
    manipulability_joint_mean: float
    manipulability_joint_min: float
    manipulability_joint_end: float
    max_joint_step: float
    joint_path_length: float
    max_end_effector_error: float
    drift: float | None
    drift_per_loop: tuple[float, ...]
    outside_limits: int = 0
    limits_broken: int | None = None
    max_limit_violation: float | None = None
    first_step: float = math.nan

    @property
    def counts(self) -> str:
        """``"solved / clamped / unreachable"``, as in the markdown table."""
        return f"{self.solved} / {self.clamped} / {self.unreachable}"


class Summary(dict):
    """Seeding to its :class:`SeedingSummary`, in the order the seedings were given, with
    :meth:`to_markdown` to print them side by side."""

    def __init__(
        self, rows: dict, *, loops: int, closed: bool, limits: bool = False, optimised=False
    ) -> None:
        super().__init__(rows)
        self.loops = loops
        self.closed = closed
        self.limits = limits
        self.optimised = optimised

    def to_markdown(self, digits: int = 4) -> str:
        """A markdown table, one row per metric and one column per seeding."""
        cols = list(self.values())
        lines = [
            "| metric | " + " | ".join(s.seeding for s in cols) + " |",
            "|---|" + "---:|" * len(cols),
        ]
        rows = _markdown_rows(self.loops, self.closed, self.limits, self.optimised)
        for label, name in rows:
            cells = [_format_cell(getattr(s, name), digits) for s in cols]
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
        return "\n".join(lines)


@dataclass(frozen=True)
class Comparison:
    """Plans of one path with several seedings, and their summaries.

    Attributes
    ----------
    lengths : (n,) float64
    q0 : (n,) float64
        Initial configuration (link angles).
    path : (M, 2) float64
    closed : bool
        Whether the path's first and last point agree (to ``1e-12`` of the outer reach).
    loops : int
        Loops used for the drift of a closed path.
    plans : dict of str to Plan
        Seeding to its plan of ``path``.
    summary : Summary
        Seeding to its summary, in the order the seedings were given; ``summary.to_markdown()``
        is the table.
    loop_plans : dict of str to Plan
        For a closed path, seeding to its plan of the path repeated ``loops`` times
        (``1 + loops * (M - 1)`` points; loop ``k`` ends at point ``k * (M - 1)``); empty for an
        open path.
    limits : (n, 2) float64 or None
        The joint limits the optimised seedings kept (and the summaries check), or None.
    objectives : dict of str to Objective or None
        Seeding to the objective it was planned with (None: plain, or limits only).
    starts : int
        Starting poses per point of the optimised seedings.
    """

    lengths: np.ndarray
    q0: np.ndarray
    path: np.ndarray
    closed: bool
    loops: int
    plans: dict
    summary: Summary
    loop_plans: dict
    limits: np.ndarray | None = None
    objectives: dict = field(default_factory=dict)
    starts: int = 1

    def to_markdown(self, digits: int = 4) -> str:
        """The summary's markdown table (see :meth:`Summary.to_markdown`)."""
        return self.summary.to_markdown(digits)


def compare(
    arm,
    q0,
    path,
    seedings=None,
    loops=5,
    *,
    unreachable="nan",
    objective=None,
    limits=None,
    starts=1,
) -> Comparison:
    """Plan ``path`` from ``q0`` with each seeding and summarise the plans.

    Parameters
    ----------
    arm : PlanarArm or (n,) float
        The arm, or its link lengths.
    q0 : (n,) float
        Initial configuration, link angles in radians.
    path : (M, 2) float
        End-effector points, e.g. from ``planarik.paths``.
    seedings : sequence of str, optional
        Seedings to compare, no repeats. ``"initial"`` and ``"previous"`` are the plain sweep
        (the paper's method and the Sheng et al. baseline; they ignore any limits).
        ``"initial+X"`` and ``"previous+X"`` are the same seedings optimised
        (:class:`planarik.Objective`, with ``limits`` and ``starts``): ``X`` is ``"link"`` or
        ``"joint"`` (maximise that manipulability), ``"limits"`` (keep the limits, no
        objective; needs limits) or ``"objective"`` (the ``objective`` given). By default
        ``("initial", "previous")``, and with an objective or limits also both seedings
        optimised, named ``+link`` or ``+joint`` for a plain manipulability objective,
        ``+objective`` for any other, ``+limits`` for limits alone.
    loops : int, default 5
        For a closed path, how many times to go round when measuring drift.
    unreachable : {"nan", "clamp"}, default "nan"
        Passed to ``PlanarArm.plan``.
    objective : Objective, optional
        The objective of the ``+objective`` seedings.
    limits : (n, 2) float, optional
        Joint limits (radians, on the joint angles; see :class:`planarik.PlanarArm`) kept by the
        optimised seedings and checked on every plan. Default: the arm's own limits, if any.
    starts : int, default 1
        Starting poses per point for the optimised seedings.

    Returns
    -------
    Comparison
        ``drift`` is 0.0 for ``"initial"`` (plain or optimised) on a closed path: every point is
        solved from ``q0``, so the same point gives the same configuration on every loop.
    """
    if not hasattr(arm, "plan"):
        arm = planarik.PlanarArm(arm)
    lengths = np.array(arm.lengths, dtype=np.float64)
    own_limits = getattr(arm, "limits", None)
    if limits is None:
        limits = own_limits
    # Plain seedings plan on an arm without limits, optimised ones on one with them: the arm
    # given, if its limits are those, else one made of its lengths.
    plain_arm = arm if own_limits is None else planarik.PlanarArm(lengths)
    limited_arm = arm
    if limits is not None and (own_limits is None or not np.array_equal(own_limits, limits)):
        limited_arm = planarik.PlanarArm(lengths, limits=limits)
    limits = getattr(limited_arm, "limits", None)
    # The core checks the options (the objective against these lengths) before any plan: asked
    # with an empty batch, it does no work.
    checker = planarik.PlanarArm(lengths, limits=limits)
    checker.solve_batch(
        np.zeros(lengths.size), np.empty((0, 2)), objective=objective, starts=starts
    )
    n_starts = int(starts)
    n_loops = positive_int("loops", loops)
    if seedings is None:
        seedings = _default_seedings(objective, limits)
    names = _check_seedings(seedings, objective, limits)
    options = {s: _options(s, objective) for s in names}

    def plan_of(name, points):
        base, opt, obj = options[name]
        if opt is None:
            return plain_arm.plan(q0, points, seeding=base, unreachable=unreachable)
        return limited_arm.plan(
            q0, points, seeding=base, unreachable=unreachable, objective=obj, starts=n_starts
        )

    plans = {s: plan_of(s, path) for s in names}
    first = plans[names[0]]
    closed = is_closed(first.path, plain_arm.reach[1])
    q_start = np.asarray(q0, dtype=np.float64)
    loop_plans, summary = {}, {}
    for s, plan in plans.items():
        drifts = ()
        if closed:
            loop_plans[s] = plan_of(s, repeat_loop(plan.path, n_loops))
            drifts = _drift_per_loop(loop_plans[s], plan.path.shape[0], n_loops)
        summary[s] = _summarise(plan, s, drifts, limits, q_start)
    optimised = any(options[s][1] is not None for s in names)
    return Comparison(
        lengths=lengths,
        q0=np.array(q0, dtype=np.float64),
        path=first.path,
        closed=closed,
        loops=n_loops,
        plans=plans,
        summary=Summary(
            summary, loops=n_loops, closed=closed, limits=limits is not None, optimised=optimised
        ),
        loop_plans=loop_plans,
        limits=None if limits is None else np.array(limits),
        objectives={s: options[s][2] for s in names},
        starts=n_starts,
    )


def seeding_label(seeding, objective=None, limits=False) -> str:
    """The name :func:`compare` gives ``seeding`` optimised for ``objective`` (with or without
    limits): ``"initial+link"``, ``"previous+joint"``, ``"initial+objective"`` (an objective
    with other terms), ``"previous+limits"`` (no objective, limits only)."""
    if seeding not in SEEDINGS:
        raise InvalidInputError(f"seeding: expected one of {SEEDINGS}, got {seeding!r}")
    if objective is None:
        if not limits:
            return seeding
        return f"{seeding}+limits"
    return f"{seeding}+{_objective_tag(objective)}"


def _objective_tag(objective):
    # Field by field: a dataclass == compares the rest arrays, which is ambiguous.
    measure = objective.manipulability
    plain = objective.limit_margin == 0.0 and objective.rest_weight == 0.0
    if measure is not None and plain and objective.rest is None:
        return measure
    return "objective"


def _default_seedings(objective, limits):
    if objective is None and limits is None:
        return SEEDINGS
    opt = [seeding_label(s, objective, True) for s in SEEDINGS]
    return (*SEEDINGS, *opt)


def _options(name, objective):
    """``(base seeding, optimisation or None, Objective or None)`` of a checked name."""
    base, _, opt = name.partition("+")
    if not opt:
        return base, None, None
    if opt == "limits":
        return base, opt, None
    if opt == "objective":
        return base, opt, objective
    return base, opt, planarik.Objective(opt)


def is_closed(path, reach) -> bool:
    """Whether ``path`` (M, 2) ends where it starts, to ``1e-12 * reach``, with M >= 2."""
    p = np.asarray(path, dtype=np.float64)
    if p.shape[0] < 2:
        return False
    gap = math.hypot(*(p[-1] - p[0]))
    return gap <= CLOSED_RTOL * float(reach)


def wrap_angle(x):
    """Angles wrapped to ``(-pi, pi]``, any shape."""
    return np.pi - np.mod(np.pi - np.asarray(x, dtype=np.float64), 2.0 * np.pi)


# --- metrics ------------------------------------------------------------------------------------


def _summarise(plan, seeding, drifts, limits=None, q0=None) -> SeedingSummary:
    status = np.asarray(plan.status)
    has_q = status != planarik.STATUS_UNREACHABLE
    m_link = _manipulability(plan, has_q, "link")
    m_joint = _manipulability(plan, has_q, "joint")
    theta = np.asarray(plan.joint_angles)
    steps = wrap_angle(np.diff(theta[has_q], axis=0))
    on_path = (status == planarik.STATUS_SOLVED) | (status == planarik.STATUS_OUTSIDE_LIMITS)
    broken = worst = None
    if limits is not None:
        beyond = limit_violation(theta[has_q], limits)
        broken = int(np.count_nonzero(beyond > LIMIT_ATOL))
        worst = _stat(np.max, beyond) if beyond.size else 0.0
    first_step = math.nan
    if q0 is not None and has_q[0]:
        start = planarik.to_joint_angles(q0)
        first_step = float(np.max(np.abs(wrap_angle(theta[0] - start))))
    return SeedingSummary(
        seeding=seeding,
        points=int(status.size),
        solved=int(np.count_nonzero(status == planarik.STATUS_SOLVED)),
        clamped=int(np.count_nonzero(status == planarik.STATUS_CLAMPED)),
        unreachable=int(np.count_nonzero(status == planarik.STATUS_UNREACHABLE)),
        manipulability_link_mean=_stat(np.mean, m_link[has_q]),
        manipulability_link_min=_stat(np.min, m_link[has_q]),
        manipulability_link_end=float(m_link[-1]),
        manipulability_joint_mean=_stat(np.mean, m_joint[has_q]),
        manipulability_joint_min=_stat(np.min, m_joint[has_q]),
        manipulability_joint_end=float(m_joint[-1]),
        max_joint_step=_stat(np.max, np.abs(steps)),
        joint_path_length=_stat(np.sum, np.linalg.norm(steps, axis=1)),
        max_end_effector_error=_end_effector_error(plan, on_path),
        drift=drifts[-1] if drifts else None,
        drift_per_loop=tuple(drifts),
        outside_limits=int(np.count_nonzero(status == planarik.STATUS_OUTSIDE_LIMITS)),
        limits_broken=broken,
        max_limit_violation=worst,
        first_step=first_step,
    )


def limit_violation(theta, limits):
    """How far each pose is beyond its joint limits: ``(...,)`` radians, 0 within them.

    ``theta`` ``(..., n)`` are joint angles and ``limits`` ``(n, 2)`` their bounds, compared as
    the core does: two finite bounds are the arc from ``lower`` counter-clockwise to ``upper``,
    one infinite bound leaves that side free and the other is compared with the angle wrapped to
    ``(-pi, pi]`` (see :attr:`planarik.PlanarArm.limits`).
    """
    theta = np.asarray(theta, dtype=np.float64)
    per_joint = limit_violations(theta, np.asarray(limits, dtype=np.float64))
    return np.max(per_joint, axis=-1, initial=0.0)


def _manipulability(plan, has_q, wrt):
    """(M,) measure, NaN where there is no configuration (the core rejects NaN angles)."""
    m = np.full(has_q.shape, np.nan)
    if has_q.any():
        m[has_q] = planarik.manipulability(plan.lengths, plan.link_angles[has_q], wrt=wrt)
    return m


def _end_effector_error(plan, on_path):
    if not on_path.any():
        return math.nan
    q = np.asarray(plan.link_angles)[on_path]
    # Recomputed from the angles rather than read from plan.joint_points, so it checks the solve.
    ee = planarik.forward_kinematics(plan.lengths, q)[..., -1, :]
    err = np.hypot(*(ee - np.asarray(plan.path)[on_path]).T)
    return _stat(np.max, err)


def repeat_loop(path, loops):
    """A closed path (M, 2) repeated ``loops`` times: (1 + loops * (M - 1), 2).

    Each loop ends on ``path[0]`` itself rather than on ``path[-1]`` (equal to it only to
    ``1e-12`` of the reach), so a seeding that depends on the target alone meets the very same
    target at the end of every loop and returns exactly.
    """
    p = np.asarray(path, dtype=np.float64)
    one_loop = np.concatenate((p[1:-1], p[:1]))
    return np.concatenate([p[:1]] + [one_loop] * loops)


def _drift_per_loop(loop_plan, m, loops):
    """Joint drift at the end of each loop of a ``repeat_loop`` plan of an M-point path."""
    theta = np.asarray(loop_plan.joint_angles)
    ends = theta[(m - 1) * np.arange(1, loops + 1)]
    return tuple(float(d) for d in np.max(np.abs(wrap_angle(ends - theta[0])), axis=1))


def _stat(fn, values):
    return float(fn(values)) if values.size else math.nan


# --- checks and formatting ----------------------------------------------------------------------


def _check_seedings(seedings, objective=None, limits=None):
    names = (seedings,) if isinstance(seedings, str) else tuple(seedings)
    if not names:
        raise InvalidInputError("seedings must name at least one seeding")
    for s in names:
        if not isinstance(s, str):
            raise InvalidInputError(f"seedings: expected names, got {s!r}")
        base, plus, opt = s.partition("+")
        if base not in SEEDINGS or (plus and opt not in OPTIMISATIONS):
            raise InvalidInputError(
                f"seedings: unknown seeding {s!r}; expected one of {SEEDINGS}, optionally "
                f"followed by '+' and one of {OPTIMISATIONS}"
            )
        if opt == "limits" and limits is None:
            raise InvalidInputError(f"seedings: {s!r} needs limits (pass limits=)")
        if opt == "objective" and objective is None:
            raise InvalidInputError(f"seedings: {s!r} needs an objective (pass objective=)")
    if len(set(names)) != len(names):
        raise InvalidInputError(f"seedings must not repeat a seeding, got {names}")
    return names


def _markdown_rows(loops, closed, limits=False, optimised=False):
    rows = [("points solved / clamped / unreachable", "counts")]
    if limits:
        rows += [
            ("points breaking a joint limit", "limits_broken"),
            ("points with no pose within the limits (status 3)", "outside_limits"),
            ("largest joint-limit violation (rad)", "max_limit_violation"),
        ]
    rows += [
        ("manipulability mean (link)", "manipulability_link_mean"),
        ("manipulability min (link)", "manipulability_link_min"),
        ("manipulability at end (link)", "manipulability_link_end"),
        ("manipulability mean (joint)", "manipulability_joint_mean"),
        ("manipulability min (joint)", "manipulability_joint_min"),
        ("manipulability at end (joint)", "manipulability_joint_end"),
        ("largest joint step (rad)", "max_joint_step"),
        ("joint-space path length (rad)", "joint_path_length"),
        ("largest end-effector error", "max_end_effector_error"),
    ]
    if optimised:
        rows.append(("joint step from q0 to the first point (rad)", "first_step"))
    drift_label = f"joint drift after {loops} loops (rad)" if closed else "joint drift (rad)"
    return [*rows, (drift_label, "drift")]


def _format_cell(value, digits):
    if value is None:
        return "n/a (open path)"
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        return str(value)
    x = float(value)
    if math.isnan(x):
        return "nan"
    if x == 0.0:
        return "0"
    if abs(x) < 10.0 ** (-digits + 1):
        return f"{x:.2e}"
    return f"{x:.{digits}f}"
