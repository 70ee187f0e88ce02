"""Compare path-seeding strategies on the same arm and path.

``compare`` plans one path with every requested seeding (``"initial"``, the paper's proposal, and
``"previous"``, the Sheng et al. 2006 baseline) and summarises each plan: manipulability in both
parametrisations, how far and how smoothly the joints move, how well the end effector tracks the
path, and, for a closed path, how far the joints drift after going round several times.

Joint-space metrics use joint angles ``theta`` (``theta_1 = q_1``, ``theta_k = q_k - q_{k-1}``),
the angles a motor sees, with differences wrapped to ``(-pi, pi]`` so that a step across the
``atan2`` branch cut counts as the small step it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import planarik

from ._convert import positive_int
from .errors import InvalidInputError

__all__ = [
    "Comparison",
    "SeedingSummary",
    "Summary",
    "compare",
    "is_closed",
    "repeat_loop",
    "wrap_angle",
]

SEEDINGS = ("initial", "previous")
# A path is closed when its ends agree to this fraction of the arm's outer reach.
CLOSED_RTOL = 1e-12


@dataclass(frozen=True)
class SeedingSummary:
    """Summary of one plan. Angles in radians, lengths in the arm's length units.

    Statistics of the manipulability and the joint motion are over the points that have a
    configuration (status solved or clamped); the end-effector error is over solved points only,
    since a clamped point is off the path on purpose. A statistic over no points is NaN.

    Attributes
    ----------
    seeding : str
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

    @property
    def counts(self) -> str:
        """``"solved / clamped / unreachable"``, as in the markdown table."""
        return f"{self.solved} / {self.clamped} / {self.unreachable}"


class Summary(dict):
    """Seeding to its :class:`SeedingSummary`, in the order the seedings were given, with
    :meth:`to_markdown` to print them side by side."""

    def __init__(self, rows: dict, *, loops: int, closed: bool) -> None:
        super().__init__(rows)
        self.loops = loops
        self.closed = closed

    def to_markdown(self, digits: int = 4) -> str:
        """A markdown table, one row per metric and one column per seeding."""
        cols = list(self.values())
        lines = [
            "| metric | " + " | ".join(s.seeding for s in cols) + " |",
            "|---|" + "---:|" * len(cols),
        ]
        for label, field in _markdown_rows(self.loops, self.closed):
            cells = [_format_cell(getattr(s, field), digits) for s in cols]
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
    """

    lengths: np.ndarray
    q0: np.ndarray
    path: np.ndarray
    closed: bool
    loops: int
    plans: dict
    summary: Summary
    loop_plans: dict

    def to_markdown(self, digits: int = 4) -> str:
        """The summary's markdown table (see :meth:`Summary.to_markdown`)."""
        return self.summary.to_markdown(digits)


def compare(arm, q0, path, seedings=SEEDINGS, loops=5, *, unreachable="nan") -> Comparison:
    """Plan ``path`` from ``q0`` with each seeding and summarise the plans.

    Parameters
    ----------
    arm : PlanarArm or (n,) float
        The arm, or its link lengths.
    q0 : (n,) float
        Initial configuration, link angles in radians.
    path : (M, 2) float
        End-effector points, e.g. from ``planarik.paths``.
    seedings : sequence of str, default ("initial", "previous")
        Seedings to compare, each ``"initial"`` or ``"previous"``, no repeats.
    loops : int, default 5
        For a closed path, how many times to go round when measuring drift.
    unreachable : {"nan", "clamp"}, default "nan"
        Passed to ``PlanarArm.plan``.

    Returns
    -------
    Comparison
        ``drift`` is 0.0 for ``"initial"`` on a closed path: every point is solved from ``q0``,
        so the same point gives the same configuration on every loop.
    """
    names = _check_seedings(seedings)
    n_loops = positive_int("loops", loops)
    if not hasattr(arm, "plan"):
        arm = planarik.PlanarArm(arm)
    plans = {s: arm.plan(q0, path, seeding=s, unreachable=unreachable) for s in names}
    first = plans[names[0]]
    closed = is_closed(first.path, arm.reach[1])
    loop_plans, summary = {}, {}
    for s, plan in plans.items():
        drifts = ()
        if closed:
            loop_plans[s] = arm.plan(
                q0, repeat_loop(plan.path, n_loops), seeding=s, unreachable=unreachable
            )
            drifts = _drift_per_loop(loop_plans[s], plan.path.shape[0], n_loops)
        summary[s] = _summarise(plan, s, drifts)
    return Comparison(
        lengths=np.array(arm.lengths, dtype=np.float64),
        q0=np.array(q0, dtype=np.float64),
        path=first.path,
        closed=closed,
        loops=n_loops,
        plans=plans,
        summary=Summary(summary, loops=n_loops, closed=closed),
        loop_plans=loop_plans,
    )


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


def _summarise(plan, seeding, drifts) -> SeedingSummary:
    status = np.asarray(plan.status)
    has_q = status != planarik.STATUS_UNREACHABLE
    m_link = _manipulability(plan, has_q, "link")
    m_joint = _manipulability(plan, has_q, "joint")
    steps = wrap_angle(np.diff(np.asarray(plan.joint_angles)[has_q], axis=0))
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
        max_end_effector_error=_end_effector_error(plan, status == planarik.STATUS_SOLVED),
        drift=drifts[-1] if drifts else None,
        drift_per_loop=tuple(drifts),
    )


def _manipulability(plan, has_q, wrt):
    """(M,) measure, NaN where there is no configuration (the core rejects NaN angles)."""
    m = np.full(has_q.shape, np.nan)
    if has_q.any():
        m[has_q] = planarik.manipulability(plan.lengths, plan.link_angles[has_q], wrt=wrt)
    return m


def _end_effector_error(plan, solved):
    if not solved.any():
        return math.nan
    q = np.asarray(plan.link_angles)[solved]
    # Recomputed from the angles rather than read from plan.joint_points, so it checks the solve.
    ee = planarik.forward_kinematics(plan.lengths, q)[..., -1, :]
    err = np.hypot(*(ee - np.asarray(plan.path)[solved]).T)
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


def _check_seedings(seedings):
    names = (seedings,) if isinstance(seedings, str) else tuple(seedings)
    if not names:
        raise InvalidInputError("seedings must name at least one seeding")
    for s in names:
        if s not in SEEDINGS:
            raise InvalidInputError(f"seedings: unknown seeding {s!r}; expected one of {SEEDINGS}")
    if len(set(names)) != len(names):
        raise InvalidInputError(f"seedings must not repeat a seeding, got {names}")
    return names


def _markdown_rows(loops, closed):
    rows = [
        ("points solved / clamped / unreachable", "counts"),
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
    drift_label = f"joint drift after {loops} loops (rad)" if closed else "joint drift (rad)"
    return [*rows, (drift_label, "drift")]


def _format_cell(value, digits):
    if value is None:
        return "n/a (open path)"
    if isinstance(value, str):
        return value
    x = float(value)
    if math.isnan(x):
        return "nan"
    if x == 0.0:
        return "0"
    if abs(x) < 10.0 ** (-digits + 1):
        return f"{x:.2e}"
    return f"{x:.{digits}f}"
