"""planarik: exact, iteration-free geometric inverse kinematics and motion planning for
redundant planar manipulators.

>>> import numpy as np, planarik
>>> arm = planarik.PlanarArm([4, 3.5, 3, 2.5, 2])
>>> q0 = np.radians([150, 90, 80, 60, 40])
>>> round(float(planarik.manipulability(arm.lengths, q0)), 4)
22.5004
"""

from __future__ import annotations

from . import paths
from ._core import __version__
from .angles import to_joint_angles, to_link_angles
from .arm import Plan, PlanarArm, Solution
from .batch import (
    STATUS_CLAMPED,
    STATUS_SOLVED,
    STATUS_UNREACHABLE,
    PlanBatchResult,
    SolveBatchResult,
    forward_kinematics,
    manipulability,
    plan_batch,
    solve_batch,
)
from .errors import (
    InvalidDTypeError,
    InvalidInputError,
    PlanarikError,
    ShapeError,
    UnreachableTargetError,
)

__all__ = [
    "STATUS_CLAMPED",
    "STATUS_SOLVED",
    "STATUS_UNREACHABLE",
    "InvalidDTypeError",
    "InvalidInputError",
    "Plan",
    "PlanBatchResult",
    "PlanarArm",
    "PlanarikError",
    "ShapeError",
    "Solution",
    "SolveBatchResult",
    "UnreachableTargetError",
    "__version__",
    "forward_kinematics",
    "manipulability",
    "paths",
    "plan_batch",
    "solve_batch",
    "to_joint_angles",
    "to_link_angles",
]
