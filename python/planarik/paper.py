"""The paper's 5-link example and its Tables 1-6, reproduced and compared.

The published values (``data/paper_tables.json``) are printed to 4 decimals and carry an
inconsistency of their own: their joint 2 misses the link lengths by up to ~0.0063. Exact
geometry therefore reproduces every column of Tables 1-3 except joint 2 to the printed decimals,
and Tables 4-6 (the baseline) only to ~0.017, since that error carries from step to step.
:func:`table_comparisons` measures all of this; nothing here is tuned to the published numbers.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources

import numpy as np

from .angles import to_joint_angles, wrap
from .arm import Plan, PlanarArm
from .objective import Objective
from .paths import slope_line

SEEDINGS = ("initial", "previous")
"""The paper's method (Tables 1-3) and the Sheng et al. 2006 baseline (Tables 4-6)."""

PRINTED = 5e-5
"""Half a unit in the 4th decimal: the published values' own rounding."""

# How closely exact geometry can agree with each published column group, derived from the
# published data's own inconsistency (docs/paper.md).
TOLERANCES = {
    "initial": {"joint": PRINTED, "joint 2": 0.007, "angle": 0.003, "manipulability": 0.012},
    "previous": {"joint": 0.017, "joint 2": 0.017, "angle": 0.017, "manipulability": 0.017},
}


def published() -> dict:
    """The published example and Tables 1-6, as in ``data/paper_tables.json``."""
    text = resources.files("planarik").joinpath("data/paper_tables.json").read_text()
    return json.loads(text)


@dataclass(frozen=True)
class Example:
    """The paper's arm, initial configuration and path."""

    arm: PlanarArm
    q0: np.ndarray
    """(5,) float64: initial link angles, radians."""
    path: np.ndarray
    """(11, 2) float64: the line y = a + b x from the initial end effector to x = 3."""
    a: float
    """The line's intercept (published 11.7440)."""


def example(data: dict | None = None) -> Example:
    """The paper's example, built from its inputs alone (lengths, q0, slope, target x)."""
    data = published() if data is None else data
    arm = PlanarArm(data["lengths"])
    q0 = np.radians(data["q0_deg"])
    start = arm.end_effector(q0)
    path = slope_line(start, data["slope_b"], data["target_x"], steps=10)
    return Example(arm, q0, path, float(start[1] - data["slope_b"] * start[0]))


def plans(ex: Example) -> dict[str, Plan]:
    """Both seedings planned along the example's path."""
    return {seeding: ex.arm.plan(ex.q0, ex.path, seeding=seeding) for seeding in SEEDINGS}


LIMIT_DEG = 100.0
"""The joint limits of the optimised example's second run: +-100 degrees on joints 2-5."""


def limits(n: int = 5, degrees: float = LIMIT_DEG) -> np.ndarray:
    """(n, 2) radians: joint 1 free, ``+-degrees`` on joints 2..n."""
    bound = np.radians(degrees)
    return np.array([[-np.inf, np.inf]] + [[-bound, bound]] * (n - 1))


def optimised_plans(ex: Example, joint_limits: np.ndarray | None = None) -> dict[str, Plan]:
    """Both seedings planned along the example's path with the pose of highest link-angle
    manipulability (``Objective("link")``) at every point, within ``joint_limits`` if given;
    keyed ``"initial+link"`` and ``"previous+link"``."""
    arm = ex.arm if joint_limits is None else PlanarArm(ex.arm.lengths, limits=joint_limits)
    objective = Objective("link")
    return {
        f"{seeding}+link": arm.plan(ex.q0, ex.path, seeding=seeding, objective=objective)
        for seeding in SEEDINGS
    }


def largest_joint_step(link_angles: np.ndarray) -> float:
    """Largest ``|delta theta_k|`` between consecutive rows of link angles ``(M, n)``, wrapped."""
    theta = to_joint_angles(np.asarray(link_angles, dtype=np.float64))
    return float(np.abs(wrap(np.diff(theta, axis=0))).max())


@dataclass(frozen=True)
class TableComparison:
    """One published table beside the values planarik computes."""

    number: int
    title: str
    columns: tuple[str, ...]
    ours: np.ndarray
    """(11, k) float64."""
    published: np.ndarray
    """(11, k) float64."""
    tolerances: tuple[float, ...]
    """The bound for each column (docs/paper.md)."""

    @property
    def deviation(self) -> np.ndarray:
        """(11, k) float64: ours minus published."""
        return self.ours - self.published

    @property
    def worst(self) -> np.ndarray:
        """(k,) float64: the largest absolute deviation of each column."""
        return np.abs(self.deviation).max(axis=0)

    @property
    def within(self) -> bool:
        """Whether every column agrees within its tolerance."""
        return bool(np.all(self.worst <= np.asarray(self.tolerances)))


def table_comparisons(computed: dict[str, Plan], data: dict | None = None) -> list[TableComparison]:
    """Tables 1-6: joint x, joint y, link angles and manipulability for both seedings."""
    data = published() if data is None else data
    tables = []
    for offset, seeding in zip((0, 3), SEEDINGS):
        plan, pub, tol = computed[seeding], data[f"{seeding}_seeding"], TOLERANCES[seeding]
        method = "the proposed method" if seeding == "initial" else "the method of Sheng et al."
        joint_tol = (0.0, tol["joint 2"]) + (tol["joint"],) * 4
        for axis, name in ((0, "x"), (1, "y")):
            columns = ("origin", "j2", "j3", "j4", "j5", "end")
            tables.append(
                TableComparison(
                    offset + axis + 1,
                    f"the {name}-axis of all the joints by {method}",
                    tuple(f"{name}_{c}" for c in columns),
                    plan.joint_points[:, :, axis],
                    np.asarray(pub[name], dtype=float),
                    joint_tol,
                )
            )
        values = np.column_stack([plan.link_angles, plan.manipulability])
        published_values = np.column_stack([pub["q_rad"], pub["manipulability"]])
        tables.append(
            TableComparison(
                offset + 3,
                f"link angles (rad) and manipulability by {method}",
                ("q1", "q2", "q3", "q4", "q5", "m"),
                values,
                published_values,
                (tol["angle"],) * 5 + (tol["manipulability"],),
            )
        )
    return tables


def published_link_errors(data: dict | None = None) -> dict[str, np.ndarray]:
    """(5,) per seeding: the largest |link length - l_i| of the published joint positions."""
    data = published() if data is None else data
    lengths = np.asarray(data["lengths"])
    errors = {}
    for seeding in SEEDINGS:
        pub = data[f"{seeding}_seeding"]
        points = np.stack([pub["x"], pub["y"]], axis=-1)
        links = np.hypot(*np.moveaxis(np.diff(points, axis=1), -1, 0))
        errors[seeding] = np.abs(links - lengths).max(axis=0)
    return errors
