"""compare(scene=) and ``planarik plan --scene``: every seeding planned in the scene, "graph"
among the defaults, and the summary's collision rows checked against the plans themselves and
against exact distances (tests/exact_segments.py); the flags' refusals; the Scene classmethods
that read shapely geometries and GeoJSON files."""

from __future__ import annotations

import json

import mpmath
import numpy as np
import pytest
from exact_segments import scene_distance
from markdown_table import table

import planarik
from planarik.cli import main
from planarik.compare import compare

mpmath.mp.dps = 40
LENGTHS = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
Q0 = np.radians([150, 90, 80, 60, 40])
PATH = planarik.paths.slope_line(planarik.PlanarArm(LENGTHS).end_effector(Q0), -1.0, 3.0, 40)
# A circle across link 3 of the plain plan (it crosses it) and a box off to the side.
SCENE = planarik.Scene(
    circles=[[-2.3, 8.3, 0.3]],
    polygons=[[[-7.0, 3.0], [-5.0, 3.0], [-5.0, 5.0], [-7.0, 5.0]]],
    link_radius=0.1,
    clearance=0.05,
)
PAPER = ["plan", "--lengths", "4,3.5,3,2.5,2", "--q0-deg", "150,90,80,60,40"]
LINE = [*PAPER, "--slope", "-1", "--target-x", "3", "--steps", "40"]


def test_the_plain_sweep_collides_on_this_path():
    plan = planarik.PlanarArm(LENGTHS).plan(Q0, PATH)
    gaps = [scene_distance(LENGTHS, q, SCENE)[0] for q in plan.link_angles]
    assert min(gaps) < SCENE.clearance


def test_compare_plans_every_seeding_in_the_scene_and_counts_what_it_hits():
    comparison = compare(LENGTHS, Q0, PATH, scene=SCENE)
    assert list(comparison.summary) == ["initial", "previous", "graph"]
    for label, plan in comparison.plans.items():
        row = comparison.summary[label]
        assert plan.scene == SCENE
        assert row.collisions == int(np.count_nonzero(plan.status == planarik.STATUS_COLLISION))
        assert row.uncertified == int(np.count_nonzero(~plan.transition_clear))
        exact = min(scene_distance(LENGTHS, q, SCENE)[0] for q in plan.link_angles)
        assert abs(row.min_clearance - float(exact - SCENE.clearance)) <= 1e-12
        clear = plan.status == planarik.STATUS_SOLVED
        for q in plan.link_angles[clear]:
            assert scene_distance(LENGTHS, q, SCENE)[0] >= SCENE.clearance - 1e-12
    # The path forces link 3 round the circle: every seeding has one move it cannot certify
    # (measured); the graph's plan is never worse off than continuation's.
    graph, previous = comparison.summary["graph"], comparison.summary["previous"]
    assert graph.uncertified <= previous.uncertified
    assert graph.min_clearance >= 0.0
    text = comparison.summary.to_markdown()
    assert "points with no pose clear of the scene (status 4)" in text
    assert "transitions not certified clear" in text


def test_without_a_scene_the_comparison_is_unchanged():
    plain = compare(LENGTHS, Q0, PATH)
    assert list(plain.summary) == ["initial", "previous"]
    assert plain.summary["initial"].collisions is None
    assert "status 4" not in plain.summary.to_markdown()


@pytest.fixture
def geojson(tmp_path):
    features = [
        {
            "type": "Feature",
            "properties": {"radius": 0.3},
            "geometry": {"type": "Point", "coordinates": [-2.3, 8.3]},
        },
        {
            "type": "Feature",
            "properties": {},
            "geometry": {
                "type": "Polygon",
                "coordinates": [[[-7.0, 3.0], [-5.0, 3.0], [-5.0, 5.0], [-7.0, 5.0], [-7.0, 3.0]]],
            },
        },
    ]
    path = tmp_path / "scene.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    return path


def test_the_scene_classmethods_read_shapely_and_geojson(geojson):
    shapely = pytest.importorskip("shapely", reason="shapely (the shapely extra) is not installed")
    read = planarik.Scene.from_geojson(geojson, link_radius=0.1, clearance=0.05)
    assert read == SCENE
    box = shapely.Polygon([(-7.0, 3.0), (-5.0, 3.0), (-5.0, 5.0), (-7.0, 5.0)])
    built = planarik.Scene.from_shapely(
        [box], circles=[[-2.3, 8.3, 0.3]], link_radius=0.1, clearance=0.05
    )
    assert built == SCENE


def test_plan_with_a_scene_prints_the_collision_rows(geojson, capsys):
    pytest.importorskip("shapely", reason="shapely (the shapely extra) is not installed")
    argv = [*LINE, "--scene", str(geojson), "--link-radius", "0.1", "--clearance", "0.05"]
    assert main(argv) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["initial", "previous", "graph"]
    expected = compare(LENGTHS, Q0, PATH, scene=SCENE).summary
    for label, cells in zip(columns, zip(*rows.values())):
        cell = dict(zip(rows, cells))
        assert cell["points with no pose clear of the scene (status 4)"] == str(
            expected[label].collisions
        )
        assert cell["transitions not certified clear"] == str(expected[label].uncertified)


def test_plan_seeding_graph_alone(geojson, capsys):
    pytest.importorskip("shapely", reason="shapely (the shapely extra) is not installed")
    assert main([*LINE, "--scene", str(geojson), "--seeding", "graph"]) == 0
    columns, _ = table(capsys.readouterr().out)
    assert columns == ["graph"]


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--seeding", "graph"], "--seeding graph needs --scene"),
        (["--link-radius", "0.1"], "--link-radius and --clearance need --scene"),
        (["--clearance", "0.1"], "--link-radius and --clearance need --scene"),
    ],
)
def test_scene_flags_that_need_a_scene_are_refused(extra, message, capsys):
    assert main([*LINE, *extra]) != 0
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_bad_scene_file_is_refused_naming_the_flag(tmp_path, capsys):
    pytest.importorskip("shapely", reason="shapely (the shapely extra) is not installed")
    bad = tmp_path / "bad.geojson"
    bad.write_text(
        '{"type": "FeatureCollection", "features": [{"type": "Feature", '
        '"properties": {}, "geometry": {"type": "Point", "coordinates": [1, 2]}}]}'
    )
    assert main([*LINE, "--scene", str(bad)]) != 0
    err = capsys.readouterr().err
    assert f"--scene {bad}" in err and "Traceback" not in err
