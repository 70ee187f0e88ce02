//! The end effector's constraint on a step, in joint angles: how the end effector moves as the
//! free joints turn (a `2 x free` Jacobian read off the joint points), the least-norm step that
//! moves it by a given amount, and the projection of a direction onto the steps that keep it
//! still. The joints held on a bound take no part. Every solve is 2 x 2, O(n), no allocation.
//! The columns are read off the joint points once per step ([`columns_of`]).

use super::problem::xy;
use crate::chain::Vec2;
use crate::lanes::P;

/// Tikhonov damping of the 2 x 2 Gram matrix, relative to its trace: negligible at a regular
/// pose, and at a singular one (one free joint, or a stretched arm) it turns the inverse into a
/// least-squares solve instead of a division by zero.
const DAMPING: f64 = 1e-14;

/// How the end effector moves per radian of each joint (0-based), into `columns` (`n`): the
/// end effector turned about joint point `k`, `left(p_n - p_k)`.
pub(super) fn columns_of(points: &[P<1>], columns: &mut [Vec2]) {
    let end = xy(points[points.len() - 1]);
    for (k, slot) in columns.iter_mut().enumerate() {
        let arm = end - xy(points[k]);
        *slot = Vec2::new(-arm.y, arm.x);
    }
}

/// `(J_F J_F^T + damping)^-1 rhs` over the joints `free` says take part, `None` when no free
/// joint moves the end effector.
fn solve_gram(columns: &[Vec2], free: &impl Fn(usize) -> bool, rhs: Vec2) -> Option<Vec2> {
    let (mut xx, mut yy, mut xy_) = (0.0, 0.0, 0.0);
    for (_, a) in columns.iter().enumerate().filter(|&(k, _)| free(k)) {
        xx += a.x * a.x;
        yy += a.y * a.y;
        xy_ += a.x * a.y;
    }
    let damping = DAMPING * (xx + yy);
    let (xx, yy) = (xx + damping, yy + damping);
    let det = xx * yy - xy_ * xy_;
    (det > 0.0 && det.is_finite())
        .then(|| Vec2::new(yy * rhs.x - xy_ * rhs.y, xx * rhs.y - xy_ * rhs.x) / det)
}

/// The least-norm step of the free joints that moves the end effector by `by` (to first
/// order) into `step`: `step_k = a_k . lambda` with `lambda = (J_F J_F^T)^-1 by`; 0 for the
/// others. Returns `lambda`, `None` (and no step) when no free joint moves the end effector.
pub(super) fn least_norm(
    columns: &[Vec2],
    free: impl Fn(usize) -> bool,
    by: Vec2,
    step: &mut [f64],
) -> Option<Vec2> {
    let Some(lambda) = solve_gram(columns, &free, by) else {
        step.fill(0.0);
        return None;
    };
    for (k, slot) in step.iter_mut().enumerate() {
        *slot = if free(k) {
            columns[k].dot(&lambda)
        } else {
            0.0
        };
    }
    Some(lambda)
}

/// `v` projected onto the steps of the free joints that keep the end effector still, into
/// `out`: `v_F - J_F^T (J_F J_F^T)^-1 J_F v_F`, 0 for the others. Returns the multiplier
/// `lambda = (J_F J_F^T)^-1 J_F v_F`, with which `v_k - a_k . lambda` is how much a held joint
/// `k` is pulled off its bound.
pub(super) fn project(
    columns: &[Vec2],
    free: impl Fn(usize) -> bool,
    v: &[f64],
    out: &mut [f64],
) -> Vec2 {
    let n = v.len();
    let mut moved = Vec2::zeros();
    for k in (0..n).filter(|&k| free(k)) {
        moved += columns[k] * v[k];
    }
    let lambda = solve_gram(columns, &free, moved).unwrap_or_else(Vec2::zeros);
    for (k, slot) in out.iter_mut().enumerate() {
        *slot = if free(k) {
            v[k] - columns[k].dot(&lambda)
        } else {
            0.0
        };
    }
    lambda
}
