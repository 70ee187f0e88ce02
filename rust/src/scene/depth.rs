//! How deep a segment goes into a polygon: the largest distance to the boundary from a point
//! of the segment inside it.
//!
//! Along the segment `p(t) = a + t (b - a)`, `t` in `[0, 1]`, the distance to edge `j`,
//! `d_j(t)`, is convex (the distance to a convex set along a line), so `f = min_j d_j` has no
//! local maximum where one edge alone is nearest, except on a stretch where it is constant,
//! whose ends are again such points. Its maximum over the inside of the polygon is therefore at
//! `t = 0`, `t = 1` or where two edges are equally near (`f = 0` where the segment crosses the
//! boundary). Each `d_j^2` is a quadratic in `t` on each of three pieces (nearest to the edge's
//! first vertex, its interior, its last vertex), so those points are the roots of the
//! differences of two quadratics: O(m^2) candidates, each measured directly in O(m). Only a
//! segment that meets the polygon asks this (the optimiser keeps links outside).

use super::distance::{contains, edges, nearest_on, point_segment, Pt};

/// A piece of `d_j^2(t) = c[0] t^2 + c[1] t + c[2]` for `t` in `[lo, hi]`.
#[derive(Clone, Copy)]
struct Piece {
    lo: f64,
    hi: f64,
    c: [f64; 3],
}

fn dot(u: Pt, v: Pt) -> f64 {
    u[0] * v[0] + u[1] * v[1]
}

fn cross(u: Pt, v: Pt) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

fn minus(u: Pt, v: Pt) -> Pt {
    [u[0] - v[0], u[1] - v[1]]
}

/// `|a + t d - v|^2` as a quadratic in `t`.
fn to_point(a: Pt, d: Pt, v: Pt) -> [f64; 3] {
    let w = minus(a, v);
    [dot(d, d), 2.0 * dot(w, d), dot(w, w)]
}

/// The pieces of `d^2(t)` to the edge `uv` (whose ends differ: the polygon is checked).
fn pieces(a: Pt, d: Pt, u: Pt, v: Pt) -> Vec<Piece> {
    let e = minus(v, u);
    let ee = dot(e, e);
    // The edge parameter of p(t)'s projection, s0 + s1 t: vertex u below 0, v above 1.
    let (s0, s1) = (dot(minus(a, u), e) / ee, dot(d, e) / ee);
    let (c0, c1) = (cross(e, minus(a, u)), cross(e, d));
    let line = [c1 * c1 / ee, 2.0 * c0 * c1 / ee, c0 * c0 / ee];
    if s1 == 0.0 {
        // The segment is perpendicular to the edge (or a point): one piece throughout.
        let c = if s0 <= 0.0 {
            to_point(a, d, u)
        } else if s0 >= 1.0 {
            to_point(a, d, v)
        } else {
            line
        };
        return vec![Piece {
            lo: 0.0,
            hi: 1.0,
            c,
        }];
    }
    let (t0, t1) = (-s0 / s1, (1.0 - s0) / s1); // where the projection passes u and v
    let (first, last) = if s1 > 0.0 { (u, v) } else { (v, u) };
    let (lo, hi) = (t0.min(t1), t0.max(t1));
    vec![
        Piece {
            lo: f64::NEG_INFINITY,
            hi: lo,
            c: to_point(a, d, first),
        },
        Piece { lo, hi, c: line },
        Piece {
            lo: hi,
            hi: f64::INFINITY,
            c: to_point(a, d, last),
        },
    ]
}

/// The real roots of `c[0] t^2 + c[1] t + c[2]`, the stable way; none when it is 0 throughout.
fn roots(c: [f64; 3]) -> Vec<f64> {
    let [qa, qb, qc] = c;
    if qa == 0.0 {
        return if qb == 0.0 { vec![] } else { vec![-qc / qb] };
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return vec![]; // no crossing (a tangency is not where the nearest edge changes)
    }
    let q = -0.5 * (qb + qb.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / qa, qc / q]
}

/// The largest distance to the boundary of `ring` from a point of segment `ab` inside it;
/// 0 when the segment only touches it.
pub(crate) fn deepest(a: Pt, b: Pt, ring: &[Pt]) -> f64 {
    deepest_with(a, b, ring).0
}

/// The deepest point of segment `ab` inside `ring` and the point of the boundary nearest it
/// (both `a` when no point of the segment is inside).
pub(crate) fn deepest_point(a: Pt, b: Pt, ring: &[Pt]) -> (Pt, Pt) {
    let (_, at, boundary) = deepest_with(a, b, ring);
    (at, boundary)
}

/// The depth, the deepest point and its nearest boundary point.
fn deepest_with(a: Pt, b: Pt, ring: &[Pt]) -> (f64, Pt, Pt) {
    let d = minus(b, a);
    let all: Vec<Vec<Piece>> = edges(ring).map(|(u, v)| pieces(a, d, u, v)).collect();
    let mut candidates = vec![0.0, 1.0];
    for (i, pi) in all.iter().enumerate() {
        for pj in &all[i + 1..] {
            for p in pi {
                for q in pj {
                    let (lo, hi) = (p.lo.max(q.lo).max(0.0), p.hi.min(q.hi).min(1.0));
                    if lo > hi {
                        continue;
                    }
                    let difference = [p.c[0] - q.c[0], p.c[1] - q.c[1], p.c[2] - q.c[2]];
                    let inside = roots(difference)
                        .into_iter()
                        .filter(|t| (lo..=hi).contains(t));
                    candidates.extend(inside);
                }
            }
        }
    }
    let mut deepest = (0.0f64, a, a);
    for t in candidates {
        let p = [a[0] + t * d[0], a[1] + t * d[1]];
        if contains(ring, p) {
            let (mut to_boundary, mut foot) = (f64::INFINITY, p);
            for (u, v) in edges(ring) {
                let distance = point_segment(p, u, v);
                if distance < to_boundary {
                    (to_boundary, foot) = (distance, nearest_on(p, u, v));
                }
            }
            if to_boundary > deepest.0 {
                deepest = (to_boundary, p, foot);
            }
        }
    }
    deepest
}
