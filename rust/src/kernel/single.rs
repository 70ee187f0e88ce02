//! One target solved alone: the kernel one row wide, the same operations as a row of a batch
//! on any SIMD path, without the batch machinery.

use super::{joint_points, sweep, Status};
use crate::chain::{Chain, Vec2};
use crate::lanes::{F, P};

/// The solution of one target.
#[derive(Debug, Clone, PartialEq)]
pub struct Single {
    /// Link angles `(n,)`, radians; NaN if unreachable.
    pub link_angles: Vec<f64>,
    /// Joint points `(n + 1, 2)` flat, base first, user units; NaN if unreachable.
    pub joint_points: Vec<f64>,
    /// The status.
    pub status: Status,
}

/// Solves `target` (internal units) from the link angles `seed`.
pub(crate) fn single(chain: &Chain, seed: &[f64], target: Vec2, clamp: bool) -> Single {
    let n = chain.n();
    let mut old = vec![P::<1>::zero(); n + 1];
    joint_points(chain, |i| F([seed[i]]), |k, p| old[k] = p);
    let target = P::new(F([target.x]), F([target.y]));
    let mut q = vec![f64::NAN; n];
    let mut points = vec![f64::NAN; 2 * (n + 1)];
    let scale = chain.scale();
    let (end, [status]) = sweep(chain, &old, target, clamp, |k, p, angle| {
        q[k] = angle.0[0];
        points[2 * k] = p.x.0[0] * scale;
        points[2 * k + 1] = p.y.0[0] * scale;
    });
    points[2 * n] = end.x.0[0] * scale;
    points[2 * n + 1] = end.y.0[0] * scale;
    if status == Status::Unreachable {
        q.fill(f64::NAN);
        points.fill(f64::NAN);
    }
    Single {
        link_angles: q,
        joint_points: points,
        status,
    }
}
