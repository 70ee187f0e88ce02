//! Plane geometry of the sweep, lane by lane: unit directions and the circle intersection.

use crate::lanes::{F, M, P};

/// `v / |v|`, with `fallback` in the lanes where `v` has no direction (zero or NaN).
#[inline(always)]
pub(crate) fn unit_or<const W: usize>(v: P<W>, fallback: P<W>) -> P<W> {
    let len = v.norm();
    let zero = !len.gt(F::splat(0.0));
    v.scale(F::splat(1.0) / len).replace(zero, fallback)
}

/// The x-axis in every lane.
#[inline(always)]
pub(crate) fn x_axis<const W: usize>() -> P<W> {
    P::new(F::splat(1.0), F::splat(0.0))
}

/// The intersection of circle(0, `r0`) with circle(`center`, `r1`) nearer to `near`.
///
/// On an exact tie the counter-clockwise branch (left of the ray from the origin to `center`)
/// wins, so results are deterministic. Tangent circles give their one point; circles that miss
/// by rounding give the point of circle(0, `r0`) nearest the other circle. Concentric circles
/// (`center = 0`) have no preferred point: the answer keeps the direction of `near`.
///
/// Accurate when one radius is tiny next to the other (link ratios of 1e8 and more): with
/// `a` the chord's distance from the origin along the axis, both `r0 - a` and `r0 + a` come from
/// products of differences of the inputs (Heron's factors), never as a difference of two nearly
/// equal rounded numbers, so the half chord `sqrt((r0 - a)(r0 + a))` keeps its digits.
#[inline(always)]
pub(crate) fn nearer_intersection<const W: usize>(
    r0: F<W>,
    center: P<W>,
    r1: F<W>,
    near: P<W>,
) -> P<W> {
    let d = center.norm();
    let half_inverse = F::splat(0.5) / d;
    let axis = center.scale(F::splat(2.0) * half_inverse);
    // 2d (r0 - a) = r1^2 - (d - r0)^2 and 2d (r0 + a) = (d + r0)^2 - r1^2.
    let (gap, span) = (d - r0, d + r0);
    let inside = (r1 - gap) * (r1 + gap) * half_inverse;
    let outside = (span - r1) * (span + r1) * half_inverse;
    // Take `a` from the smaller factor: its cancellation is the exact one.
    let along = inside.le(outside).select(r0 - inside, outside - r0);
    let along = along.max(-r0).min(r0);
    let zero = F::splat(0.0);
    let half_chord = (inside.max(zero) * outside.max(zero)).sqrt();
    let side = axis.left();
    let sign = side
        .dot(near)
        .ge(zero)
        .select(F::splat(1.0), F::splat(-1.0));
    let point = axis.scale(along) + side.scale(sign * half_chord);
    let concentric = d.eq(zero);
    if concentric.any() {
        return point.replace(concentric, unit_or(near, x_axis()).scale(r0));
    }
    point
}

/// Lanes whose point `p` is on or beyond a reach circle: `(outer, inner)` masks for the annulus
/// `inner <= |p| <= outer` (`inner = 0` has no inner circle).
#[inline(always)]
pub(crate) fn beyond<const W: usize>(p: P<W>, inner: f64, outer: f64) -> (M<W>, M<W>) {
    let squared = p.norm_squared();
    let out = squared.ge(F::splat(outer * outer));
    let into = M::splat(inner > 0.0) & squared.le(F::splat(inner * inner)) & !out;
    (out, into)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(x: f64, y: f64) -> P<1> {
        P::new(F([x]), F([y]))
    }

    #[test]
    fn picks_the_intersection_nearer_the_reference() {
        // circle(0, 5) and circle((8, 0), 5) meet at (4, +-3).
        let p = nearer_intersection(F([5.0]), one(8.0, 0.0), F([5.0]), one(0.0, 1.0));
        assert_eq!((p.x.0[0], p.y.0[0]), (4.0, 3.0));
        let q = nearer_intersection(F([5.0]), one(8.0, 0.0), F([5.0]), one(0.0, -1.0));
        assert_eq!((q.x.0[0], q.y.0[0]), (4.0, -3.0));
    }

    #[test]
    fn tiny_radius_keeps_its_digits() {
        // circle(0, 1) and circle((1, 0), 1e-5): exact answer from the triangle with sides
        // 1, 1, 1e-5: x = 1 - r1^2 / 2, y = r1 sqrt(1 - r1^2 / 4).
        let r1 = 1e-5;
        let p = nearer_intersection(F([1.0]), one(1.0, 0.0), F([r1]), one(0.0, 1.0));
        let y = r1 * (1.0 - r1 * r1 / 4.0).sqrt();
        assert!((p.y.0[0] - y).abs() <= 1e-21, "{:e}", p.y.0[0] - y);
        assert!((p.x.0[0] - (1.0 - r1 * r1 / 2.0)).abs() <= 2e-16);
    }
}
