//! The scene an arm works in: circles and simple polygons to keep clear of, the links' radius
//! (links are capsules), the clearance to keep, and whether links must keep clear of each other.
//! Made and checked once ([`Scene::new`]); [`nearest`] measures a pose against it.

mod clearance;
pub(crate) mod contacts;
mod depth;
pub(crate) mod distance;
pub(crate) mod transition;

use crate::error::{Error, Result};
pub use clearance::{nearest, Nearest, NearestKind};
use distance::{between, edges, orient, segments_meet, Pt};

/// Obstacles and how the arm keeps clear of them and of itself.
///
/// Obstacles are numbered circles first, then polygons (`Nearest::other`). The base is the
/// point `(0, 0)`, the start of link 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Circles `(x, y, r)`, `r >= 0`.
    pub circles: Vec<[f64; 3]>,
    /// Simple polygons (at least 3 vertices, either orientation, convex or not), unclosed.
    pub polygons: Vec<Vec<Pt>>,
    /// The links' radius: one for all links, or one per link.
    pub link_radius: Vec<f64>,
    /// The gap every link keeps from every obstacle and non-neighbour link, `>= 0`. Not part of
    /// the distances [`nearest`] reports; what a constraint on them asks for.
    pub clearance: f64,
    /// Whether links that are not neighbours keep `radius_i + radius_j + clearance` apart.
    pub self_collision: bool,
    /// Each polygon's enclosing ball: the vertices' mean and the farthest vertex's distance
    /// (enlarged a hair). A link farther from a ball than the distance asked about needs no
    /// exact test ([`distance::beyond_ball`]).
    pub(crate) balls: Vec<(Pt, f64)>,
}

fn bad(field: &'static str, index: Vec<usize>, message: String) -> Error {
    Error::BadScene {
        field,
        index,
        message,
    }
}

/// Refuses a NaN or infinite `value` at `index` of `field`.
fn finite(field: &'static str, index: Vec<usize>, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(bad(
            field,
            index,
            format!("{value}; every entry must be finite"),
        ))
    }
}

/// Refuses a polygon that is not simple: an edge meeting a non-adjacent one, or a vertex where
/// the ring folds back along itself. Decided exactly (see [`distance`]).
fn check_simple(p: usize, ring: &[Pt]) -> Result<()> {
    let m = ring.len();
    for k in 0..m {
        let (before, at, after) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
        let folds = orient(before, at, after) == 0
            && (between(at, after, before) || between(at, before, after));
        if folds {
            let message = "the ring folds back along itself at this vertex".to_string();
            return Err(bad("polygons", vec![p, k], message));
        }
    }
    let all: Vec<(Pt, Pt)> = edges(ring).collect();
    for i in 0..m {
        // Edge i's neighbours are i - 1 and i + 1; the last edge neighbours edge 0.
        for j in i + 2..m {
            if i == 0 && j == m - 1 {
                continue;
            }
            if segments_meet(all[i].0, all[i].1, all[j].0, all[j].1) {
                let message = format!(
                    "edge [{i}]-[{}] meets edge [{j}]-[{}]; a polygon must be simple",
                    i + 1,
                    (j + 1) % m
                );
                return Err(bad("polygons", vec![p, j], message));
            }
        }
    }
    Ok(())
}

/// The enclosing ball of `ring`: the vertices' mean, and the farthest vertex's distance from
/// it enlarged by a relative `1e-12` (its rounding).
fn ball(ring: &[Pt]) -> (Pt, f64) {
    let m = ring.len() as f64;
    let centre = [
        ring.iter().map(|p| p[0]).sum::<f64>() / m,
        ring.iter().map(|p| p[1]).sum::<f64>() / m,
    ];
    let far = ring
        .iter()
        .map(|p| distance::length(p[0] - centre[0], p[1] - centre[1]))
        .fold(0.0, f64::max);
    (centre, far * (1.0 + 1e-12) + f64::MIN_POSITIVE)
}

impl Scene {
    /// Checks every entry (finite, radii `>= 0`) and every polygon (at least 3 vertices, no
    /// repeated consecutive vertex, simple); each refusal names the obstacle and vertex.
    pub fn new(
        circles: Vec<[f64; 3]>,
        polygons: Vec<Vec<Pt>>,
        link_radius: Vec<f64>,
        clearance: f64,
        self_collision: bool,
    ) -> Result<Self> {
        for (i, circle) in circles.iter().enumerate() {
            for (column, &value) in circle.iter().enumerate() {
                finite("circles", vec![i, column], value)?;
            }
            if circle[2] < 0.0 {
                let message = format!("{}; a radius must be >= 0", circle[2]);
                return Err(bad("circles", vec![i, 2], message));
            }
        }
        for (p, ring) in polygons.iter().enumerate() {
            if ring.len() < 3 {
                let message = format!("has {} vertices; a polygon needs at least 3", ring.len());
                return Err(bad("polygons", vec![p], message));
            }
            for (v, vertex) in ring.iter().enumerate() {
                for &value in vertex {
                    finite("polygons", vec![p, v], value)?;
                }
            }
            for (v, vertex) in ring.iter().enumerate() {
                if *vertex == ring[(v + 1) % ring.len()] {
                    let message = "repeats the next vertex (the ring closes by itself: do not \
                                   repeat the first vertex at the end)"
                        .to_string();
                    return Err(bad("polygons", vec![p, v], message));
                }
            }
            check_simple(p, ring)?;
        }
        for (k, &r) in link_radius.iter().enumerate() {
            finite("link_radius", vec![k], r)?;
            if r < 0.0 {
                return Err(bad(
                    "link_radius",
                    vec![k],
                    format!("{r}; a radius must be >= 0"),
                ));
            }
        }
        if link_radius.is_empty() {
            let message = "expected a number or one radius per link, got none".to_string();
            return Err(bad("link_radius", vec![], message));
        }
        if !(clearance.is_finite() && clearance >= 0.0) {
            let message = format!("must be a finite number >= 0, got {clearance}");
            return Err(bad("clearance", vec![], message));
        }
        let balls = polygons.iter().map(|ring| ball(ring)).collect();
        Ok(Self {
            circles,
            polygons,
            link_radius,
            clearance,
            self_collision,
            balls,
        })
    }

    /// Fails unless the link radius is one number or one per link of an arm of `n` links.
    pub fn check_links(&self, n: usize) -> Result<()> {
        match self.link_radius.len() {
            1 => Ok(()),
            len if len == n => Ok(()),
            len => Err(bad(
                "link_radius",
                vec![],
                format!("expected a number or shape ({n},), got ({len},)"),
            )),
        }
    }

    /// The signed distance from segment `ab` to polygon `p`: a segment outside the polygon's
    /// ball cannot meet it, so its distance skips the exact side tests (the same value).
    pub(crate) fn polygon_distance(&self, p: usize, a: Pt, b: Pt) -> f64 {
        let ring = &self.polygons[p];
        if distance::beyond_ball(a, b, self.balls[p]) > 0.0 {
            distance::outside_polygon(a, b, ring)
        } else {
            distance::segment_polygon(a, b, ring)
        }
    }

    /// The scene with every length multiplied by `factor`, a power of 2 (exact, but for
    /// lengths that leave the range of doubles): a chain's scene in its internal units, where
    /// the chain's points are of order 1 and no square overflows.
    pub(crate) fn scaled(&self, factor: f64) -> Scene {
        let polygons: Vec<Vec<Pt>> = self
            .polygons
            .iter()
            .map(|ring| {
                ring.iter()
                    .map(|p| [p[0] * factor, p[1] * factor])
                    .collect()
            })
            .collect();
        Scene {
            circles: self.circles.iter().map(|c| c.map(|v| v * factor)).collect(),
            balls: polygons.iter().map(|ring| ball(ring)).collect(),
            polygons,
            link_radius: self.link_radius.iter().map(|r| r * factor).collect(),
            clearance: self.clearance * factor,
            self_collision: self.self_collision,
        }
    }

    /// The radius of link `k`.
    pub fn radius(&self, k: usize) -> f64 {
        self.link_radius[if self.link_radius.len() == 1 { 0 } else { k }]
    }
}

#[cfg(test)]
mod tests;
