"""The URDF's text, parsed strictly and checked before yourdfpy sees it.

yourdfpy, when lxml's strict parse fails, logs "Using different parsing approach." and parses
again with ``recover=True``, which reads trailing garbage, unclosed tags and 100,000-deep nesting
as some robot; it also expands entities. Here the file is parsed once, strictly, without
entities, DTDs or the network (a DOCTYPE is refused), and its tree is checked for what yourdfpy
takes on trust: one ``<robot>`` root with a name, unique link and joint names, joints naming
links that exist, origins and axes of three finite numbers, a tree. The checked tree is what
yourdfpy then reads (:func:`planarik.urdf.chain.robot_of`): it has no text to fall back on.
"""

from __future__ import annotations

import io
import math
import os
import re
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError
from .errors import URDFError, listed


def parse(source: Any) -> tuple[Any, str]:
    """The root element of the URDF in ``source`` (a file name, or its XML as text or bytes),
    and how messages name the file."""
    try:
        from lxml import etree  # yourdfpy's own parser, installed with it
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("reading a URDF needs yourdfpy: pip install 'planarik[urdf]'") from exc
    handle, what = _opened(source)
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        huge_tree=False,  # libxml2's limits: depth 256, text nodes of 10 MB
        remove_blank_text=True,  # as yourdfpy parses
    )
    try:
        tree = etree.parse(handle, parser)
    except etree.XMLSyntaxError as exc:
        reason = " ".join(str(exc.msg).split())  # libxml2's messages may hold a newline
        raise URDFError(f"{what} is not well-formed XML: {reason}") from None
    except OSError as exc:
        raise URDFError(f"{what} could not be read: {exc}") from None
    dtd = tree.docinfo.internalDTD
    if dtd is not None or tree.docinfo.doctype:
        # libxml2 substitutes entities in attributes even with resolve_entities=False, and
        # lxml's get() returns a DTD's attribute defaults: refused, even when harmless.
        entities = [] if dtd is None else [entity.name for entity in dtd.iterentities()]
        declaring = f" declaring entities ({listed(entities)})" if entities else ""
        raise URDFError(
            f"{what} has a DOCTYPE{declaring}: planarik reads URDF without DTDs (their entities "
            "can expand without bound or read other files, their defaults are not in the file)"
        )
    return tree.getroot(), what


def _opened(source: Any) -> tuple[Any, str]:
    if isinstance(source, bytes):
        return io.BytesIO(source), "the URDF given"
    if isinstance(source, str) and source.lstrip("\ufeff \t\r\n").startswith("<"):
        return io.BytesIO(source.encode("utf-8")), "the URDF given"
    if isinstance(source, (str, os.PathLike)):
        path = Path(source)
        name = _shown(str(path))
        try:
            is_file, exists = path.is_file(), path.exists()
        except OSError as exc:  # a name no file system takes (too long, say)
            raise URDFError(f"URDF file {name} cannot be opened: {exc.strerror}") from None
        if not is_file:
            raise URDFError(
                f"URDF file {name} does not exist" if not exists else f"{name} is not a file"
            )
        return str(path), f"URDF file {name}"
    raise InvalidInputError(
        f"source: expected a file name or the URDF's XML, got {type(source).__name__}"
    )


def _shown(name: str) -> str:
    """A file name for a message: in full if short, else its start (a text that is not XML,
    taken for a file name, must not fill the message)."""
    if len(name) <= 80 and "\n" not in name:
        return name
    return f"{name[:60]!r}... ({len(name)} characters)"


def root_links(root: Any) -> list[str]:
    """Checks the tree under ``root`` (see the module's notes); returns the links that are no
    joint's child, in the file's order."""
    if root.tag != "robot":
        raise URDFError(f"the root element is <{root.tag}>, not <robot>")
    if root.get("name") is None:
        raise URDFError("the <robot> has no name")
    links = _named(root, "link")
    parent_of: dict[str, str] = {}
    for name, joint in _named(root, "joint").items():
        for end in ("parent", "child"):
            element = joint.find(end)
            link = None if element is None else element.get("link")
            if link is None:
                raise URDFError(f"joint '{name}' has no <{end} link=...>", name)
            if link not in links:
                raise URDFError(
                    f"joint '{name}' names link '{link}', which is not in the file", name
                )
        child = joint.find("child").get("link")
        if child in parent_of:
            raise URDFError(
                f"link '{child}' is the child of two joints ('{parent_of[child]}', '{name}'): "
                "not a tree",
                name,
            )
        parent_of[child] = name
        for element, attribute in (("origin", "xyz"), ("origin", "rpy"), ("axis", "xyz")):
            _refuse_non_finite(joint, element, attribute, name)
    return [link for link in links if link not in parent_of]


def the_root(roots: list[str]) -> str:
    """The one root link, which is the default base."""
    if len(roots) != 1:
        raise URDFError(f"the file has {len(roots):,} root links ({listed(roots)}); pass base=")
    return roots[0]


def _named(root: Any, tag: str) -> dict[str, Any]:
    """The ``<tag>`` children of ``root`` by name, refusing one without a name or a name twice."""
    named: dict[str, Any] = {}
    for element in root.iterfind(tag):
        name = element.get("name")
        if name is None:
            raise URDFError(f"the <{tag}> on line {element.sourceline} has no name")
        if name in named:
            lines = f"lines {named[name].sourceline} and {element.sourceline}"
            raise URDFError(f"two <{tag}> elements are named '{name}' ({lines})", name)
        named[name] = element
    return named


# XML's white space and a decimal number as written in C or XML Schema: Python's float() also
# reads "1_0", other scripts' digits and "infinity", which no other URDF reader would.
_SPACES = re.compile(r"[ \t\r\n]+")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def _refuse_non_finite(joint: Any, tag: str, attribute: str, name: str) -> None:
    element = joint.find(tag)
    text = None if element is None else element.get(attribute)
    if text is None:
        return  # URDF's defaults: a zero origin, the x axis
    words = _SPACES.split(text.strip(" \t\r\n"))
    numbers = [float(word) for word in words if _NUMBER.fullmatch(word)]
    if len(numbers) != 3 or len(words) != 3 or not all(math.isfinite(x) for x in numbers):
        raise URDFError(
            f"joint '{name}': its {tag}'s {attribute} '{text}' is not 3 finite numbers", name
        )
