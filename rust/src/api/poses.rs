//! The entry points over poses: forward kinematics, the Jacobian, manipulability, and the joint
//! limits' test and the wrap applied to arrays (the one definition of each, for every caller).

use super::check_output;
use crate::chain::Chain;
use crate::engine::{self, PoseOutput, Poses, Run};
use crate::error::Result;
use crate::kernel::{jacobian_column, Wrt};
use crate::lanes::P;
use crate::layout::{pose_rows, pose_shape, shape_error, ArrayRef};
use crate::limits::Limits;
use crate::parallel::Rows;

/// The number of poses in `q` `(..., n)`; fails as the pose functions would on its shape (its
/// values are checked by them, once).
pub fn pose_count(chain: &Chain, q: ArrayRef<'_>) -> Result<usize> {
    pose_shape(chain.n(), q)
}

/// Manipulability of each pose of `q` `(..., n)` (link angles), one value per pose.
pub fn manipulability_into(
    chain: &Chain,
    q: ArrayRef<'_>,
    wrt: Wrt,
    run: &Run<'_>,
    out: &mut [f64],
) -> Result<()> {
    let rows = pose_rows(chain.n(), q)?;
    check_output("manipulability", out.len(), rows)?;
    let job = Poses {
        chain,
        q: q.data,
        output: PoseOutput::Manipulability(wrt),
    };
    engine::run(run, Rows::new(out, 1), chain.n() + 1, &job)
}

/// Joint points of each pose of `q` `(..., n)`: `2 (n + 1)` values per pose, base first.
pub fn forward_kinematics_into(
    chain: &Chain,
    q: ArrayRef<'_>,
    run: &Run<'_>,
    out: &mut [f64],
) -> Result<()> {
    let n = chain.n();
    let rows = pose_rows(n, q)?;
    let width = 2 * (n + 1);
    check_output("joint_points", out.len(), rows * width)?;
    let job = Poses {
        chain,
        q: q.data,
        output: PoseOutput::JointPoints,
    };
    engine::run(run, Rows::new(out, width), n + 1, &job)
}

/// The Jacobian `(2, n)` of the end effector at each pose of `q` `(..., n)` (link angles), by
/// `wrt`: column `k` is how the end effector moves per radian of angle `k`. For figures and
/// checks, one pose at a time (the batch measures never form it).
pub fn jacobian_into(chain: &Chain, q: ArrayRef<'_>, wrt: Wrt, out: &mut [f64]) -> Result<()> {
    let n = chain.n();
    let rows = pose_rows(n, q)?;
    check_output("jacobian", out.len(), rows * 2 * n)?;
    let mut points = vec![P::zero(); n + 1];
    for (pose, jacobian) in q.data.chunks_exact(n).zip(out.chunks_exact_mut(2 * n)) {
        crate::kernel::joint_points_of(chain, pose, &mut points);
        let (xs, ys) = jacobian.split_at_mut(n);
        for k in 0..n {
            let column = jacobian_column(&points, wrt, k); // before its turn by 90 degrees
            xs[k] = -column.y.0[0] * chain.scale();
            ys[k] = column.x.0[0] * chain.scale();
        }
    }
    Ok(())
}

/// How far each joint angle of `theta` `(..., n)` is outside `limits`, radians, along the circle
/// (0 within them, to the last bit: compare with [`crate::LIMIT_TOLERANCE`] for "within"); NaN
/// stays NaN.
pub fn limit_violations_into(limits: &Limits, theta: ArrayRef<'_>, out: &mut [f64]) -> Result<()> {
    let n = limits.n();
    if theta.shape.last() != Some(&n) {
        return Err(shape_error("theta", &format!("(..., {n})"), theta.shape));
    }
    check_output("violations", out.len(), theta.data.len())?;
    for (row, violations) in theta.data.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        for (k, (&angle, violation)) in row.iter().zip(violations).enumerate() {
            *violation = limits.violation(k, angle);
        }
    }
    Ok(())
}

/// Each angle wrapped to `(-pi, pi]` (NaN stays NaN): [`crate::limits::wrap`] over an array.
pub fn wrap_into(angles: &[f64], out: &mut [f64]) -> Result<()> {
    check_output("wrapped", out.len(), angles.len())?;
    for (wrapped, &angle) in out.iter_mut().zip(angles) {
        *wrapped = crate::limits::wrap(angle);
    }
    Ok(())
}
