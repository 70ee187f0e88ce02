"""URDF in and out: a serial chain of parallel revolute joints as a :class:`PlanarArm`, and back.

Reading needs ``planarik[urdf]`` (yourdfpy parses the file); writing needs nothing beyond
planarik. :meth:`PlanarArm.from_urdf` and :meth:`PlanarArm.to_urdf` call :func:`read_urdf` and
:func:`write_urdf`.

**What is read.** The chain from ``base`` (default: the root link) to ``tip`` (default: the one
leaf, when the tree does not branch). Its revolute and continuous joints are the arm's joints;
fixed joints fold into the links around them (a fixed tool link puts the end effector at its
origin); any other joint type on the chain is refused. The joint axes, at the zero position,
must be parallel (pointing either way): the first one is the plane's normal. Then, with every
joint frame projected on the plane,

- link ``k``'s length is the distance from joint ``k``'s axis to joint ``k + 1``'s (the last
  link: to the tip link's origin);
- at the zero position, link ``k`` points at some angle ``Q_k`` in the plane (an origin off the
  link's x-axis, a yaw, or a fixed joint turns it): joint ``k``'s constant offset is
  ``Q_k - Q_(k-1)``, so that ``theta_k = sign_k * position_k + offset_k`` (``sign_k`` is -1 for
  an axis pointing against the normal), kept as :attr:`PlanarArm.joint_offsets` and
  :attr:`PlanarArm.joint_signs`;
- offsets along the axes only lift the links off the plane: the tip's height above the base
  link's origin along the normal is kept as :attr:`PlanarArm.height`;
- the first joint's axis need not go through the base link's origin: where it meets the plane,
  in plane coordinates, is :attr:`PlanarArm.base_offset` (planarik's base is that axis);
- joint limits become ``limits`` on ``theta`` (continuous joints ``(-inf, inf)``): the arc
  ``sign * [lower, upper] + offset``, shifted by a multiple of 2 pi so that its lower end is in
  ``[-pi, pi)`` (a span of 2 pi or more is the whole circle, ``[-pi, pi]``).

The plane's coordinates: ``x`` and ``y`` are the two axes of the base link other than the one
closest to the normal, in order (``x, y`` for a normal along the base's z; ``x, z`` along its y;
``y, z`` along its x), projected on the plane; the normal ``z = x cross y`` is the first joint's
axis up to its sign. The arm's end effector at link angles ``q`` is at
``base_offset + arm.end_effector(q)`` in ``(x, y)`` and at ``height`` along ``z``, in the base
link's frame.

**What is refused**, with a :class:`URDFError` naming the joint: a joint axis not parallel to the
first joint's, an origin roll or pitch that tilts the axes out of parallel, a prismatic, planar,
floating or mimic joint on the chain, a branching tree without ``tip``, fewer than two revolute
joints, a link of zero length (two axes on one line, or the tip on the last axis).

**What is written** (:func:`write_urdf`): ``base_link``, ``link1`` .. ``linkn`` and ``tool``,
joined by ``joint1`` .. ``jointn`` (revolute with the arm's limits, continuous where free) and a
fixed ``tool_joint``; every axis along the base link's z (its minus z for a sign of -1), the plane
the base link's x-y plane; joint 1's origin at ``(base_offset, height)``, joint ``k``'s origin at
``(l_(k-1), 0, 0)`` with yaw ``offset_k``. A one-sided limit is written with its open side at
+-pi (the same set of wrapped angles). Effort and velocity limits are written as 0 (URDF wants
them; planarik has none).
"""

from __future__ import annotations

import io
import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._convert import as_float_array, check_shape
from ._files import open_atomically
from .angles import to_joint_angles, to_link_angles
from .errors import InvalidInputError, PlanarikError, ShapeError

if TYPE_CHECKING:  # pragma: no cover
    from .arm import PlanarArm

__all__ = [
    "TOLERANCE",
    "URDFError",
    "from_urdf_positions",
    "read_urdf",
    "to_urdf_positions",
    "write_urdf",
]

TOLERANCE = 1e-9
"""How far from parallel (radians) two joint axes may be, and how short (relative to the reach) a
link may be, before the chain is refused."""


class URDFError(PlanarikError, ValueError):
    """A URDF that planarik cannot read as a planar arm.

    Attributes
    ----------
    joint : str or None
        The joint (or link) at fault, when there is one.
    """

    def __init__(self, message: str, joint: str | None = None) -> None:
        super().__init__(message)
        self.joint = joint


# --- the arm's frame ------------------------------------------------------------------------


def check_frame(
    n: int,
    joint_offsets: Any,
    joint_signs: Any,
    height: Any,
    base_offset: Any,
) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """The keyword arguments of :class:`PlanarArm` that place it in a robot's frame, checked.

    Returns read-only ``offsets (n,)``, ``signs (n,)``, ``height`` and ``base_offset (2,)``.
    """
    offsets = _finite("joint_offsets", np.zeros(n) if joint_offsets is None else joint_offsets)
    check_shape("joint_offsets", offsets, (n,))
    signs = _finite("joint_signs", np.ones(n) if joint_signs is None else joint_signs)
    check_shape("joint_signs", signs, (n,))
    bad = np.flatnonzero((signs != 1.0) & (signs != -1.0))
    if bad.size:
        k = int(bad[0])
        raise InvalidInputError(f"joint_signs: entry [{k}] is {signs[k]}; each must be 1 or -1")
    level = _finite("height", height)
    check_shape("height", level, ())
    offset = _finite("base_offset", np.zeros(2) if base_offset is None else base_offset)
    check_shape("base_offset", offset, (2,))
    out = []
    for array in (offsets, signs, offset):
        array = np.array(array, dtype=np.float64)  # the arm's own copy
        array.flags.writeable = False
        out.append(array)
    return out[0], out[1], float(level), out[2]


def _finite(name: str, value: Any) -> np.ndarray:
    array = as_float_array(name, value)
    if not np.isfinite(array).all():
        index = [int(i) for i in np.argwhere(~np.isfinite(array))[0]]
        where = f"entry {index} " if index else ""
        raise InvalidInputError(f"{name}: {where}is not finite")
    return array


def to_urdf_positions(arm: PlanarArm, q: Any) -> np.ndarray:
    """URDF joint positions ``(..., n)`` of link angles ``q`` ``(..., n)``.

    ``position_k = sign_k * (theta_k - offset_k)``, taken modulo 2 pi into the joint's URDF
    limits where it has finite ones (within pi of their middle), else into ``(-pi, pi]``.
    """
    theta = to_joint_angles(q)
    positions = arm.joint_signs * (theta - arm.joint_offsets)
    middle = _position_middles(arm)
    return positions - 2 * np.pi * np.round((positions - middle) / (2 * np.pi))


def from_urdf_positions(arm: PlanarArm, positions: Any) -> np.ndarray:
    """Link angles ``(..., n)`` of URDF joint positions ``(..., n)``, wrapped to ``(-pi, pi]``."""
    p = as_float_array("positions", positions)
    if p.ndim == 0 or p.shape[-1] != arm.n:
        raise ShapeError(f"positions: expected shape (..., {arm.n}), got {p.shape}")
    q = to_link_angles(arm.joint_signs * p + arm.joint_offsets)
    return _wrap(q)


def _wrap(angles: np.ndarray) -> np.ndarray:
    """Angles wrapped to ``(-pi, pi]``."""
    wrapped = np.asarray(angles - 2 * np.pi * np.round(angles / (2 * np.pi)))
    wrapped[wrapped <= -np.pi] += 2 * np.pi
    wrapped[wrapped > np.pi] -= 2 * np.pi
    return wrapped


def _position_limits(arm: PlanarArm) -> list[tuple[float, float] | None]:
    """Each joint's URDF position limits ``(lower, upper)``, or None for a continuous joint."""
    out: list[tuple[float, float] | None] = []
    limits = arm.limits
    for k in range(arm.n):
        if limits is None or (limits[k, 0] == -np.inf and limits[k, 1] == np.inf):
            out.append(None)
            continue
        # Wrapped angles are in (-pi, pi]: an open side ends at +-pi, the same set of poses.
        lower = -np.pi if limits[k, 0] == -np.inf else float(limits[k, 0])
        upper = np.pi if limits[k, 1] == np.inf else float(limits[k, 1])
        sign, offset = float(arm.joint_signs[k]), float(arm.joint_offsets[k])
        ends = sorted(sign * (v - offset) for v in (lower, upper))
        out.append((ends[0], ends[1]))
    return out


def _position_middles(arm: PlanarArm) -> np.ndarray:
    return np.array(
        [0.0 if lim is None else 0.5 * (lim[0] + lim[1]) for lim in _position_limits(arm)]
    )


# --- reading --------------------------------------------------------------------------------


def read_urdf(
    source: str | os.PathLike | bytes,
    base: str | None = None,
    tip: str | None = None,
    *,
    tolerance: float = TOLERANCE,
) -> PlanarArm:
    """The planar arm of the chain from ``base`` to ``tip`` in a URDF file or string.

    Parameters
    ----------
    source : str, path or bytes
        A URDF file name, or the XML itself (a string starting with ``<``, or bytes).
    base, tip : str or None
        Link names; default the root link, and the one leaf of a tree that does not branch.
    tolerance : float
        Axes within this many radians of parallel count as parallel; links shorter than this
        times the reach count as zero.

    Raises
    ------
    URDFError
        The file cannot be read, or the chain is not a planar arm (see the module's notes).
    ImportError
        yourdfpy is not installed (``pip install 'planarik[urdf]'``).
    """
    from .arm import PlanarArm

    robot = _load(source).robot
    chain, base, tip = _chain(robot, base, tip)
    frames = _frames(chain)
    revolute = [
        (joint, frame) for joint, frame in frames if joint.type in ("revolute", "continuous")
    ]
    if len(revolute) < 2:
        names = ", ".join(f"'{j.name}'" for j, _ in revolute) or "none"
        raise URDFError(
            f"the chain from '{base}' to '{tip}' has {len(revolute)} revolute joint(s) ({names}); "
            "a planar arm needs at least 2"
        )
    first = revolute[0][0]
    normal = _axis_of(*revolute[0])
    e1, e2 = _plane_basis(normal)
    z = np.cross(e1, e2)
    signs = []
    for k, (joint, frame) in enumerate(revolute):
        axis = _axis_of(joint, frame)
        off = math.asin(min(1.0, float(np.linalg.norm(np.cross(axis, z)))))
        if off > tolerance:
            raise _not_parallel(frames, revolute, k, z, off, first.name, tolerance)
        signs.append(1.0 if float(axis @ z) > 0 else -1.0)
    tip_frame = frames[-1][1]  # the tip link's frame: the last joint's, at zero position
    points = [np.array([frame[:3, 3] @ e1, frame[:3, 3] @ e2]) for _, frame in revolute]
    points.append(np.array([tip_frame[:3, 3] @ e1, tip_frame[:3, 3] @ e2]))
    steps = np.diff(np.array(points), axis=0)
    lengths = np.hypot(steps[:, 0], steps[:, 1])
    reach = float(lengths.sum())
    for k, length in enumerate(lengths):
        if not length > tolerance * reach:
            if k + 1 < len(revolute):
                name = revolute[k + 1][0].name
                what = f"joint '{name}' is on the axis of joint '{revolute[k][0].name}'"
            else:
                name = tip
                what = (
                    f"the tip link '{tip}' is on the axis of the last joint '{revolute[k][0].name}'"
                )
            raise URDFError(
                f"{what}: link {k + 1} has no length in the plane; planarik needs every link "
                "> 0 (pass tip= a link further along, or add a fixed tool link)",
                name,
            )
    directions = np.arctan2(steps[:, 1], steps[:, 0])
    offsets = _wrap(np.diff(directions, prepend=0.0))
    signs_array = np.array(signs)
    limits = _theta_limits(revolute, signs_array, offsets)
    height = float(tip_frame[:3, 3] @ z)
    return PlanarArm(
        lengths,
        limits,
        joint_offsets=offsets,
        joint_signs=signs_array,
        height=height,
        base_offset=points[0],
    )


def _load(source: Any):
    try:
        import yourdfpy
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("reading a URDF needs yourdfpy: pip install 'planarik[urdf]'") from exc
    if isinstance(source, bytes):
        handle: Any = io.BytesIO(source)
        what = "the URDF given"
    elif isinstance(source, str) and source.lstrip().startswith("<"):
        handle = io.BytesIO(source.encode("utf-8"))
        what = "the URDF given"
    elif isinstance(source, (str, os.PathLike)):
        path = Path(source)
        if not path.is_file():
            raise URDFError(
                f"URDF file {path} does not exist" if not path.exists() else f"{path} is not a file"
            )
        handle, what = str(path), f"URDF file {path}"
    else:
        raise InvalidInputError(
            f"source: expected a file name or the URDF's XML, got {type(source).__name__}"
        )
    try:
        urdf = yourdfpy.URDF.load(
            handle, build_scene_graph=False, load_meshes=False, build_collision_scene_graph=False
        )
    except Exception as exc:  # lxml, yourdfpy and value errors alike: the file is unreadable
        raise URDFError(
            f"{what} could not be read: {' '.join(str(exc).split()) or type(exc).__name__}"
        ) from None
    if urdf.robot is None:
        raise URDFError(f"{what} holds no robot")
    return urdf


def _chain(robot: Any, base: str | None, tip: str | None) -> tuple[list, str, str]:
    """The joints from ``base`` to ``tip``, in order; and the two link names."""
    links = {link.name for link in robot.links}
    parent_of: dict[str, Any] = {}
    children: dict[str, list] = {}
    for joint in robot.joints:
        for end in (joint.parent, joint.child):
            if end not in links:
                raise URDFError(
                    f"joint '{joint.name}' names link '{end}', which is not in the file", joint.name
                )
        if joint.child in parent_of:
            raise URDFError(
                f"link '{joint.child}' is the child of two joints "
                f"('{parent_of[joint.child].name}', '{joint.name}'): not a tree",
                joint.name,
            )
        parent_of[joint.child] = joint
        children.setdefault(joint.parent, []).append(joint)
    for name, role in ((base, "base"), (tip, "tip")):
        if name is not None and name not in links:
            raise URDFError(f"{role}: link '{name}' is not in the file", name)
    if base is None:
        roots = [link.name for link in robot.links if link.name not in parent_of]
        if len(roots) != 1:
            raise URDFError(f"the file has {len(roots)} root links ({roots}); pass base=")
        base = roots[0]
    if tip is None:
        chain, link = [], base
        while children.get(link):
            below = children[link]
            if len(below) > 1:
                names = ", ".join(f"'{j.name}'" for j in below)
                raise URDFError(
                    f"the tree branches at link '{link}' (joints {names}); pass tip= the end "
                    "effector's link",
                    below[0].name,
                )
            chain.append(below[0])
            link = below[0].child
            if len(chain) > len(robot.joints):  # pragma: no cover - a tree cannot loop
                raise URDFError("the joints form a loop")
        return chain, base, link
    chain, link = [], tip
    while link != base:
        joint = parent_of.get(link)
        if joint is None or len(chain) > len(robot.joints):
            raise URDFError(f"tip: link '{tip}' is not below base link '{base}'", tip)
        chain.append(joint)
        link = joint.parent
    return chain[::-1], base, tip


def _origin(joint) -> np.ndarray:
    return np.eye(4) if joint.origin is None else np.asarray(joint.origin, dtype=np.float64)


def _frames(chain):
    """``(joint, frame)`` for each joint of the chain: the joint's frame at zero position in
    the base frame (its parent link's frame times its origin). Refuses what planarik cannot
    model."""
    frames, transform = [], np.eye(4)
    for joint in chain:
        if joint.type not in ("revolute", "continuous", "fixed"):
            raise URDFError(
                f"joint '{joint.name}' is {joint.type}: a planar arm has revolute or continuous "
                "joints only (fixed joints fold into the links)",
                joint.name,
            )
        if joint.mimic is not None and joint.type != "fixed":
            raise URDFError(
                f"joint '{joint.name}' mimics joint '{joint.mimic.joint}': planarik's joints move "
                "independently",
                joint.name,
            )
        frames.append((joint, transform))
        transform = transform @ _origin(joint)
    # frames hold each joint's *parent* frame; make them the joint frames themselves
    return [(joint, parent @ _origin(joint)) for joint, parent in frames]


def _axis_of(joint, frame) -> np.ndarray:
    axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=np.float64)
    norm = float(np.linalg.norm(axis))
    if not (math.isfinite(norm) and norm > 0):
        raise URDFError(
            f"joint '{joint.name}' has axis {axis.tolist()}, which has no direction", joint.name
        )
    return frame[:3, :3] @ (axis / norm)


def _plane_basis(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The plane's x and y: the two base axes other than the one closest to ``normal``, in
    order, projected on the plane and made orthonormal."""
    drop = int(np.argmax(np.abs(normal)))
    first, second = (np.eye(3)[i] for i in range(3) if i != drop)
    e1 = first - (first @ normal) * normal
    e1 /= np.linalg.norm(e1)
    e2 = second - (second @ normal) * normal - (second @ e1) * e1
    e2 /= np.linalg.norm(e2)
    return e1, e2


def _not_parallel(frames, revolute, k, z, off, first, tolerance) -> URDFError:
    """The refusal of revolute joint ``k``, blaming the first origin since the previous revolute
    joint whose roll or pitch tilted the axes, or else the joint's own axis."""
    joint = revolute[k][0]
    previous = revolute[k - 1][0]
    start = next(i for i, (j, _) in enumerate(frames) if j is previous) + 1
    stop = next(i for i, (j, _) in enumerate(frames) if j is joint) + 1
    for candidate, frame in frames[start:stop]:
        before = (frame @ np.linalg.inv(_origin(candidate)))[:3, :3].T @ z
        after = frame[:3, :3].T @ z
        if float(np.linalg.norm(np.cross(before, after))) > tolerance:
            rpy = _rpy(_origin(candidate))
            return URDFError(
                f"joint '{candidate.name}': the rotation of its origin (rpy {_numbers(rpy)}) is "
                f"not about the plane's normal: it tilts the axis of joint '{joint.name}' "
                f"{off:.3g} rad out of parallel with the first joint's ('{first}'); planarik "
                f"needs parallel axes (tolerance {tolerance:g} rad)",
                candidate.name,
            )
    axis = np.asarray(joint.axis, dtype=np.float64)
    return URDFError(
        f"joint '{joint.name}': its axis ({_numbers(axis)}) is {off:.3g} rad from parallel to "
        f"the first joint's ('{first}'); planarik needs parallel axes "
        f"(tolerance {tolerance:g} rad)",
        joint.name,
    )


def _rpy(matrix: np.ndarray) -> np.ndarray:
    """URDF's roll, pitch, yaw of a rotation (``R = Rz(yaw) Ry(pitch) Rx(roll)``)."""
    r = matrix[:3, :3]
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    return np.array([math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])])


def _numbers(values) -> str:
    return " ".join(f"{float(v) + 0.0:.6g}" for v in values)  # + 0.0: no "-0"


def _theta_limits(revolute, signs: np.ndarray, offsets: np.ndarray) -> np.ndarray | None:
    rows, bounded = [], False
    for (joint, _), sign, offset in zip(revolute, signs, offsets):
        limit = joint.limit
        if joint.type == "continuous" or limit is None:
            rows.append((-np.inf, np.inf))
            continue
        lower = 0.0 if limit.lower is None else float(limit.lower)  # URDF's defaults
        upper = 0.0 if limit.upper is None else float(limit.upper)
        if not (math.isfinite(lower) and math.isfinite(upper)) or lower > upper:
            raise URDFError(
                f"joint '{joint.name}': limits [{lower}, {upper}] are not an interval", joint.name
            )
        if upper - lower >= 2 * np.pi:
            rows.append((-np.pi, np.pi))  # every angle: the whole circle
            bounded = True
            continue
        ends = sorted((sign * lower + offset, sign * upper + offset))
        shift = 2 * np.pi * math.floor((ends[0] + np.pi) / (2 * np.pi))  # lower end in [-pi, pi)
        rows.append((ends[0] - shift, ends[1] - shift))
        bounded = True
    return np.array(rows) if bounded else None


# --- writing --------------------------------------------------------------------------------


def write_urdf(arm: PlanarArm, path: str | os.PathLike, name: str = "planarik_arm") -> Path:
    """Write ``arm`` as a URDF file (see the module's notes for its layout); returns the path.

    The file appears complete or not at all.
    """
    if not isinstance(name, str) or not name:
        raise InvalidInputError(f"name: expected a non-empty string, got {name!r}")
    robot = ET.Element("robot", name=name)
    reach = float(np.sum(arm.lengths))
    radius = 0.02 * reach
    ET.SubElement(robot, "link", name="base_link")
    limits = _position_limits(arm)
    parent = "base_link"
    for k in range(arm.n):
        child = f"link{k + 1}"
        link = ET.SubElement(robot, "link", name=child)
        _link_visual(link, float(arm.lengths[k]), radius)
        limit = limits[k]
        joint = ET.SubElement(
            robot, "joint", name=f"joint{k + 1}", type="continuous" if limit is None else "revolute"
        )
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        if k == 0:
            xyz = (float(arm.base_offset[0]), float(arm.base_offset[1]), arm.height)
        else:
            xyz = (float(arm.lengths[k - 1]), 0.0, 0.0)
        ET.SubElement(
            joint, "origin", xyz=_exact(xyz), rpy=_exact((0.0, 0.0, arm.joint_offsets[k]))
        )
        ET.SubElement(joint, "axis", xyz=_exact((0.0, 0.0, arm.joint_signs[k])))
        if limit is not None:
            ET.SubElement(
                joint,
                "limit",
                lower=_exact(limit[:1]),
                upper=_exact(limit[1:]),
                effort="0",
                velocity="0",
            )
        parent = child
    ET.SubElement(robot, "link", name="tool")
    tool = ET.SubElement(robot, "joint", name="tool_joint", type="fixed")
    ET.SubElement(tool, "parent", link=parent)
    ET.SubElement(tool, "child", link="tool")
    ET.SubElement(tool, "origin", xyz=_exact((float(arm.lengths[-1]), 0.0, 0.0)), rpy="0 0 0")
    ET.indent(robot)
    text = ET.tostring(robot, encoding="unicode", xml_declaration=False)
    out = Path(path)
    with open_atomically(out) as handle:
        handle.write(b'<?xml version="1.0"?>\n' + text.encode("utf-8") + b"\n")
    return out


def _link_visual(link: ET.Element, length: float, radius: float) -> None:
    """A cylinder along the link, so that viewers show the arm (kinematics ignore it)."""
    visual = ET.SubElement(link, "visual")
    ET.SubElement(
        visual, "origin", xyz=_exact((length / 2, 0.0, 0.0)), rpy=_exact((0.0, math.pi / 2, 0.0))
    )
    geometry = ET.SubElement(visual, "geometry")
    ET.SubElement(geometry, "cylinder", radius=_exact((radius,)), length=_exact((length,)))


def _exact(values) -> str:
    """Numbers as URDF text that reads back to the same doubles (``repr``: shortest exact)."""
    return " ".join(repr(float(v)) for v in values)
