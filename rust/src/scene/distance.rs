//! Signed distances from a link's segment to the scene's shapes, written by hand.
//!
//! Why not parry2d-f64 (0.31.1, the current release, by the nalgebra authors): it answers a
//! different question and answers it slower. Its `distance` is 0 for shapes that overlap (no
//! signed depth; penetration needs `contact`, convex shapes only), a non-convex polygon is not
//! one of its shapes (it would need a convex decomposition or a polyline without an inside),
//! and it pulls in 68 crates (glamx, simba, spade, two hashbrowns) where this needs none. On
//! the optimiser's question, 8 capsules against 8 circles plus the 21 non-neighbour link pairs
//! of an 8-link pose, it took 15.6 us a pose against 3.9 us for these functions (4.0x; 1000
//! random poses x 200 repetitions, release build, `benches/parry_capsules`). It no longer
//! depends on nalgebra, so the two would not have been duplicated.
//!
//! Definitions (all exact up to the rounding of the last few operations):
//! - A point's distance to a circle is `|p - c| - r`; to a polygon, its distance to the
//!   boundary, negated inside. A segment's distance to an obstacle is the least over its
//!   points: negative when it enters, and then minus the deepest any of its points goes.
//! - Two segments' distance is their separation, or when they cross, minus the least
//!   translation that pulls them apart (the Minkowski difference is the parallelogram of the
//!   four endpoint-to-segment distances, so both are the least of those four).
//!
//! Which side of a line a point lies on, whether two segments meet and whether a point is in a
//! polygon are decided exactly (Shewchuk's adaptive `orient2d`, the `robust` crate): a double
//! product like `(b - a) x (c - a)` can round to the wrong sign for nearly collinear points,
//! which would call a simple polygon self-intersecting, or a crossing no crossing.

/// A point `(x, y)`.
pub(crate) type Pt = [f64; 2];

/// The sign of the turn `a -> b -> c`: 1 left (counter-clockwise), -1 right, 0 collinear, exactly.
pub(crate) fn orient(a: Pt, b: Pt, c: Pt) -> i8 {
    let coord = |p: Pt| robust::Coord { x: p[0], y: p[1] };
    let det = robust::orient2d(coord(a), coord(b), coord(c));
    if det > 0.0 {
        1
    } else if det < 0.0 {
        -1
    } else {
        0
    }
}

/// Whether `p`, collinear with `a` and `b`, lies between them (comparisons only: exact).
pub(crate) fn between(a: Pt, b: Pt, p: Pt) -> bool {
    (0..2).all(|i| a[i].min(b[i]) <= p[i] && p[i] <= a[i].max(b[i]))
}

/// Whether the closed segments `ab` and `cd` share a point (touching and overlap included).
pub(crate) fn segments_meet(a: Pt, b: Pt, c: Pt, d: Pt) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && between(a, b, c))
        || (o2 == 0 && between(a, b, d))
        || (o3 == 0 && between(c, d, a))
        || (o4 == 0 && between(c, d, b))
}

/// The distance from `p` to the segment `ab` (a point when `a == b`).
pub(crate) fn point_segment(p: Pt, a: Pt, b: Pt) -> f64 {
    let [x, y] = offset(p, a, b);
    length(x, y)
}

/// `sqrt(x^2 + y^2)`: the plain formula where its squares neither overflow nor lose bits to
/// underflow (every distance of a scene of ordinary size), else `hypot`. glibc's `hypot` is
/// correctly rounded and several times slower: it was a fifth of the optimiser's time.
#[inline]
pub(crate) fn length(x: f64, y: f64) -> f64 {
    let squares = x * x + y * y;
    if squares.is_finite() && squares >= f64::MIN_POSITIVE * 4.0 * f64::EPSILON.recip() {
        squares.sqrt()
    } else {
        x.hypot(y)
    }
}

/// The point of segment `ab` nearest `p`.
pub(crate) fn nearest_on(p: Pt, a: Pt, b: Pt) -> Pt {
    let d = [b[0] - a[0], b[1] - a[1]];
    let t = along(p[0] - a[0], p[1] - a[1], d[0], d[1]);
    [a[0] + t * d[0], a[1] + t * d[1]]
}

/// The signed distance between segments `ab` and `cd`: negative when they cross (see the
/// module doc), 0 when they touch.
pub(crate) fn segment_segment(a: Pt, b: Pt, c: Pt, d: Pt) -> f64 {
    let nearest = apart(a, b, c, d);
    // Segments whose middles are farther apart than their half lengths together cannot meet
    // (with a rounding's slack): no side tests needed.
    let half = |p: Pt, q: Pt| 0.5 * length(q[0] - p[0], q[1] - p[1]);
    let reach = half(a, b) + half(c, d);
    let middles = length(
        0.5 * (a[0] + b[0]) - 0.5 * (c[0] + d[0]),
        0.5 * (a[1] + b[1]) - 0.5 * (c[1] + d[1]),
    );
    let size = [a, b, c, d]
        .iter()
        .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
    if middles > reach + 1e-12 * (reach + size) + f64::MIN_POSITIVE {
        return nearest;
    }
    if segments_meet(a, b, c, d) {
        0.0 - nearest // 0.0, not -0.0, when they touch
    } else {
        nearest
    }
}

/// The distance between segments `ab` and `cd` that do not meet: the least of the four
/// endpoint-to-segment distances (the nearest points of two disjoint segments include an
/// endpoint).
fn apart(a: Pt, b: Pt, c: Pt, d: Pt) -> f64 {
    // The least of the four by their squares, one square root: the same value (the square
    // root is monotonic and correctly rounded), a third of the time.
    let offsets = [
        offset(a, c, d),
        offset(b, c, d),
        offset(c, a, b),
        offset(d, a, b),
    ];
    let mut least = offsets[0];
    for o in &offsets[1..] {
        if o[0] * o[0] + o[1] * o[1] < least[0] * least[0] + least[1] * least[1] {
            least = *o;
        }
    }
    length(least[0], least[1])
}

/// `p` less the point of segment `ab` nearest it (as [`point_segment`] measures it).
#[inline]
fn offset(p: Pt, a: Pt, b: Pt) -> Pt {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (p[0] - a[0], p[1] - a[1]);
    let t = along(px, py, dx, dy);
    [px - t * dx, py - t * dy]
}

/// The parameter in `[0, 1]` of the point of the segment from 0 to `(dx, dy)` nearest
/// `(px, py)`. Where the square of the edge or the dot product passes the largest double (an
/// edge longer than 1e154, a point 1e307 away), along the unit direction instead: the dot
/// product with it is at most `|p|`.
#[inline]
fn along(px: f64, py: f64, dx: f64, dy: f64) -> f64 {
    let (length2, dot) = (dx * dx + dy * dy, px * dx + py * dy);
    if length2.is_finite() && dot.is_finite() {
        return if length2 > 0.0 {
            (dot / length2).clamp(0.0, 1.0)
        } else {
            0.0
        };
    }
    let s = 2f64.powi(-600); // exact; keeps the direction's length finite
    let (sx, sy) = (dx * s, dy * s);
    let length = sx.hypot(sy);
    if length.is_nan() || length <= 0.0 {
        return 0.0;
    }
    let projection = px * (sx / length) + py * (sy / length); // |p| at most, or +-inf
    let t = projection / length / 2f64.powi(600);
    if t.is_nan() {
        0.0
    } else {
        t.clamp(0.0, 1.0)
    }
}

/// The signed distance from segment `ab` to the circle of centre `c` and radius `r`.
pub(crate) fn segment_circle(a: Pt, b: Pt, c: Pt, r: f64) -> f64 {
    point_segment(c, a, b) - r
}

/// The edges `(vertex k, vertex k + 1)` of a closed ring.
pub(crate) fn edges(ring: &[Pt]) -> impl Iterator<Item = (Pt, Pt)> + '_ {
    (0..ring.len()).map(move |k| (ring[k], ring[(k + 1) % ring.len()]))
}

/// Whether `p` is in the closed simple polygon `ring` (either orientation): its winding
/// number, with every side test exact, or on the boundary.
pub(crate) fn contains(ring: &[Pt], p: Pt) -> bool {
    let mut winding = 0i64;
    for (u, v) in edges(ring) {
        let side = orient(u, v, p);
        if side == 0 && between(u, v, p) {
            return true;
        }
        if u[1] <= p[1] {
            if v[1] > p[1] && side > 0 {
                winding += 1;
            }
        } else if v[1] <= p[1] && side < 0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// The signed distance from segment `ab` to the simple polygon `ring`.
pub(crate) fn segment_polygon(a: Pt, b: Pt, ring: &[Pt]) -> f64 {
    let meets = contains(ring, a)
        || contains(ring, b)
        || edges(ring).any(|(u, v)| segments_meet(a, b, u, v));
    if meets {
        0.0 - super::depth::deepest(a, b, ring)
    } else {
        outside_polygon(a, b, ring)
    }
}

/// The distance from segment `ab` to the polygon `ring` that it does not meet: the least of
/// its distances to the edges (none of which it meets, so no side test is needed).
pub(crate) fn outside_polygon(a: Pt, b: Pt, ring: &[Pt]) -> f64 {
    edges(ring)
        .map(|(u, v)| apart(a, b, u, v))
        .fold(f64::INFINITY, f64::min)
}

/// A lower bound on the distance from segment `ab` to a polygon inside the ball `(centre,
/// radius)`: cheap, to skip polygons that are far (a few roundings on the safe side).
#[inline]
pub(crate) fn beyond_ball(a: Pt, b: Pt, (centre, radius): (Pt, f64)) -> f64 {
    let d = point_segment(centre, a, b) - radius;
    let size = [a, b, centre]
        .iter()
        .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
    d - 1e-12 * (d.abs() + radius + size)
}
