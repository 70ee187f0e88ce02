//! Plane geometry shared by the sweep: lengths, directions and the circle intersection.

use crate::chain::Vec2;

/// `|v|`, correct to about one unit in the last place.
///
/// `sqrt(x^2 + y^2)` has no cancellation, so it is as accurate as `hypot` for every length an arm
/// can have (it overflows only beyond 1e154); libm's `hypot` also guards against that overflow
/// and costs a fifth of a whole solve.
#[inline]
pub fn length(v: Vec2) -> f64 {
    (v.x * v.x + v.y * v.y).sqrt()
}

/// `v / |v|`, or `None` for the zero vector (a direction that does not exist).
#[inline]
pub fn unit(v: Vec2) -> Option<Vec2> {
    let len = length(v);
    (len > 0.0).then(|| v / len)
}

/// The point at `distance` from `from` on the ray toward `to`, or `None` if `to == from`.
#[inline]
pub fn toward(from: Vec2, to: Vec2, distance: f64) -> Option<Vec2> {
    let offset = to - from;
    let len = length(offset);
    // One division for both coordinates: the sweep is bound by its divisions and roots.
    (len > 0.0).then(|| from + offset * (distance / len))
}

/// `v` rotated by +90 degrees: the left side of `v`.
#[inline]
pub fn left_normal(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The intersection of circle(0, `r0`) with circle(`center`, `r1`) nearer to `near`.
///
/// On an exact tie the counter-clockwise branch (left of the ray from the origin to `center`)
/// wins, so results are deterministic. Tangent circles give their one point. Circles that miss
/// by rounding give the point of circle(0, `r0`) closest to the other circle. Concentric circles
/// (`center = 0`) have no preferred point: the answer keeps the direction of `near`.
///
/// ```
/// use planarik::{geometry::nearer_intersection, Vec2};
/// // circle(0, 5) and circle((8, 0), 5) meet at (4, +-3); (4, 3) is left of the x-axis.
/// let p = nearer_intersection(5.0, Vec2::new(8.0, 0.0), 5.0, Vec2::new(0.0, 1.0));
/// assert!((p - Vec2::new(4.0, 3.0)).norm() < 1e-15);
/// let q = nearer_intersection(5.0, Vec2::new(8.0, 0.0), 5.0, Vec2::new(0.0, -1.0));
/// assert!((q - Vec2::new(4.0, -3.0)).norm() < 1e-15);
/// ```
#[inline]
pub fn nearer_intersection(r0: f64, center: Vec2, r1: f64, near: Vec2) -> Vec2 {
    let d = length(center);
    if d == 0.0 {
        return unit(near).unwrap_or(Vec2::x()) * r0;
    }
    let inverse = 1.0 / d;
    let axis = center * inverse;
    // Distance of the chord from the origin along `axis`; (r0 - r1)(r0 + r1) instead of
    // r0^2 - r1^2 keeps the digits when the radii are close.
    let along = (0.5 * (d + (r0 - r1) * (r0 + r1) * inverse)).clamp(-r0, r0);
    // Near tangency r0^2 - along^2 is a difference of nearly equal numbers: factor it too.
    let half_chord = ((r0 - along) * (r0 + along)).max(0.0).sqrt();
    let side = left_normal(axis);
    let sign = if side.dot(&near) >= 0.0 { 1.0 } else { -1.0 };
    axis * along + side * (sign * half_chord)
}
