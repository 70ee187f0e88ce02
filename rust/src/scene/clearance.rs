//! How near a pose comes to the scene: the least signed distance over every link and obstacle
//! and, with self-collision, every pair of links that are not neighbours, and which it is.

use super::distance::{beyond_ball, segment_circle, segment_segment, Pt};
use super::Scene;

/// What the nearest thing to a pose is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NearestKind {
    /// An obstacle (`Nearest::other` its number: circles first, then polygons).
    Obstacle = 0,
    /// Another link (`Nearest::other` its index).
    Link = 1,
}

/// The nearest obstacle or link pair of a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// The signed distance between the capsules: the segments' signed distance minus the
    /// radii (negative: they overlap). The scene's clearance is not subtracted. `+inf` when
    /// the scene has nothing to measure (no obstacles, and no link pairs to check).
    pub distance: f64,
    /// What the distance is to; `None` when there is nothing to measure.
    pub kind: Option<NearestKind>,
    /// The link (the lower of a pair).
    pub link: usize,
    /// The obstacle's number or the other link.
    pub other: usize,
}

/// The nearest obstacle or link pair of the pose with joint points `points` (`n + 1`, base
/// first, user units). Ties go to the first found: links in order, each against the circles
/// then the polygons, then the link pairs `(i, j)`, `j >= i + 2`, in order.
pub fn nearest(scene: &Scene, points: &[Pt]) -> Nearest {
    let mut best = Nearest {
        distance: f64::INFINITY,
        kind: None,
        link: 0,
        other: 0,
    };
    let offer = |best: &mut Nearest, distance: f64, kind: NearestKind, link: usize, other| {
        // A NaN distance (an overflow) is never "clear": it sticks as the nearest.
        if !best.distance.is_nan() && (distance.is_nan() || distance < best.distance) {
            *best = Nearest {
                distance,
                kind: Some(kind),
                link,
                other,
            };
        }
    };
    let n = points.len() - 1;
    for k in 0..n {
        let (a, b, r) = (points[k], points[k + 1], scene.radius(k));
        for (i, c) in scene.circles.iter().enumerate() {
            let d = segment_circle(a, b, [c[0], c[1]], c[2]);
            offer(&mut best, d - r, NearestKind::Obstacle, k, i);
        }
        let first = scene.circles.len();
        for i in 0..scene.polygons.len() {
            if beyond_ball(a, b, scene.balls[i]) - r >= best.distance {
                continue; // cannot be nearer than the nearest so far (ties keep the first)
            }
            offer(
                &mut best,
                scene.polygon_distance(i, a, b) - r,
                NearestKind::Obstacle,
                k,
                first + i,
            );
        }
    }
    if scene.self_collision {
        for i in 0..n {
            for j in i + 2..n {
                let d = segment_segment(points[i], points[i + 1], points[j], points[j + 1]);
                offer(
                    &mut best,
                    d - scene.radius(i) - scene.radius(j),
                    NearestKind::Link,
                    i,
                    j,
                );
            }
        }
    }
    best
}
