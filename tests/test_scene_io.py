"""planarik.scene_io: scenes from shapely geometries and GeoJSON files. Coordinates pass through
bit for bit (the expected rings are the input's, unclosed); every refusal names the geometry or
feature, its part and vertex; and the clearance of poses clear of every obstacle equals shapely's
own distance (GEOS), an independent reference."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

import planarik
from planarik.scene_io import from_geojson, from_shapely

shapely = pytest.importorskip("shapely", reason="shapely (the shapely extra) is not installed")
from shapely.geometry import (  # noqa: E402
    GeometryCollection,
    LineString,
    MultiPolygon,
    Point,
    Polygon,
    box,
)

# Coordinates that are not short decimals, so a conversion that rounds would show.
TRIANGLE = [(0.1, 0.2), (1.0 / 3.0, 0.2), (0.25, np.pi / 7)]
# An L, not convex, clockwise.
ELL = [(2.0, 0.0), (2.0, 1.5), (2.5, 1.5), (2.5, 0.5), (3.7, 0.5), (3.7, 0.0)]
SQUARE = [(-1.0, -3.0), (-0.5, -3.0), (-0.5, -2.5), (-1.0, -2.5)]
BOWTIE = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]  # edge 0-1 meets edge 2-3


def rings(scene):
    return [list(ring) for ring in scene.polygons]


def test_a_polygon_is_its_exterior_ring_unclosed_bit_for_bit():
    scene = from_shapely(Polygon(TRIANGLE))
    assert rings(scene) == [TRIANGLE] and scene.circles == ()
    assert rings(from_shapely([Polygon(ELL)])) == [ELL]  # not convex, clockwise: kept as given
    assert rings(from_shapely([Polygon(ELL[::-1])])) == [ELL[::-1]]


def test_multipolygons_and_collections_give_their_parts_in_order():
    scene = from_shapely([MultiPolygon([Polygon(TRIANGLE), Polygon(ELL)]), Polygon(SQUARE)])
    assert rings(scene) == [TRIANGLE, ELL, SQUARE]
    nested = GeometryCollection([Polygon(SQUARE), MultiPolygon([Polygon(ELL), Polygon(TRIANGLE)])])
    assert rings(from_shapely(nested)) == [SQUARE, ELL, TRIANGLE]


def test_a_buffered_point_is_the_polygon_shapely_holds():
    disc = Point(1.5, -0.5).buffer(0.75)
    polygon = rings(from_shapely(disc))[0]
    assert polygon == list(disc.exterior.coords)[:-1]
    assert len(polygon) == 64  # quad_segs=16 segments a quarter: a 64-gon, not the circle


def test_the_keywords_pass_through_and_circles_come_first():
    scene = from_shapely(
        Polygon(SQUARE),
        circles=[(0.5, 0.25, 0.125)],
        link_radius=[0.1, 0.2],
        clearance=0.05,
        self_collision=False,
    )
    expected = planarik.Scene(
        circles=[(0.5, 0.25, 0.125)],
        polygons=[SQUARE],
        link_radius=[0.1, 0.2],
        clearance=0.05,
        self_collision=False,
    )
    assert scene == expected


def nan_polygon():
    with warnings.catch_warnings():  # shapely warns of the NaN it is given
        warnings.simplefilter("ignore", RuntimeWarning)
        return Polygon([(0, 0), (1, 0), (1, 1), (np.nan, 1)])


@pytest.mark.parametrize(
    ("make", "kwargs", "arg", "index", "place"),
    [
        (
            lambda: [Polygon(SQUARE), nan_polygon()],
            {},
            "geometries",
            (1, 0, 3),
            "geometries[1], part 0, vertex 3: NaN",
        ),
        (
            lambda: [GeometryCollection([Polygon(SQUARE), Polygon([(0, 0), (1, 0), (0, np.inf)])])],
            {},
            "geometries",
            (0, 1, 2),
            "geometries[0], part 1, vertex 2: ",
        ),
        (
            lambda: [Polygon(SQUARE), MultiPolygon([Polygon(TRIANGLE), Polygon(BOWTIE)])],
            {},
            "geometries",
            (1, 1, 2),
            "geometries[1], part 1, vertex 2: ",
        ),
        (
            lambda: Polygon([(0, 0), (1, 0), (1, 0), (0, 1)]),
            {},
            "geometries",
            (0, 0, 1),
            "geometries[0], part 0, vertex 1: ",
        ),
        (
            lambda: shapely.from_wkt("POLYGON ((0 0, 1 0, 0 0))"),
            {},
            "geometries",
            (0, 0),
            "geometries[0], part 0: has 2 vertices",
        ),
        (
            lambda: [Polygon(SQUARE), box(0, 0, 4, 4).difference(box(1, 1, 2, 2))],
            {},
            "geometries",
            (1, 0),
            "geometries[1], part 0: has 1 hole(s)",
        ),
        (lambda: Point(0, 0), {}, "geometries", (0, 0), "geometries[0], part 0: a Point"),
        (
            lambda: GeometryCollection([MultiPolygon([box(0, 0, 1, 1)]), LineString(SQUARE)]),
            {},
            "geometries",
            (0, 1),
            "geometries[0], part 1: a LineString",
        ),
        (lambda: [Polygon(SQUARE), Polygon()], {}, "geometries", (1,), "geometries[1]: "),
        (lambda: [Polygon(SQUARE), SQUARE], {}, "geometries", (1,), "geometries[1]: a list"),
        (lambda: 3.5, {}, "geometries", None, "geometries: "),
        (
            lambda: Polygon([(0, 0, 1), (1, 0, 1), (0, 1, 1)]),
            {},
            "geometries",
            (0, 0),
            "geometries[0], part 0: has z coordinates",
        ),
        (lambda: [], {"circles": [(0, 0, 1), (1, 2, -0.5)]}, "circles", (1, 2), "circles: "),
        (lambda: [], {"circles": [(0, 0)]}, "circles", None, "circles: expected shape (k, 3)"),
        (lambda: [], {"link_radius": [0.1, -0.1]}, "link_radius", (1,), "link_radius: "),
        (lambda: [], {"clearance": -1.0}, "clearance", None, "clearance: "),
    ],
)
def test_bad_geometries_are_refused_naming_geometry_part_and_vertex(
    make, kwargs, arg, index, place
):
    with pytest.raises(planarik.InvalidInputError) as raised:
        from_shapely(make(), **kwargs)
    assert (raised.value.arg, raised.value.index) == (arg, index)
    assert place in str(raised.value)


def feature(geometry, **properties):
    return {"type": "Feature", "geometry": geometry, "properties": properties}


def polygon_json(*ring_lists):
    return {"type": "Polygon", "coordinates": [[list(v) for v in ring] for ring in ring_lists]}


def point_json(x, y):
    return {"type": "Point", "coordinates": [x, y]}


def closed(ring):
    return [*ring, ring[0]]


def write(tmp_path, document, name="scene.geojson"):
    path = tmp_path / name
    path.write_text(json.dumps(document), encoding="utf-8")
    return path


def test_a_feature_collection_gives_polygons_and_radius_points(tmp_path):
    collection = {
        "type": "FeatureCollection",
        "features": [
            feature(polygon_json(closed(TRIANGLE)), name="shelf"),
            feature(point_json(0.5, 0.25), radius=0.125),
            feature(
                {
                    "type": "MultiPolygon",
                    "coordinates": [
                        polygon_json(closed(ELL))["coordinates"],
                        polygon_json(closed(SQUARE))["coordinates"],
                    ],
                }
            ),
            feature(point_json(-1.25, 3.0), radius=0),
        ],
    }
    scene = from_geojson(write(tmp_path, collection), circles=[(9.0, 9.0, 1.0)], clearance=0.5)
    assert scene.circles == ((9.0, 9.0, 1.0), (0.5, 0.25, 0.125), (-1.25, 3.0, 0.0))
    assert rings(scene) == [TRIANGLE, ELL, SQUARE] and scene.clearance == 0.5


def test_a_bare_geometry_or_a_lone_feature(tmp_path):
    bare = {"type": "GeometryCollection", "geometries": [polygon_json(closed(ELL))]}
    assert rings(from_geojson(write(tmp_path, bare))) == [ELL]
    lone = feature(polygon_json(closed(SQUARE)))
    assert rings(from_geojson(str(write(tmp_path, lone, "lone.json")))) == [SQUARE]


def collection(*features):
    return {"type": "FeatureCollection", "features": [feature(polygon_json(SQUARE)), *features]}


@pytest.mark.parametrize(
    ("document", "index", "place"),
    [
        (collection(feature(point_json(0, 0))), (1, 2), "features[1], radius: "),
        (collection(feature(point_json(0, 0), radius="1")), (1, 2), "features[1], radius: "),
        (collection(feature(point_json(0, 0), radius=True)), (1, 2), "features[1], radius: "),
        (collection(feature(point_json(0, 0), radius=-0.5)), (1, 2), "features[1], radius: -0.5"),
        (collection(feature(point_json(0, 0), radius=float("nan"))), (1, 2), "radius: NaN"),
        (collection(feature(point_json(float("inf"), 0), radius=1)), (1, 0), "features[1], x: "),
        (collection(feature(point_json(0, 0), radius=10**400)), (1, 2), "radius: inf"),
        (collection(feature({"type": "Point", "coordinates": [0, 0, 1]}, radius=1)), (1,), "z "),
        (point_json(1.0, 2.0), (0, 2), "features[0], radius: "),
        (collection(feature({"type": "Point", "coordinates": []}, radius=1)), (1,), "is empty"),
        (
            collection(
                feature(polygon_json(closed(ELL), closed([(2.1, 0.1), (2.2, 0.1), (2.1, 0.3)])))
            ),
            (1, 0),
            "features[1], part 0: has 1 hole(s)",
        ),
        (collection(feature(polygon_json(BOWTIE))), (1, 0, 2), "features[1], part 0, vertex 2: "),
        (collection(feature(polygon_json([(0, 0), (1, 0)]))), (1,), "features[1]: cannot be read"),
        (collection(feature({"type": "Circle", "coordinates": [0, 0]})), (1,), "cannot be read"),
        (collection(feature(None)), (1,), "features[1]: has no geometry"),
        (collection(polygon_json(SQUARE)), (1,), "features[1]: not a GeoJSON Feature"),
        (
            collection(feature({"type": "MultiPoint", "coordinates": [[0, 0], [1, 1]]}, radius=1)),
            (1, 0),
            "features[1], part 0: a Point is not an obstacle",
        ),
    ],
)
def test_bad_features_are_refused_naming_feature_part_and_vertex(tmp_path, document, index, place):
    with pytest.raises(planarik.InvalidInputError) as raised:
        from_geojson(write(tmp_path, document))
    assert (raised.value.arg, raised.value.index) == ("features", index)
    assert place in str(raised.value)


@pytest.mark.parametrize(
    "text",
    [
        "{not json",
        json.dumps({"type": "Topology", "objects": {}}),
        json.dumps({"type": "FeatureCollection"}),
        json.dumps([polygon_json(SQUARE)]),
    ],
)
def test_a_file_that_is_not_geojson_is_refused(tmp_path, text):
    path = tmp_path / "bad.geojson"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(planarik.InvalidInputError, match="bad.geojson") as raised:
        from_geojson(path)
    assert (raised.value.arg, raised.value.index) == ("path", None)


def joint_points(lengths, q):
    """Joint points of link angles q (each link's angle from the x-axis), base at the origin."""
    steps = np.stack([lengths * np.cos(q), lengths * np.sin(q)], axis=-1)
    return np.concatenate([[(0.0, 0.0)], np.cumsum(steps, axis=0)])


def test_clearance_equals_shapelys_distance_for_poses_clear_of_every_obstacle(tmp_path):
    lengths = np.array([1.2, 0.9, 0.7])
    polygons = [Polygon(ELL), Polygon(SQUARE), Point(-1.5, 1.0).buffer(0.4)]
    circles = [(0.5, 2.0, 0.3), (-2.0, -1.0, 0.5)]
    document = {
        "type": "FeatureCollection",
        "features": [feature(point_json(x, y), radius=r) for x, y, r in circles]
        + [feature(shapely.geometry.mapping(p)) for p in polygons],
    }
    scene = from_geojson(write(tmp_path, document), self_collision=False)
    rng = np.random.default_rng(7)
    checked = 0
    for q in rng.uniform(-np.pi, np.pi, (400, 3)):
        points = joint_points(lengths, q)
        segments = [LineString(points[k : k + 2]) for k in range(3)]
        # Obstacles as the scene numbers them: circles first, then the polygons.
        expected = [
            [s.distance(Point(x, y)) - r for x, y, r in circles] + [s.distance(p) for p in polygons]
            for s in segments
        ]
        if min(map(min, expected)) < 1e-3:
            continue  # touching or inside: shapely's distance is 0 there, not minus the depth
        got = planarik.clearance(lengths, q, scene)
        nearest = min(map(min, expected))
        assert abs(float(got.distance) - nearest) <= 1e-12
        # The link and obstacle named are a nearest pair (two links tie where their joint is
        # the nearest point, so which one is named is the core's rounding's to decide).
        assert int(got.kind) == planarik.KIND_OBSTACLE
        assert abs(expected[int(got.link)][int(got.other)] - nearest) <= 1e-12
        checked += 1
    assert checked >= 100


def test_without_shapely_the_error_says_what_to_install(monkeypatch, tmp_path):
    path = write(tmp_path, polygon_json(closed(SQUARE)))
    monkeypatch.setitem(sys.modules, "shapely", None)  # import shapely now raises ImportError
    for call in (lambda: from_shapely([]), lambda: from_geojson(path)):
        with pytest.raises(ImportError, match=r"pip install 'planarik\[shapely\]'"):
            call()


def test_importing_planarik_does_not_import_shapely():
    code = "import sys, planarik, planarik.scene_io; print('shapely' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
