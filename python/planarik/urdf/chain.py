"""From a URDF's checked tree to its chain: the robot read by yourdfpy, the joints from
``base`` to ``tip`` and each joint's frame at the zero position, refusing joints planarik
cannot model."""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import URDFError, listed


def robot_of(root: Any, what: str) -> Any:
    """yourdfpy's robot of the tree that :func:`planarik.urdf.text.root_links` checked.

    ``URDF.load`` would parse the text again and, when that fails, parse it forgivingly; this is
    the rest of what it does with a parsed root. No scene graph: planarik needs the joints only.
    """
    try:
        import yourdfpy
        from lxml import etree
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("reading a URDF needs yourdfpy: pip install 'planarik[urdf]'") from exc
    etree.strip_tags(root, etree.Comment, etree.ProcessingInstruction)  # neither is a tag
    etree.cleanup_namespaces(root)
    try:
        return yourdfpy.URDF._parse_robot(xml_element=root)
    except Exception as exc:  # yourdfpy's and value errors alike: the file is unreadable
        raise URDFError(
            f"{what} could not be read: {' '.join(str(exc).split()) or type(exc).__name__}"
        ) from None


def chain_of(robot: Any, base: str, tip: str | None) -> tuple[list, str, str]:
    """The joints from ``base`` to ``tip``, in order; and the tip's name. The tree is checked
    (:func:`planarik.urdf.text.root_links`): every joint joins two links of the file, and every
    link is the child of one joint at most."""
    links = {link.name for link in robot.links}
    parent_of = {joint.child: joint for joint in robot.joints}
    children: dict[str, list] = {}
    for joint in robot.joints:
        children.setdefault(joint.parent, []).append(joint)
    for name, role in ((base, "base"), (tip, "tip")):
        if name is not None and name not in links:
            raise URDFError(f"{role}: link '{name}' is not in the file", name)
    if tip is None:
        chain, link = [], base
        while children.get(link):
            below = children[link]
            if len(below) > 1:
                names = listed([j.name for j in below])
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
