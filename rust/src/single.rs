//! One target from one seed: the fixed cost of a call matters here, so the result carries the
//! joint points the sweep already has, and errors name the singular arguments.

use crate::batch::Unreachable;
use crate::chain::{Chain, Vec2};
use crate::error::{Error, Result};
use crate::shapes::ArrayRef;
use crate::sweep::{link_angles, reach, solve_points, Status};
use crate::validate::{check_finite, shape_error};

/// The solution of one target.
#[derive(Debug, Clone, PartialEq)]
pub struct Single {
    /// Link angles `(n,)`, radians; NaN if unreachable.
    pub link_angles: Vec<f64>,
    /// Joint points `(n + 1, 2)` flat, base first; NaN if unreachable.
    pub joint_points: Vec<f64>,
    /// The status.
    pub status: Status,
}

/// Solves `target` `(2,)` from link angles `seed` `(n,)`, as a row of
/// [`solve_batch`](crate::batch::solve_batch) would.
pub fn solve_one(
    chain: &Chain,
    seed: ArrayRef<'_>,
    target: ArrayRef<'_>,
    policy: Unreachable,
) -> Result<Single> {
    let n = chain.n();
    if seed.shape != [n] {
        return Err(shape_error("seed", &format!("({n},)"), seed.shape));
    }
    if target.shape != [2] {
        return Err(shape_error("target", "(2,)", target.shape));
    }
    check_finite("seed", seed.data, seed.shape)?;
    check_finite("target", target.data, target.shape)?;
    let user_goal = Vec2::new(target.data[0], target.data[1]);
    let goal = chain.internal(user_goal);
    let mut old = vec![Vec2::zeros(); n + 1];
    chain.joint_points(seed.data, &mut old);
    if policy == Unreachable::Raise && !reach(chain, goal, old[n]).reachable {
        return Err(Error::Unreachable {
            arg: "target",
            index: String::new(),
            distance: user_goal.x.hypot(user_goal.y),
            inner: chain.workspace().0,
            outer: chain.workspace().1,
        });
    }
    let mut new = vec![Vec2::zeros(); n + 1];
    let status = solve_points(chain, &old, goal, policy == Unreachable::Clamp, &mut new);
    let mut q = vec![f64::NAN; n];
    let mut points = vec![f64::NAN; 2 * (n + 1)];
    if status != Status::Unreachable {
        link_angles(&new, &mut q);
        for (pair, p) in points.chunks_exact_mut(2).zip(&new) {
            pair.copy_from_slice(&[p.x * chain.scale(), p.y * chain.scale()]);
        }
    }
    Ok(Single {
        link_angles: q,
        joint_points: points,
        status,
    })
}
