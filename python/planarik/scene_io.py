"""A :class:`planarik.Scene` from shapely geometries (:func:`from_shapely`) or a GeoJSON file
(:func:`from_geojson`); both need shapely (``pip install 'planarik[shapely]'``), imported on the
first call, not with planarik.

Coordinates pass through unchanged, in the arm's units (no projection, no rounding): a Polygon
becomes one scene polygon, its exterior ring without the closing vertex shapely repeats; a
MultiPolygon or GeometryCollection becomes its parts, in order. The Scene then checks every ring
(finite, at least 3 vertices, simple), as it checks its own polygons.

Errors. Every bad input raises :class:`planarik.InvalidInputError` (or its subclass
:class:`planarik.ShapeError`) with ``err.arg`` the argument it is in and ``err.index`` where:

- ``arg="geometries"`` (``"features"`` for a GeoJSON file's features, counted from 0; a lone
  Feature or a bare geometry is feature 0): ``index=(g,)`` for a geometry refused as a whole
  (not a shapely geometry, or empty); ``(g, part)`` for a part (a Polygon is its own part 0; the
  parts of a collection are counted depth-first, nested collections flattened): a Point or
  LineString, an empty part, z coordinates, holes, too few vertices; ``(g, part, vertex)`` for a
  vertex of the exterior ring (numbered as shapely numbers its coordinates): NaN or inf, a
  repeated vertex, a ring that meets or folds back on itself. The message says the same,
  e.g. ``geometries[3], part 1, vertex 5: ...``.
- A GeoJSON Point feature's circle: ``arg="features"``, ``index=(f, c)`` with ``c`` its entry in
  the row ``(x, y, radius)``; ``(f,)`` for the feature as a whole.
- ``arg="path"``: the file is not JSON, or not GeoJSON (a missing file raises the builtin
  ``FileNotFoundError``).
- ``arg="circles"`` ``index=(k, c)``, ``"link_radius"``, ``"clearance"``: the Scene's own checks
  of these keywords, under their names here.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InvalidInputError
from .scene import Scene

__all__ = ["from_geojson", "from_shapely"]

#: The names of a circle's entries, its row ``(x, y, r)``.
_CIRCLE_ENTRIES = ("x", "y", "radius")


def from_shapely(
    geometries: Any,
    *,
    circles: Any = (),
    link_radius: Any = 0.0,
    clearance: float = 0.0,
    self_collision: bool = True,
) -> Scene:
    """The :class:`planarik.Scene` of shapely polygons, and of ``circles``.

    Parameters
    ----------
    geometries : shapely geometry or sequence of them
        Polygons, MultiPolygons and GeometryCollections of polygons. Each Polygon is one scene
        polygon: its exterior ring, unclosed, vertex for vertex. A buffered Point
        (``Point(x, y).buffer(r)``) is a Polygon like any other: the polygon shapely holds
        (64 vertices on the circle by default), kept as it is; give the row ``(x, y, r)`` in
        ``circles`` for the circle itself. A Point, a LineString, an empty geometry and a
        polygon with holes are refused: a polygon with holes is not a simple polygon, so split it
        into simple ones first (for one, ``shapely.ops.split`` along a line through each hole).
        Z coordinates are refused too (``shapely.force_2d`` drops them).
    circles, link_radius, clearance, self_collision
        As :class:`planarik.Scene`'s. The circles are the scene's first obstacles, then the
        polygons in the order of ``geometries`` and their parts.

    Raises
    ------
    InvalidInputError
        A bad geometry, naming it and its part and vertex (see :mod:`planarik.scene_io`).
    ImportError
        shapely is not installed.
    """
    shapely = _shapely()
    obstacles = _Obstacles.of_circles(circles)
    if isinstance(geometries, shapely.Geometry):
        geometries = [geometries]
    try:
        listed = list(geometries)
    except TypeError:
        raise InvalidInputError(
            f"geometries: expected a shapely geometry or a sequence of them, "
            f"got {type(geometries).__name__}",
            "geometries",
        ) from None
    for g, geometry in enumerate(listed):
        obstacles.add_polygons("geometries", g, geometry)
    return obstacles.scene(link_radius, clearance, self_collision)


def from_geojson(
    path: str | os.PathLike,
    *,
    circles: Any = (),
    link_radius: Any = 0.0,
    clearance: float = 0.0,
    self_collision: bool = True,
) -> Scene:
    """The :class:`planarik.Scene` of a GeoJSON file: a FeatureCollection, a Feature or a bare
    geometry.

    Each feature's geometry goes as in :func:`from_shapely` (Polygons, MultiPolygons,
    GeometryCollections of polygons), except a Point: a Point feature is a circle, centred on the
    point, of the radius its ``properties.radius`` holds (a number >= 0, in the coordinates'
    units; GeoJSON has no circles, so this is planarik's convention). A Point without one, and a
    bare Point geometry (it has no properties), are refused. Other properties are ignored.

    The circles are the scene's first obstacles: those of ``circles``, then the Point features in
    file order; then the polygons in file order. The keywords are :func:`from_shapely`'s.

    Raises
    ------
    InvalidInputError
        A bad feature, naming it and its part and vertex (see :mod:`planarik.scene_io`); a file
        that is not GeoJSON (``err.arg == "path"``).
    ImportError
        shapely is not installed.
    """
    _shapely()
    obstacles = _Obstacles.of_circles(circles)
    for f, feature in enumerate(_features(path, _read_json(path))):
        geometry = _geometry(f, feature)
        if geometry.geom_type == "Point":
            properties = feature.get("properties")
            radius = properties.get("radius") if isinstance(properties, dict) else None
            obstacles.add_circle(f, geometry, radius)
        else:
            obstacles.add_polygons("features", f, geometry)
    return obstacles.scene(link_radius, clearance, self_collision)


def _shapely() -> Any:
    try:
        import shapely
    except ImportError as exc:
        raise ImportError(
            "a scene from shapely geometries or GeoJSON needs shapely: "
            "pip install 'planarik[shapely]'"
        ) from exc
    return shapely


@dataclass(frozen=True)
class _Origin:
    """Where one of the scene's obstacles came from, to name it in an error."""

    arg: str  # "geometries", "features" or "circles"
    index: tuple[int, ...]  # its index there: (g, part), (f,) or (k,)
    place: str  # how a message names it: "geometries[3], part 1"
    entry: Callable[[int], str]  # how a message names its entry i: "vertex 5", "radius"


def _vertex(v: int) -> str:
    return f"vertex {v}"


def _circle_entry(c: int) -> str:
    return _CIRCLE_ENTRIES[c]


@dataclass
class _Obstacles:
    """The circles and polygons of a scene being built, each with its origin."""

    circles: list[tuple[float, float, float]] = field(default_factory=list)
    circle_origins: list[_Origin] = field(default_factory=list)
    polygons: list[np.ndarray] = field(default_factory=list)
    polygon_origins: list[_Origin] = field(default_factory=list)

    @classmethod
    def of_circles(cls, circles: Any) -> _Obstacles:
        """The ``circles`` keyword's rows, checked by the Scene (shape, finite, radius >= 0) as
        it checks the whole scene, and its errors named by the keyword."""
        try:
            rows = list(Scene(circles=circles).circles)
        except InvalidInputError as err:
            raise _renamed(err, {}) from None
        origins = [
            _Origin("circles", (k,), f"circles[{k}]", _circle_entry) for k in range(len(rows))
        ]
        return cls(rows, origins)

    def add_circle(self, f: int, point: Any, radius: Any) -> None:
        """The circle of GeoJSON Point feature ``f``: the point, and ``radius`` from its
        properties (the Scene checks that it is finite and >= 0)."""
        place = f"features[{f}]"
        if point.is_empty or point.has_z:
            why = "is empty" if point.is_empty else "has z coordinates; a scene is planar"
            raise InvalidInputError(f"{place}: the Point {why}", "features", (f,), point.wkt)
        if isinstance(radius, bool) or not isinstance(radius, (int, float)):
            raise InvalidInputError(
                f"{place}, radius: a Point feature is a circle, and needs a number >= 0 in "
                f"properties.radius; got {radius!r}",
                "features",
                (f, 2),
                radius,
            )
        try:
            radius = float(radius)
        except OverflowError:  # an integer beyond a float's range: inf, which the Scene refuses
            radius = math.inf
        self.circles.append((point.x, point.y, radius))
        self.circle_origins.append(_Origin("features", (f,), place, _circle_entry))

    def add_polygons(self, arg: str, i: int, geometry: Any) -> None:
        """The exterior rings of geometry ``i`` of ``arg``, each from one of its parts."""
        shapely = _shapely()
        place = f"{arg}[{i}]"
        if not isinstance(geometry, shapely.Geometry):
            what = type(geometry).__name__
            raise InvalidInputError(f"{place}: a {what} is not a shapely geometry", arg, (i,))
        if geometry.is_empty:
            raise InvalidInputError(f"{place}: the geometry is empty", arg, (i,), geometry.wkt)
        for part, piece in enumerate(_parts(geometry)):
            where = f"{place}, part {part}"
            why = _not_simple_polygon(piece)
            if why is not None:
                raise InvalidInputError(f"{where}: {why}", arg, (i, part), piece.geom_type)
            self.polygons.append(np.asarray(piece.exterior.coords)[:-1])  # unclosed
            self.polygon_origins.append(_Origin(arg, (i, part), where, _vertex))

    def scene(self, link_radius: Any, clearance: float, self_collision: bool) -> Scene:
        """The Scene, its errors about an obstacle named by where the obstacle came from."""
        try:
            return Scene(
                circles=np.array(self.circles, dtype=float).reshape(-1, 3),
                polygons=self.polygons,
                link_radius=link_radius,
                clearance=clearance,
                self_collision=self_collision,
            )
        except InvalidInputError as err:
            origins = {"circles": self.circle_origins, "polygons": self.polygon_origins}
            raise _renamed(err, origins) from None


def _parts(geometry: Any) -> Iterator[Any]:
    """The simple geometries of ``geometry``, depth-first: itself if it is one."""
    members = getattr(geometry, "geoms", None)  # multi-part geometries and collections
    if members is None:
        yield geometry
        return
    for member in members:
        yield from _parts(member)


def _not_simple_polygon(piece: Any) -> str | None:
    """Why ``piece`` cannot be a scene polygon, or None (its ring is the Scene's to check)."""
    if piece.geom_type != "Polygon":
        return (
            f"a {piece.geom_type} is not an obstacle: a scene holds Polygons "
            "(a buffered Point is one) and circles"
        )
    if piece.is_empty:
        return "the Polygon is empty"
    if piece.has_z:
        return "has z coordinates; a scene is planar (shapely.force_2d drops them)"
    if piece.interiors:
        return (
            f"has {len(piece.interiors)} hole(s): a polygon with holes is not a simple polygon; "
            "split it into simple polygons first (for one, shapely.ops.split along a line "
            "through each hole)"
        )
    return None


def _renamed(err: InvalidInputError, origins: dict[str, list[_Origin]]) -> InvalidInputError:
    """The Scene's error ``err`` about ``scene.<field>``, about the argument it came from: an
    obstacle's origin (in ``origins``, by field), or the keyword of the same name."""
    field_name = (err.arg or "").removeprefix("scene.")
    if field_name not in origins or err.index is None:
        message = str(err).removeprefix("scene.")
        return type(err)(message, field_name, err.index, err.value)
    origin = origins[field_name][err.index[0]]
    entries = err.index[1:]
    place = origin.place + "".join(f", {origin.entry(e)}" for e in entries)
    # The Scene's reason without its own "scene.polygons: entry [p, v]: " in front.
    own = f"{err.arg}: entry [{', '.join(map(str, err.index))}]: "
    reason = str(err).removeprefix(own)
    return type(err)(f"{place}: {reason}", origin.arg, origin.index + entries, err.value)


def _read_json(path: str | os.PathLike) -> Any:
    with open(path, encoding="utf-8") as file:
        try:
            return json.load(file)
        except ValueError as err:  # not JSON, or not UTF-8
            raise InvalidInputError(
                f"path: {os.fspath(path)!r} is not JSON: {err}", "path"
            ) from None


_GEOMETRY_TYPES = frozenset(
    "Point MultiPoint LineString MultiLineString Polygon MultiPolygon GeometryCollection".split()
)


def _features(path: str | os.PathLike, document: Any) -> list[Any]:
    """The features of a GeoJSON document: a FeatureCollection's, a Feature, or a bare geometry
    as a feature without properties."""
    kind = document.get("type") if isinstance(document, dict) else None
    if kind == "FeatureCollection" and isinstance(document.get("features"), list):
        return document["features"]
    if kind == "Feature":
        return [document]
    if kind in _GEOMETRY_TYPES:
        return [{"type": "Feature", "geometry": document, "properties": None}]
    raise InvalidInputError(
        f"path: {os.fspath(path)!r} is not GeoJSON: expected a FeatureCollection (with a list "
        f"of features), a Feature or a geometry, got type {kind!r}",
        "path",
        None,
        kind,
    )


def _geometry(f: int, feature: Any) -> Any:
    """Feature ``f``'s geometry, read by ``shapely.geometry.shape``."""
    import shapely.errors
    from shapely.geometry import shape

    place = f"features[{f}]"
    if not isinstance(feature, dict) or feature.get("type") != "Feature":
        raise InvalidInputError(f"{place}: not a GeoJSON Feature", "features", (f,))
    geometry = feature.get("geometry")
    if not isinstance(geometry, dict) or not isinstance(geometry.get("type"), str):
        raise InvalidInputError(f"{place}: has no geometry", "features", (f,), geometry)
    try:
        with warnings.catch_warnings():
            # shapely warns of NaN coordinates; the Scene refuses them naming the vertex.
            warnings.simplefilter("ignore", RuntimeWarning)
            return shape(geometry)
    except (shapely.errors.ShapelyError, KeyError, TypeError, ValueError) as err:
        raise InvalidInputError(
            f"{place}: cannot be read as a geometry: {err}", "features", (f,), geometry
        ) from None
