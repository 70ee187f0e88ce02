"""The object API: a planar arm that solves one target or plans one path.

:class:`PlanarArm` wraps the core's ``Arm``, which holds the validated link lengths: one path
is a batch of one path (``plan_batch``); one target runs the kernel one row wide, the same
operations as a row of ``solve_batch`` without the batch machinery (its fixed cost per call is
what matters).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import _core
from ._convert import as_float_array, check_option, check_shape
from .angles import to_joint_angles
from .batch import STATUS_OUTSIDE_LIMITS, STATUS_UNREACHABLE
from .errors import JointLimitError, ShapeError
from .objective import Objective, check_starts, core_objective


class Solution(NamedTuple):
    """One solved target."""

    link_angles: np.ndarray
    """(n,) float64: link angles, radians (NaN if unreachable under ``unreachable="nan"``)."""
    joint_points: np.ndarray
    """(n + 1, 2) float64: joint points, base first, end effector last."""
    status: int
    """0 solved, 1 clamped, 2 unreachable (3, outside the limits, raises instead)."""


@dataclass(frozen=True)
class Plan:
    """A planned path: the configuration at every path point.

    Attributes
    ----------
    lengths : (n,) float64
    path : (M, 2) float64
        The end-effector points asked for.
    link_angles : (M, n) float64
        Link angles at each point, radians; NaN rows where unreachable.
    joint_points : (M, n + 1, 2) float64
        Joint points at each point, base first.
    manipulability : (M,) float64
        Manipulability with respect to the link angles (the paper's measure).
    status : (M,) uint8
        0 solved, 1 clamped, 2 unreachable, 3 outside the joint limits.
    seeding : str
        ``"initial"`` or ``"previous"``.
    """

    lengths: np.ndarray
    path: np.ndarray
    link_angles: np.ndarray
    joint_points: np.ndarray
    manipulability: np.ndarray
    status: np.ndarray
    seeding: str

    @property
    def joint_angles(self) -> np.ndarray:
        """(M, n) float64: relative joint angles at each point."""
        return to_joint_angles(self.link_angles)

    @property
    def end_effector(self) -> np.ndarray:
        """(M, 2) float64: where the end effector actually is at each point."""
        return self.joint_points[:, -1, :]

    def __len__(self) -> int:
        return len(self.path)


def limit_violations(theta: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """How far each joint angle of ``theta`` (..., n) is outside ``limits`` (n, 2), radians.

    As the core reads them: two finite bounds less than 2 pi apart are an arc from ``lower``
    counter-clockwise to ``upper``; one infinite bound is the arc from the other to +-pi (what
    the angle wrapped to (-pi, pi] can meet). The distance is measured along the circle; a bound
    no wrapped angle can meet (``lower > pi``, ``upper < -pi``) is missed everywhere, by the
    distance to the arc's start plus how far the arc falls short.
    """
    lower, upper = limits[:, 0], limits[:, 1]
    with np.errstate(invalid="ignore"):  # inf - inf on free joints, masked below
        start = np.where(np.isfinite(lower), lower, -np.pi)
        width = np.where(np.isfinite(upper), upper, np.pi) - start
        past = np.mod(theta - start, 2 * np.pi)
        arc = np.where(past <= width, 0.0, np.minimum(past - width, 2 * np.pi - past))
        missed = np.abs(np.angle(np.exp(1j * (theta - start)))) - width
    empty = width < 0
    free = (np.isinf(lower) & np.isinf(upper)) | (width >= 2 * np.pi)
    return np.where(free, 0.0, np.where(empty, missed, arc))


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


class PlanarArm:
    """A chain of n >= 2 revolute links in the plane, base at the origin.

    Parameters
    ----------
    lengths : (n,) float64
        Link lengths, all > 0.
    limits : (n, 2) float64, optional
        Lower and upper bounds on the joint angles, radians: two finite bounds are an arc of
        the circle from ``lower`` counter-clockwise to ``upper`` (``[3.0, 3.5]`` crosses pi);
        with one infinite bound the angle wrapped to (-pi, pi] is compared with the other.
        NaN, lower > upper or a span over 2 pi is refused naming the entry. Kept as
        :attr:`limits`.
    joint_offsets : (n,) float64, optional, keyword-only
        Constant angle offsets, radians: with ``joint_signs``, how the arm's joint angles relate
        to a robot's joint positions, ``theta_k = sign_k * position_k + offset_k`` (what a URDF
        whose zero pose is not the arm stretched along x gives). Default zeros.
    joint_signs : (n,) float64 of +-1, optional, keyword-only
        -1 for a joint whose positions turn the other way (a URDF axis pointing down the
        plane's normal). Default ones.
    height : float, keyword-only
        How far above the robot's base frame the arm's plane is, along its normal (the URDF's
        offsets along the joint axes). Default 0.
    base_offset : (2,) float64, optional, keyword-only
        Where the first joint's axis meets the plane, in the robot's base-frame plane
        coordinates: planarik's base (its origin) is that axis. Default ``(0, 0)``.

        These four place the arm in a robot's frame, for :meth:`from_urdf`, :meth:`to_urdf`
        and :mod:`planarik.urdf`'s conversions; solving and planning ignore them.

    Examples
    --------
    >>> import numpy as np, planarik
    >>> arm = planarik.PlanarArm([4, 3.5, 3, 2.5, 2])
    >>> q0 = np.radians([150, 90, 80, 60, 40])
    >>> sol = arm.solve([3.0, 8.744], q0)
    >>> bool(np.allclose(sol.joint_points[-1], [3.0, 8.744]))
    True
    """

    def __init__(
        self,
        lengths: np.ndarray,
        limits: np.ndarray | None = None,
        *,
        joint_offsets: np.ndarray | None = None,
        joint_signs: np.ndarray | None = None,
        height: float = 0.0,
        base_offset: np.ndarray | None = None,
    ) -> None:
        # Validated once (shape (n,), n >= 2, finite, > 0; limits (n, 2)) into the core's arm.
        self._core = _core.Arm(
            as_float_array("lengths", lengths),
            None if limits is None else as_float_array("limits", limits),
        )
        self._lengths = _read_only(self._core.lengths)
        core_limits = self._core.limits
        self._limits = None if core_limits is None else _read_only(core_limits)
        from .urdf import check_frame

        self._joint_offsets, self._joint_signs, self._height, self._base_offset = check_frame(
            self.n, joint_offsets, joint_signs, height, base_offset
        )

    @property
    def lengths(self) -> np.ndarray:
        """(n,) float64, read-only."""
        return self._lengths

    @property
    def limits(self) -> np.ndarray | None:
        """(n, 2) float64, read-only: lower and upper bounds on the joint angles, or None.

        Joint k is within its limits when its joint angle (``theta_1 = q_1``,
        ``theta_k = q_k - q_(k-1)``) lies on the arc from ``lower`` counter-clockwise to
        ``upper``; an infinite bound leaves that side free (the other is compared with the
        angle wrapped to (-pi, pi]).
        """
        return self._limits

    @property
    def joint_offsets(self) -> np.ndarray:
        """(n,) float64, read-only: ``theta_k = sign_k * position_k + offset_k`` (zeros unless
        given, e.g. by :meth:`from_urdf`)."""
        return self._joint_offsets

    @property
    def joint_signs(self) -> np.ndarray:
        """(n,) float64 of +-1, read-only: see :attr:`joint_offsets` (ones unless given)."""
        return self._joint_signs

    @property
    def height(self) -> float:
        """The plane's height above the robot's base frame, along its normal (0 unless given)."""
        return self._height

    @property
    def base_offset(self) -> np.ndarray:
        """(2,) float64, read-only: where the first joint's axis is in the robot's base-frame
        plane coordinates (zeros unless given)."""
        return self._base_offset

    @property
    def n(self) -> int:
        """The number of links."""
        return len(self._lengths)

    @property
    def reach(self) -> tuple[float, float]:
        """``(inner, outer)``: the end effector reaches exactly ``inner <= |p| <= outer``."""
        return self._core.reach

    def __repr__(self) -> str:
        # The call that builds this arm again: the lengths and every option not at its default.
        options = {
            "limits": None if self._limits is None else self._limits.tolist(),
            "joint_offsets": self._joint_offsets.tolist() if self._joint_offsets.any() else None,
            "joint_signs": None if (self._joint_signs == 1).all() else self._joint_signs.tolist(),
            "height": None if self._height == 0 else self._height,
            "base_offset": self._base_offset.tolist() if self._base_offset.any() else None,
        }
        shown = "".join(f", {k}={v!r}" for k, v in options.items() if v is not None)
        return f"PlanarArm({self._lengths.tolist()}{shown})"

    def fk(self, q: np.ndarray) -> np.ndarray:
        """Joint points ``(..., n + 1, 2)`` of link angles ``q`` ``(..., n)``."""
        return self._core.forward_kinematics(as_float_array("q", q))

    def end_effector(self, q: np.ndarray) -> np.ndarray:
        """End-effector position ``(..., 2)`` of link angles ``q`` ``(..., n)``."""
        return self.fk(q)[..., -1, :]

    def solve(
        self,
        target: np.ndarray,
        seed: np.ndarray,
        unreachable: str = "raise",
        *,
        objective: Objective | None = None,
        starts: int = 1,
    ) -> Solution:
        """Solve one target from the seed configuration.

        Parameters
        ----------
        target : (2,) float64
            End-effector target.
        seed : (n,) float64
            Seed link angles, radians.
        unreachable : {"raise", "nan", "clamp"}
            See :func:`planarik.solve_batch`; ``"raise"`` raises
            :class:`UnreachableTargetError` with the distance and the workspace annulus.
        objective : Objective or None
            Choose the exact pose that is locally best for it (with the arm's limits); see
            :func:`planarik.solve_batch`.
        starts : int
            Starting poses for the objective or the limits (see :func:`planarik.solve_batch`).

        Returns
        -------
        Solution

        Raises
        ------
        JointLimitError
            The arm has limits and no pose within them was found (it names the joint).
        """
        q, points, status = self._core.solve(
            as_float_array("seed", seed),
            as_float_array("target", target),
            check_option("unreachable", unreachable),
            core_objective(objective),
            check_starts(starts),
        )
        if status == STATUS_OUTSIDE_LIMITS:
            raise self._limit_error(q)
        return Solution(q, points, status)

    def _limit_error(self, q: np.ndarray) -> JointLimitError:
        """The error for a pose ``q`` that breaks the arm's limits: the worst joint named."""
        assert self._limits is not None
        theta = to_joint_angles(q)
        broken = limit_violations(theta, self._limits)
        joint = int(np.argmax(broken))
        lower, upper = self._limits[joint]
        return JointLimitError(
            f"target: no pose within the joint limits found; the nearest breaks joint {joint} "
            f"(theta {np.angle(np.exp(1j * theta[joint])):.6g} rad outside "
            f"[{lower:.6g}, {upper:.6g}] by {broken[joint]:.3g} rad)",
            joint,
            float(broken[joint]),
        )

    def plan(
        self,
        q0: np.ndarray,
        path: np.ndarray,
        seeding: str = "initial",
        unreachable: str = "nan",
        *,
        objective: Objective | None = None,
        starts: int = 1,
    ) -> Plan:
        """Plan the end effector along ``path`` from the initial configuration ``q0``.

        Parameters
        ----------
        q0 : (n,) float64
            Initial link angles, radians.
        path : (M, 2) float64
            End-effector points, e.g. from :mod:`planarik.paths`.
        seeding : {"initial", "previous"}
            See :func:`planarik.plan_batch`.
        unreachable : {"nan", "clamp", "raise"}
            See :func:`planarik.solve_batch`.
        objective : Objective or None
            Choose each point's exact pose locally best for it (with the arm's limits):
            "previous" warm-starts each point from the previous optimised pose, "initial"
            optimises every point from ``q0``. Points outside the limits get status 3.
        starts : int
            Starting poses per point (see :func:`planarik.solve_batch`).

        Returns
        -------
        Plan
        """
        q0 = as_float_array("q0", q0)
        path = as_float_array("path", path)
        check_shape("q0", q0, (self.n,))
        if path.ndim != 2 or path.shape[1] != 2:
            raise ShapeError(f"path: expected shape (M, 2), got {path.shape}")
        # plan_batch's core, told that its paths are the one `path` (for its error messages).
        q, m, status = self._core.plan_batch(
            q0,
            path,
            check_option("seeding", seeding),
            check_option("unreachable", unreachable),
            None,
            True,
            core_objective(objective),
            check_starts(starts),
        )
        q, m, status = q[0], m[0], status[0]
        points = np.full((len(path), self.n + 1, 2), np.nan)
        solved = status != STATUS_UNREACHABLE
        if solved.any():
            points[solved] = self.fk(q[solved])
        return Plan(self._lengths, path.copy(), q, points, m, status, seeding)

    @classmethod
    def from_urdf(
        cls,
        path_or_string: str | os.PathLike | bytes,
        base: str | None = None,
        tip: str | None = None,
    ) -> PlanarArm:
        """The arm of a URDF's serial chain of parallel revolute joints (needs
        ``planarik[urdf]``): see :func:`planarik.urdf.read_urdf`.

        Fixed joints fold into links, joint limits into :attr:`limits` (continuous joints
        free), angle offsets into :attr:`joint_offsets`, the plane's lift into :attr:`height`.
        What is not a planar arm (non-parallel axes, a tilting roll or pitch, a prismatic or
        floating joint, a branching tree without ``tip``) raises
        :class:`planarik.urdf.URDFError` naming the joint.
        """
        from .urdf import read_urdf

        return read_urdf(path_or_string, base, tip)

    def to_urdf(self, path: str | os.PathLike, name: str = "planarik_arm") -> Path:
        """Write the arm as a URDF file (with its limits): see :func:`planarik.urdf.write_urdf`."""
        from .urdf import write_urdf

        return write_urdf(self, path, name)
