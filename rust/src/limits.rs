//! Joint limits: lower and upper bounds on the joint angles `theta` (`theta_1 = q_1`,
//! `theta_k = q_k - q_(k-1)`), each an arc of the circle, checked once when the arm is built.

use crate::error::{Error, Result};
use std::f64::consts::{PI, TAU};

/// Validated joint limits of an arm of `n` links, radians.
///
/// Joint `k` is within its limits when its angle, wrapped to `(-pi, pi]`, lies in
/// `[lower, upper]`; an infinite bound leaves that side free.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// `(lower, upper)` per joint.
    bounds: Vec<(f64, f64)>,
}

impl Limits {
    /// Checks `(n, 2)` row-major bounds: no NaN, `lower <= upper`, a span at most `2 pi`.
    ///
    /// ```
    /// use planarik::Limits;
    /// let limits = Limits::new(2, &[f64::NEG_INFINITY, f64::INFINITY, -1.0, 1.0]).unwrap();
    /// assert!(limits.within(1, 0.5) && !limits.within(1, 2.0) && limits.within(0, 9.0));
    /// assert!(limits.within(1, 0.5 + 2.0 * std::f64::consts::PI)); // wrapped first
    /// assert!(Limits::new(2, &[0.0, 1.0, 1.0, 0.0]).is_err()); // lower > upper
    /// ```
    pub fn new(n: usize, data: &[f64]) -> Result<Self> {
        if data.len() != 2 * n {
            return Err(Error::Shape {
                arg: "limits",
                expected: format!("({n}, 2)"),
                got: format!("{} entries", data.len()),
            });
        }
        let bad = |k: usize, side: usize, reason: &'static str| Error::BadLimits {
            index: format!("[{k}, {side}]"),
            value: data[2 * k + side],
            reason,
        };
        let mut bounds = Vec::with_capacity(n);
        for (k, pair) in data.chunks_exact(2).enumerate() {
            let (lower, upper) = (pair[0], pair[1]);
            if lower.is_nan() || lower == f64::INFINITY {
                return Err(bad(k, 0, "must be a number below +inf"));
            }
            if upper.is_nan() || upper == f64::NEG_INFINITY {
                return Err(bad(k, 1, "must be a number above -inf"));
            }
            if lower > upper {
                return Err(bad(k, 1, "is below the lower bound"));
            }
            if lower.is_finite() && upper.is_finite() && upper - lower > TAU {
                return Err(bad(k, 1, "is more than 2 pi above the lower bound"));
            }
            bounds.push((lower, upper));
        }
        Ok(Self { bounds })
    }

    /// The number of joints.
    pub fn n(&self) -> usize {
        self.bounds.len()
    }

    /// `(lower, upper)` of joint `k` (0-based).
    pub fn bounds(&self, k: usize) -> (f64, f64) {
        self.bounds[k]
    }

    /// How far joint angle `theta` of joint `k` (0-based), wrapped to `(-pi, pi]`, is outside
    /// its bounds, radians (0 within them).
    pub fn violation(&self, k: usize, theta: f64) -> f64 {
        let (lower, upper) = self.bounds[k];
        let wrapped = wrap(theta);
        (lower - wrapped).max(wrapped - upper).max(0.0)
    }

    /// Whether joint `k` (0-based) at `theta` is within its limits.
    pub fn within(&self, k: usize, theta: f64) -> bool {
        self.violation(k, theta) == 0.0
    }
}

/// `theta` wrapped to `(-pi, pi]`.
pub(crate) fn wrap(theta: f64) -> f64 {
    let wrapped = theta - TAU * (theta / TAU).round();
    if wrapped <= -PI {
        wrapped + TAU
    } else if wrapped > PI {
        wrapped - TAU
    } else {
        wrapped
    }
}
