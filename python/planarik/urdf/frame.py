"""Where a planar arm sits in a robot's frame, and the conversions between the robot's joint
positions and the arm's link angles.

A :class:`Frame` is what a URDF adds to a :class:`planarik.PlanarArm`: per-joint offsets and
signs (``theta_k = sign_k * position_k + offset_k``), the plane's height and the base's place in
the plane. Solving and planning never use it, so this module imports nothing of ``arm.py``: the
arm imports it only when it is given a frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .._convert import as_float_array, check_shape
from ..angles import to_joint_angles, to_link_angles, wrap
from ..errors import InvalidInputError, ShapeError

if TYPE_CHECKING:  # pragma: no cover
    from ..arm import PlanarArm

__all__ = ["Frame", "arm_frame", "frame_of", "from_urdf_positions", "to_urdf_positions"]


@dataclass(frozen=True, eq=False)
class Frame:
    """A planar arm's place in a robot's frame, checked once when made.

    Parameters
    ----------
    joint_offsets : (n,) float64
        Constant angle offsets, radians: ``theta_k = sign_k * position_k + offset_k`` relates
        the arm's joint angles to the robot's joint positions (what a URDF whose zero pose is
        not the arm stretched along x gives).
    joint_signs : (n,) float64 of +-1
        -1 for a joint whose positions turn the other way (a URDF axis pointing down the
        plane's normal).
    height : float
        How far above the robot's base frame the arm's plane is, along its normal (the URDF's
        offsets along the joint axes). Default 0.
    base_offset : (2,) float64
        Where the first joint's axis meets the plane, in the robot's base-frame plane
        coordinates: planarik's base (its origin) is that axis. Default ``(0, 0)``.

    Each array is kept as a read-only float64 copy; a bad value raises
    :class:`planarik.InvalidInputError` (or :class:`planarik.ShapeError`) naming the argument
    and its first bad entry.
    """

    joint_offsets: np.ndarray
    joint_signs: np.ndarray
    height: float = 0.0
    base_offset: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def __post_init__(self) -> None:
        offsets = _finite("joint_offsets", self.joint_offsets)
        if offsets.ndim != 1:
            raise ShapeError(
                f"joint_offsets: expected shape (n,), got {offsets.shape}", "joint_offsets"
            )
        n = len(offsets)
        signs = _finite("joint_signs", self.joint_signs)
        check_shape("joint_signs", signs, (n,))
        bad = np.flatnonzero((signs != 1.0) & (signs != -1.0))
        if bad.size:
            k = int(bad[0])
            raise InvalidInputError(
                f"joint_signs: entry [{k}] is {signs[k]}; each must be 1 or -1",
                "joint_signs",
                (k,),
                float(signs[k]),
            )
        height = _finite("height", self.height)
        check_shape("height", height, ())
        base_offset = _finite("base_offset", self.base_offset)
        check_shape("base_offset", base_offset, (2,))
        # frozen: the checked values replace what was given, once, here
        object.__setattr__(self, "joint_offsets", _own_copy(offsets))
        object.__setattr__(self, "joint_signs", _own_copy(signs))
        object.__setattr__(self, "height", float(height))
        object.__setattr__(self, "base_offset", _own_copy(base_offset))

    @classmethod
    def identity(cls, n: int) -> Frame:
        """The frame of an arm given none: offsets 0, signs 1, height 0, base at the origin."""
        return cls(np.zeros(n), np.ones(n))

    @property
    def n(self) -> int:
        """The number of joints."""
        return len(self.joint_offsets)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Frame):
            return NotImplemented
        return (
            np.array_equal(self.joint_offsets, other.joint_offsets)
            and np.array_equal(self.joint_signs, other.joint_signs)
            and self.height == other.height
            and np.array_equal(self.base_offset, other.base_offset)
        )

    __hash__ = None  # type: ignore[assignment]  # equal by value, and arrays do not hash

    def position_limits(self, limits: np.ndarray | None) -> list[tuple[float, float] | None]:
        """Each joint's position limits ``(lower, upper)`` of joint-angle ``limits`` (n, 2), or
        None for a joint free both ways (a URDF continuous joint)."""
        out: list[tuple[float, float] | None] = []
        for k in range(self.n):
            if limits is None or (limits[k, 0] == -np.inf and limits[k, 1] == np.inf):
                out.append(None)
                continue
            # Wrapped angles are in (-pi, pi]: an open side ends at +-pi, the same set of poses.
            lower = -np.pi if limits[k, 0] == -np.inf else float(limits[k, 0])
            upper = np.pi if limits[k, 1] == np.inf else float(limits[k, 1])
            sign, offset = float(self.joint_signs[k]), float(self.joint_offsets[k])
            ends = sorted(sign * (v - offset) for v in (lower, upper))
            out.append((ends[0], ends[1]))
        return out

    def to_positions(self, q: Any, limits: np.ndarray | None) -> np.ndarray:
        """Joint positions ``(..., n)`` of link angles ``q`` ``(..., n)``: see
        :func:`to_urdf_positions`."""
        theta = to_joint_angles(q)
        positions = self.joint_signs * (theta - self.joint_offsets)
        middle = np.array(
            [
                0.0 if lim is None else 0.5 * (lim[0] + lim[1])
                for lim in self.position_limits(limits)
            ]
        )
        # Not a wrap: the 2 pi multiple that puts each position nearest its limits' middle (a
        # wrap is this with every middle 0, and differs only in where the ends of (-pi, pi] go).
        return positions - 2 * np.pi * np.round((positions - middle) / (2 * np.pi))

    def to_link_angles(self, positions: Any) -> np.ndarray:
        """Link angles ``(..., n)`` of joint positions ``(..., n)``, wrapped to ``(-pi, pi]``."""
        p = as_float_array("positions", positions)
        if p.ndim == 0 or p.shape[-1] != self.n:
            raise ShapeError(
                f"positions: expected shape (..., {self.n}), got {p.shape}", "positions"
            )
        return wrap(to_link_angles(self.joint_signs * p + self.joint_offsets))


def arm_frame(
    n: int,
    frame: Frame | None,
    joint_offsets: Any,
    joint_signs: Any,
    height: Any,
    base_offset: Any,
) -> Frame:
    """The frame of an ``n``-link :class:`PlanarArm`'s keywords: ``frame``, or one made of the
    other four (each None takes its default), not both."""
    if frame is None:
        offsets = np.zeros(n) if joint_offsets is None else _finite("joint_offsets", joint_offsets)
        check_shape("joint_offsets", offsets, (n,))  # before the signs: the message names n
        return Frame(
            offsets,
            np.ones(n) if joint_signs is None else joint_signs,
            0.0 if height is None else height,
            np.zeros(2) if base_offset is None else base_offset,
        )
    if not (
        joint_offsets is None and joint_signs is None and height is None and base_offset is None
    ):
        raise InvalidInputError(
            "frame: pass a Frame or joint_offsets, joint_signs, height and base_offset, not both",
            "frame",
        )
    if not isinstance(frame, Frame):
        raise InvalidInputError(
            f"frame: expected a planarik.urdf.Frame, got {type(frame).__name__}", "frame"
        )
    if frame.n != n:
        raise ShapeError(f"frame: has {frame.n} joints, the arm {n} links", "frame")
    return frame


def frame_of(arm: PlanarArm) -> Frame:
    """The arm's frame; the identity frame for an arm made without one."""
    return Frame.identity(arm.n) if arm.frame is None else arm.frame


def to_urdf_positions(arm: PlanarArm, q: Any) -> np.ndarray:
    """URDF joint positions ``(..., n)`` of link angles ``q`` ``(..., n)``.

    ``position_k = sign_k * (theta_k - offset_k)``, taken modulo 2 pi into the joint's URDF
    limits where it has finite ones (within pi of their middle), else into ``(-pi, pi]``.
    """
    return frame_of(arm).to_positions(q, arm.limits)


def from_urdf_positions(arm: PlanarArm, positions: Any) -> np.ndarray:
    """Link angles ``(..., n)`` of URDF joint positions ``(..., n)``, wrapped to ``(-pi, pi]``."""
    return frame_of(arm).to_link_angles(positions)


def _finite(name: str, value: Any) -> np.ndarray:
    array = as_float_array(name, value)
    if not np.isfinite(array).all():
        index = [int(i) for i in np.argwhere(~np.isfinite(array))[0]]
        where = f"entry {index} " if index else ""
        raise InvalidInputError(f"{name}: {where}is not finite", name, index or None)
    return array


def _own_copy(array: np.ndarray) -> np.ndarray:
    copy = np.array(array, dtype=np.float64)
    copy.flags.writeable = False
    return copy
