//! Distances on cases whose answers are known exactly, and the refusals of bad scenes.

use super::distance::{segment_circle, segment_polygon, segment_segment};
use super::*;

const SQUARE: [Pt; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];

#[test]
fn segments_crossing_parallel_touching_collinear_and_points() {
    // Crossing at right angles: pulled apart by the nearest endpoint's distance, 1.
    assert_eq!(
        segment_segment([0.0, 0.0], [2.0, 0.0], [1.0, -1.0], [1.0, 1.0]),
        -1.0
    );
    assert_eq!(
        segment_segment([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]),
        1.0
    );
    assert_eq!(
        segment_segment([0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]),
        0.0
    );
    assert_eq!(
        segment_segment([0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [3.0, 0.0]),
        0.0
    );
    assert_eq!(
        segment_segment([0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [4.0, 0.0]),
        2.0
    );
    assert_eq!(
        segment_segment([0.0, 0.0], [0.0, 0.0], [3.0, 4.0], [3.0, 4.0]),
        5.0
    );
}

#[test]
fn circles_and_polygons_signed() {
    assert_eq!(
        segment_circle([-1.0, 0.0], [1.0, 0.0], [0.0, 2.0], 1.0),
        1.0
    );
    assert_eq!(
        segment_circle([-1.0, 0.0], [1.0, 0.0], [0.0, 0.5], 1.0),
        -0.5
    );
    // Across the square through its centre: the centre is 1 from the boundary.
    assert_eq!(segment_polygon([-1.0, 1.0], [3.0, 1.0], &SQUARE), -1.0);
    // Entering from the left to x = 0.5: the deepest point is the end, 0.5 in.
    assert_eq!(segment_polygon([-1.0, 1.0], [0.5, 1.0], &SQUARE), -0.5);
    assert_eq!(segment_polygon([-1.0, 1.0], [-0.5, 1.0], &SQUARE), 0.5);
    assert_eq!(segment_polygon([-1.0, 3.0], [3.0, 3.0], &SQUARE), 1.0);
    // Along an edge: touching, not inside.
    assert_eq!(segment_polygon([0.5, 0.0], [1.5, 0.0], &SQUARE), 0.0);
    // A point inside, either orientation.
    let clockwise: Vec<Pt> = SQUARE.iter().rev().copied().collect();
    assert_eq!(segment_polygon([1.0, 1.5], [1.0, 1.5], &clockwise), -0.5);
}

#[test]
fn a_non_convex_polygon_is_entered_through_its_notch() {
    // A U: the notch x in (1, 2), y in (1, 3) is outside.
    let u: Vec<Pt> = vec![
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 3.0],
        [2.0, 3.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 3.0],
        [0.0, 3.0],
    ];
    assert_eq!(segment_polygon([1.5, 2.0], [1.5, 2.5], &u), 0.5);
    // Down the notch into the base: the deepest point of x = 1.5, y in [0.5, 2] is y = 0.5.
    assert_eq!(segment_polygon([1.5, 2.0], [1.5, 0.5], &u), -0.5);
    // Across both prongs at y = 2: each prong's middle is 0.5 from its sides.
    assert_eq!(segment_polygon([-1.0, 2.0], [4.0, 2.0], &u), -0.5);
}

fn refused(polygon: Vec<Pt>) -> Error {
    let scene = Scene::new(vec![], vec![SQUARE.to_vec(), polygon], vec![0.0], 0.0, true);
    scene.unwrap_err()
}

#[test]
fn bad_polygons_are_refused_naming_obstacle_and_vertex() {
    let bowtie = vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    assert_eq!(refused(bowtie).index(), Some(vec![1, 2]));
    let repeated = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    assert_eq!(refused(repeated).index(), Some(vec![1, 1]));
    let closed = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]];
    assert_eq!(refused(closed).index(), Some(vec![1, 3]));
    let folded = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]];
    assert_eq!(refused(folded).index(), Some(vec![1, 0]));
    assert_eq!(refused(vec![[0.0, 0.0], [1.0, 0.0]]).index(), Some(vec![1]));
    let nan = vec![[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]];
    let error = refused(nan);
    assert_eq!(
        (error.arg(), error.index()),
        (Some("scene.polygons".into()), Some(vec![1, 1]))
    );
    // A vertex touching a non-adjacent edge (nearly collinear, decided exactly).
    let touching = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]];
    assert_eq!(refused(touching).index(), Some(vec![1, 2]));
    let negative = Scene::new(vec![[0.0, 0.0, -1.0]], vec![], vec![0.0], 0.0, true);
    assert_eq!(negative.unwrap_err().index(), Some(vec![0, 2]));
    let radius = Scene::new(vec![], vec![], vec![0.1, 0.1, 0.1], 0.0, true).unwrap();
    assert!(radius.check_links(3).is_ok() && radius.check_links(4).is_err());
}

#[test]
fn a_folded_arm_whose_links_1_and_3_cross() {
    // Link 1 is x = 1, y in [0, 1]; link 3 runs from (0.5, 0.5) to (1.5, 0.5), crossing it at
    // (1, 0.5), each endpoint 0.5 from the other link.
    let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 0.5], [1.5, 0.5]];
    let scene = Scene::new(vec![], vec![], vec![0.0], 0.0, true).unwrap();
    let found = nearest(&scene, &points);
    assert_eq!(
        (found.kind, found.link, found.other),
        (Some(NearestKind::Link), 1, 3)
    );
    assert_eq!(found.distance, -0.5);
    let apart = Scene::new(vec![], vec![], vec![0.0], 0.0, false).unwrap();
    assert_eq!(nearest(&apart, &points).kind, None);
}

#[test]
fn an_edge_longer_than_1e154_is_measured_to_its_nearest_point() {
    // A floor whose top edge y = -0.5 runs from x = -1e155 to 1e155 (its square overflows):
    // the link from (0, 0) to (1, 0), radius 1, overlaps it by 0.5.
    let floor = vec![
        [-1e155, -10.0],
        [1e155, -10.0],
        [1e155, -0.5],
        [-1e155, -0.5],
    ];
    let scene = Scene::new(vec![], vec![floor], vec![1.0], 0.0, false).unwrap();
    let found = nearest(&scene, &[[0.0, 0.0], [1.0, 0.0]]);
    assert_eq!(found.distance, -0.5);
}

#[test]
fn a_link_touching_a_polygon_is_pushed_out_of_it() {
    // The counter-clockwise square [0, 2]^2 and the clockwise one; link 0 runs up to (1, 0),
    // touching the bottom edge from below: the way out is down, (0, -1).
    let ccw = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
    let cw: Vec<Pt> = ccw.iter().rev().copied().collect();
    for ring in [ccw, cw] {
        let scene = Scene::new(vec![], vec![ring], vec![0.1], 0.0, false).unwrap();
        let mut out = Vec::new();
        contacts::contacts(&scene, &[[1.0, -1.0], [1.0, 0.0]], 1.0, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].gap, -0.1);
        assert_eq!(out[0].normal, [0.0, -1.0]);
    }
}

#[test]
fn the_optimiser_gaps_and_the_nearest_distance_agree_to_the_bit() {
    // Found in review: radius and clearance subtracted in different orders differed by an ulp.
    let scene = Scene::new(
        vec![[0.0, 0.144036123897262, 0.0]],
        vec![],
        vec![0.0990870174183882],
        0.04494910647887382,
        false,
    )
    .unwrap();
    let points = [[-1.0, 0.0], [1.0, 0.0]];
    let mut gaps = Vec::new();
    contacts::gaps(&scene, &points, &mut gaps);
    assert_eq!(gaps[0], nearest(&scene, &points).distance - scene.clearance);
}

#[test]
fn a_scene_with_the_wrong_number_of_radii_is_refused_not_a_panic() {
    use crate::{solve_one, ArrayRef, Chain, Redundancy, Unreachable};
    let chain = Chain::new(&[1.0, 1.0, 1.0]).unwrap();
    let scene = Scene::new(vec![], vec![], vec![0.1, 0.1], 0.0, true).unwrap();
    let how = Redundancy {
        scene: Some(&scene),
        ..Redundancy::NONE
    };
    let (seed, target) = ([0.0, 0.0, 0.0], [1.0, 1.0]);
    let (seed, target) = (ArrayRef::new(&seed, &[3]), ArrayRef::new(&target, &[2]));
    let error = solve_one(&chain, seed, target, Unreachable::Nan, &how).unwrap_err();
    assert_eq!(error.arg(), Some("scene.link_radius".into()));
}

#[test]
fn a_circle_1e307_away_is_measured_not_nan() {
    // Found by the Python API fuzzer: the dot product of a point 1e307 away with a link of
    // length 335 overflowed, the distance came out NaN.
    let (c, r) = (
        [6.274302227050548e307, 6.274301529519454e307],
        6.274301529519454e307,
    );
    let d = segment_circle([0.0, 0.0], [-200.0, -260.0], c, r);
    assert!(d.is_finite() && d > 0.0, "{d}");
    let expected = c[0].hypot(c[1]) - r; // the nearest point of the link is its start
    assert!((d - expected).abs() <= 1e-12 * expected);
}
