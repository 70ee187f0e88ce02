"""From a URDF to its chain: the file loaded with yourdfpy, the joints from ``base`` to ``tip``
and each joint's frame at the zero position, refusing joints planarik cannot model."""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from .errors import URDFError


def load(source: Any):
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


def chain_of(robot: Any, base: str | None, tip: str | None) -> tuple[list, str, str]:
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


def origin(joint) -> np.ndarray:
    return np.eye(4) if joint.origin is None else np.asarray(joint.origin, dtype=np.float64)


def joint_frames(chain):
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
        transform = transform @ origin(joint)
    # frames hold each joint's *parent* frame; make them the joint frames themselves
    return [(joint, parent @ origin(joint)) for joint, parent in frames]
