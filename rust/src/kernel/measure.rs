//! The measures of a pose, from its joint points alone (no trigonometry): the Jacobian's
//! columns, Yoshikawa's manipulability `sqrt(det(J J^T))` and the gradient of its log. The batch
//! functions, the plans and the optimiser all use these, so there is one determinant.
//!
//! `J` is the `2 x n` Jacobian of the end effector. With link angles (the paper's) its column
//! `k` is the link vector `p_(k+1) - p_k` turned by 90 degrees; with joint angles it is
//! `p_n - p_k` turned by 90 degrees. The rotation leaves `det(J J^T)` unchanged, so the Gram
//! matrix `G = sum u_k u_k^T` of the unturned columns `u_k` ([`jacobian_column`]) is used.

use super::Wrt;
use crate::lanes::{F, P};

/// Column `k` (0-based) of the Jacobian by `wrt`, before its turn by 90 degrees: how the end
/// effector moves as angle `k` grows is this vector turned counter-clockwise.
#[inline(always)]
pub(crate) fn jacobian_column<const W: usize>(points: &[P<W>], wrt: Wrt, k: usize) -> P<W> {
    match wrt {
        Wrt::Link => points[k + 1] - points[k],
        Wrt::Joint => points[points.len() - 1] - points[k],
    }
}

/// The Gram matrix of the columns with its determinant in two factors, `det G = long *
/// residual`: Gram-Schmidt on the two rows, `u` the longer one, `residual = |v - (u.v / u.u) u|^2`
/// formed entry by entry. The textbook `xx yy - xy^2` cancels near singular poses (about 1e-6
/// absolute, even negative), while the residual keeps about 1e-14.
#[derive(Clone, Copy)]
struct Gram<const W: usize> {
    xx: F<W>,
    yy: F<W>,
    xy: F<W>,
    long: F<W>,
    residual: F<W>,
}

#[inline(always)]
fn gram<const W: usize>(points: &[P<W>], wrt: Wrt) -> Gram<W> {
    let n = points.len() - 1;
    let zero = F::splat(0.0);
    let (mut xx, mut yy, mut xy) = (zero, zero, zero);
    for k in 0..n {
        let c = jacobian_column(points, wrt, k);
        xx = xx + c.x * c.x;
        yy = yy + c.y * c.y;
        xy = xy + c.x * c.y;
    }
    let swap = xx.lt(yy);
    let long = swap.select(yy, xx);
    let ratio = xy / long;
    let mut residual = zero;
    for k in 0..n {
        let c = jacobian_column(points, wrt, k);
        let (u, v) = (swap.select(c.y, c.x), swap.select(c.x, c.y));
        let r = v - ratio * u;
        residual = residual + r * r;
    }
    Gram {
        xx,
        yy,
        xy,
        long,
        residual,
    }
}

/// Yoshikawa's manipulability `sqrt(det(J J^T))` of the poses with joint points `points`
/// (`n + 1`, base first), in internal units; 0 (never NaN) at a singular pose.
#[inline(always)]
pub(crate) fn manipulability<const W: usize>(points: &[P<W>], wrt: Wrt) -> F<W> {
    let g = gram(points, wrt);
    let zero = F::splat(0.0);
    // sqrt(long) sqrt(residual): their product is a length to the fourth, which overflows or
    // underflows for arms whose reach is beyond 1e77 or below 1e-77.
    g.long
        .eq(zero)
        .select(zero, g.long.sqrt() * g.residual.sqrt())
}

/// `log m` of the poses with joint points `points`, and its gradient by the link angles into
/// `gradient` (`n`): `d log m / dq_j = perp(d_j) . G^-1 U_j`, with `d_j` link `j`'s vector and
/// `U_j` the sum of the columns that move with `q_j` (`u_j` alone for link angles, `u_0..u_j` for
/// joint angles). `-inf` (gradient left as it is) at a singular pose: nothing to follow there.
/// O(n).
#[inline(always)]
pub(crate) fn log_manipulability<const W: usize>(
    points: &[P<W>],
    wrt: Wrt,
    gradient: &mut [F<W>],
) -> F<W> {
    let g = gram(points, wrt);
    let zero = F::splat(0.0);
    let singular = !(g.long.gt(zero) & g.residual.gt(zero));
    // G^-1 = [[yy, -xy], [-xy, xx]] / (long residual), each entry divided one factor at a time.
    let inverse = |a: F<W>| (a / g.long) / g.residual;
    let (ixx, iyy, ixy) = (inverse(g.yy), inverse(g.xx), inverse(-g.xy));
    let mut moving = P::zero();
    for (k, slot) in gradient.iter_mut().enumerate() {
        let column = jacobian_column(points, wrt, k);
        moving = match wrt {
            Wrt::Link => column,
            Wrt::Joint => moving + column,
        };
        let link = points[k + 1] - points[k];
        let solved = P::new(
            ixx * moving.x + ixy * moving.y,
            ixy * moving.x + iyy * moving.y,
        );
        let d = solved.y * link.x - solved.x * link.y; // perp(d_k) . solved
        *slot = singular.select(*slot, d);
    }
    let log = F::from_fn(|i| 0.5 * (g.long.0[i].ln() + g.residual.0[i].ln()));
    singular.select(F::splat(f64::NEG_INFINITY), log)
}
