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
/// Accurate when one radius is tiny next to the other (link ratios of 1e8 and more) and when the
/// centres nearly coincide: the half chord comes from the area of the triangle of the centres
/// and the intersection (Kahan's formula), never as `sqrt(r0^2 - a^2)` of nearly equal numbers.
#[inline(always)]
pub(crate) fn nearer_intersection<const W: usize>(
    r0: F<W>,
    center: P<W>,
    r1: F<W>,
    near: P<W>,
) -> P<W> {
    let mut d = center.norm();
    // x^2 + y^2 underflows for a centre within 1e-154 of the origin: hypot keeps its digits.
    // Within 1e-300 the centres count as concentric (1 / d would overflow; the answer moves
    // by d / 2 at most).
    let origin = center.x.eq(F::splat(0.0)) & center.y.eq(F::splat(0.0));
    let tiny = center.norm_squared().lt(F::splat(1e-290)) & !origin;
    if tiny.any() {
        for i in 0..W {
            if tiny.get(i) {
                let exact = center.x.0[i].hypot(center.y.0[i]);
                d.0[i] = if exact < 1e-300 { 0.0 } else { exact };
            }
        }
    }
    let half_inverse = F::splat(0.5) / d;
    let axis = center.scale(F::splat(2.0) * half_inverse);
    let (sum, diff) = (r0 + r1, r1 - r0);
    // `a` itself, (d^2 + r0^2 - r1^2) / 2d, cancels only where it is near 0.
    let along = (d - diff * sum * (F::splat(2.0) * half_inverse)) * F::splat(0.5);
    let along = along.max(-r0).min(r0);
    let zero = F::splat(0.0);
    // The half chord is twice the area of the triangle (d, r0, r1) over d: Kahan's formula, with
    // the sides sorted, keeps it accurate for any triangle, needle-thin ones included, and two
    // roots keep a product of four lengths from overflowing.
    let high = d.max(r0).max(r1);
    let low = d.min(r0).min(r1);
    let mid = d.min(r0).max(d.max(r0).min(r1));
    let wide = (high + (mid + low)) * (high + (mid - low));
    let excess = high - mid;
    let mut thin = ((low - excess) * (low + excess)).max(zero).sqrt();
    // That product is the short side squared, which underflows when the centres are within
    // 1e-154 of each other: a root for each factor there. (Only there: a root of a length is
    // not scale-invariant to the bit, a root of a length squared is.)
    let short = low.lt(F::splat(1e-150));
    if short.any() {
        let split = (low - excess).max(zero).sqrt() * (low + excess).max(zero).sqrt();
        thin = short.select(split, thin);
    }
    // thin / d first: it is at most 1, where sqrt(wide) * thin could underflow.
    let half_chord = wide.max(zero).sqrt() * (thin * half_inverse);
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
        assert!((p.x.0[0] - 4.0).abs() < 1e-15 && (p.y.0[0] - 3.0).abs() < 1e-15);
        let q = nearer_intersection(F([5.0]), one(8.0, 0.0), F([5.0]), one(0.0, -1.0));
        assert!((q.x.0[0] - 4.0).abs() < 1e-15 && (q.y.0[0] + 3.0).abs() < 1e-15);
    }

    #[test]
    fn nearly_concentric_equal_circles_keep_their_digits() {
        // circle(0, 1) and circle((d, 0), 1) meet at x = d / 2, y = sqrt(1 - d^2 / 4).
        for d in [1e-12, 1e-8, 1e-300] {
            let p = nearer_intersection(F([1.0]), one(d, 0.0), F([1.0]), one(0.0, 1.0));
            assert!(
                (p.x.0[0] - d / 2.0).abs() <= 1e-16,
                "d {d}: x {:e}",
                p.x.0[0]
            );
            assert!(
                (p.y.0[0] - 1.0).abs() <= 2.3e-16,
                "d {d}: y {:e}",
                p.y.0[0] - 1.0
            );
        }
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
