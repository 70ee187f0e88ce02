//! Yoshikawa's manipulability `m = sqrt(det(J J^T))` of the end-effector position, from the joint
//! points alone (no trigonometry), accurate near singular poses.

use crate::chain::Vec2;
use crate::error::{Error, Result};

/// Which angles the Jacobian differentiates by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wrt {
    /// Link angles `q` (the paper's): column `i` is `l_i (-sin q_i, cos q_i)`.
    Link,
    /// Joint angles `theta`: column `k` is the sum of the link columns `k..n`.
    Joint,
}

impl Wrt {
    /// Parses `"link"` or `"joint"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "link" => Ok(Self::Link),
            "joint" => Ok(Self::Joint),
            other => Err(Error::BadOption {
                arg: "wrt",
                allowed: "'link' or 'joint'",
                got: format!("{other:?}"),
            }),
        }
    }
}

/// Manipulability of the pose with joint points `points` (`n + 1`, base first).
///
/// ```
/// use planarik::{manipulability::{of_points, Wrt}, Vec2};
/// // Two unit links at a right angle: J has orthogonal unit columns, so m = 1.
/// let p = [Vec2::zeros(), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0)];
/// assert!((of_points(&p, Wrt::Link) - 1.0).abs() < 1e-15);
/// // A stretched arm is singular: exactly 0, not NaN.
/// let s = [Vec2::zeros(), Vec2::new(1.0, 0.0), Vec2::new(3.0, 0.0)];
/// assert_eq!(of_points(&s, Wrt::Joint), 0.0);
/// ```
pub fn of_points(points: &[Vec2], wrt: Wrt) -> f64 {
    let n = points.len() - 1;
    let end = points[n];
    match wrt {
        // Columns of J are the link vectors turned by 90 degrees; det(J J^T) is unchanged by
        // that rotation, so the link vectors themselves serve as columns.
        Wrt::Link => of_columns(points.windows(2).map(|pair| pair[1] - pair[0])),
        Wrt::Joint => of_columns(points[..n].iter().map(|&p| end - p)),
    }
}

/// `sqrt(det(A A^T))` for the `2 x n` matrix `A` with the given columns.
///
/// Gram-Schmidt on the two rows: `m = |u| |v - (u.v / u.u) u|` with `u` the longer row. The
/// textbook `sqrt(|u|^2 |v|^2 - (u.v)^2)` cancels catastrophically near singular poses (about
/// 1e-6 absolute, even NaN); here the residual is formed row entry by row entry (about 1e-14).
fn of_columns<I: Iterator<Item = Vec2> + Clone>(columns: I) -> f64 {
    let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
    for c in columns.clone() {
        xx += c.x * c.x;
        yy += c.y * c.y;
        xy += c.x * c.y;
    }
    let (long, swap) = if xx >= yy { (xx, false) } else { (yy, true) };
    if long == 0.0 {
        return 0.0;
    }
    let ratio = xy / long;
    let residual: f64 = columns
        .map(|c| {
            let (u, v) = if swap { (c.y, c.x) } else { (c.x, c.y) };
            let r = v - ratio * u;
            r * r
        })
        .sum();
    (long * residual).sqrt()
}
