//! Joint limits: lower and upper bounds on the joint angles `theta` (`theta_1 = q_1`,
//! `theta_k = q_k - q_(k-1)`), each an arc of the circle, checked once when the arm is built.

use crate::error::{Error, Result};
use std::f64::consts::{PI, TAU};

/// How far past a bound a joint may be and still count as within it, radians: a hundred times
/// the rounding of an angle by the sweep that maps every candidate back onto the target (about
/// `1e-12` near a reach circle, `1e-15` elsewhere), so that a pose put on a bound is not judged
/// outside it by the last bits. The optimiser aims `1e-12` inside; the status, `within` and the
/// Python checks all use this one number.
pub const LIMIT_TOLERANCE: f64 = 1e-10;

/// Validated joint limits of an arm of `n` links, radians.
///
/// Two finite bounds are an arc of the circle, from `lower` counter-clockwise to `upper`: joint
/// `k` is within them when some `theta_k + 2 pi j` lies in `[lower, upper]`, so `[3.0, 3.5]`
/// crosses `pi` and `[-pi, pi]` is the whole circle. With one infinite bound, the angle wrapped
/// to `(-pi, pi]` is compared with the finite one: the arc from the bound to `+-pi`; how far an
/// angle is outside is measured along the circle, so `-pi` and `pi` count as the one angle they
/// are. With two infinite bounds, the joint is free.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// `(lower, upper)` per joint.
    bounds: Vec<(f64, f64)>,
}

impl Limits {
    /// Checks `(n, 2)` row-major bounds: no NaN, `lower <= upper`, a span at most `2 pi`, and a
    /// finite bound beside an infinite one within `[-pi, pi]`.
    ///
    /// ```
    /// use planarik::Limits;
    /// let limits = Limits::new(2, &[f64::NEG_INFINITY, f64::INFINITY, -1.0, 1.0]).unwrap();
    /// assert!(limits.within(1, 0.5) && !limits.within(1, 2.0) && limits.within(0, 9.0));
    /// assert!(limits.within(1, 0.5 + 2.0 * std::f64::consts::PI)); // wrapped first
    /// let across = Limits::new(1, &[3.0, 3.5]).unwrap(); // an arc across pi
    /// assert!(across.within(0, -3.0) && !across.within(0, 2.9));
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
            index: [k, side],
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
            // One finite bound is compared with the angle wrapped to (-pi, pi]: beyond +-pi it
            // keeps no angle, or every angle, and no robot's joint is either.
            const ONE_SIDED: &str = "a bound with +-inf on the other side must lie in [-pi, pi]";
            if upper == f64::INFINITY && lower.is_finite() && lower.abs() > PI {
                return Err(bad(k, 0, ONE_SIDED));
            }
            if lower == f64::NEG_INFINITY && upper.is_finite() && upper.abs() > PI {
                return Err(bad(k, 1, ONE_SIDED));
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

    /// How far joint angle `theta` of joint `k` (0-based) is outside its bounds, radians (0
    /// within them).
    pub fn violation(&self, k: usize, theta: f64) -> f64 {
        self.excess(k, theta).abs()
    }

    /// By how much `theta` is past joint `k`'s arc ([`Self::arc`]): positive past its end,
    /// negative short of its start (the nearer of the two along the circle), 0 on it. On the
    /// circle, so it does not jump where the wrapped angle does (`-pi` and `pi` are one angle).
    pub(crate) fn excess(&self, k: usize, theta: f64) -> f64 {
        let Some((start, width)) = self.arc(k) else {
            return 0.0;
        };
        let past = along_circle(theta - start); // along the circle from the start, [0, 2 pi)
        if past <= width {
            0.0
        } else if past - width <= TAU - past {
            past - width
        } else {
            past - TAU
        }
    }

    /// The signed offset of `theta` from the middle of joint `k`'s arc over half its span, for
    /// joints with two finite bounds less than `2 pi` apart (0 in the middle, +-1 at a bound).
    pub(crate) fn centred(&self, k: usize, theta: f64) -> Option<(f64, f64)> {
        let (lower, upper) = self.bounds[k];
        let half = 0.5 * (upper - lower);
        (half.is_finite() && half > 0.0 && 2.0 * half < TAU)
            .then(|| (wrap(theta - (lower + half)) / half, half))
    }

    /// Whether joint `k` (0-based) at `theta` is within its limits, to [`LIMIT_TOLERANCE`].
    pub fn within(&self, k: usize, theta: f64) -> bool {
        self.violation(k, theta) <= LIMIT_TOLERANCE
    }

    /// The error for link angles `q` that break these limits: the joint broken the most named,
    /// with its angle, bounds and violation (what a single solve raises for status 3).
    pub fn outside(&self, q: &[f64]) -> Error {
        let theta = |k: usize| if k == 0 { q[0] } else { q[k] - q[k - 1] };
        let (joint, violation) = (0..self.n())
            .map(|k| (k, self.violation(k, theta(k))))
            .fold((0, f64::NEG_INFINITY), |best, this| {
                if this.1 > best.1 {
                    this
                } else {
                    best
                }
            });
        let (lower, upper) = self.bounds[joint];
        Error::OutsideLimits {
            joint,
            theta: wrap(theta(joint)),
            lower,
            upper,
            violation,
        }
    }

    /// Joint `k`'s allowed angles as an arc of the circle, `(start, width)`: from `start`
    /// counter-clockwise by `width` in `[0, 2 pi)`; `None` for a free joint. One finite bound
    /// (in `[-pi, pi]`, checked by [`Self::new`]) is the arc to `+-pi`, what the angle wrapped to
    /// `(-pi, pi]` can meet: an upper bound of exactly `-pi` (or a lower one of `pi`) keeps the
    /// one angle `+-pi`.
    pub(crate) fn arc(&self, k: usize) -> Option<(f64, f64)> {
        let (lower, upper) = self.bounds[k];
        let (start, width) = match (lower.is_finite(), upper.is_finite()) {
            (true, true) => (lower, upper - lower),
            (true, false) => (lower, PI - lower),
            (false, true) => (-PI, upper + PI),
            (false, false) => return None,
        };
        (width < TAU).then_some((start, width))
    }
}

/// Below this size (radians) an angle is reduced by a multiple of `2 pi` computed in floating
/// point, to a few ulps; beyond it by `rem_euclid`, exactly.
const EXACT_REDUCTION: f64 = 1e6;

/// `x` reduced to `[0, 2 pi)`, by a floor instead of `rem_euclid`'s `fmod` (several times
/// slower; this runs for every joint at every check of the optimiser). For the angles that
/// occur (a few turns) the two agree to a few ulps.
#[inline]
pub(crate) fn along_circle(x: f64) -> f64 {
    if (0.0..TAU).contains(&x) {
        return x;
    }
    if x.abs() > EXACT_REDUCTION {
        return x.rem_euclid(TAU); // see `wrap`
    }
    let reduced = x - TAU * (x / TAU).floor();
    if (0.0..TAU).contains(&reduced) {
        reduced
    } else if reduced < 0.0 {
        reduced + TAU // rounding just below 0
    } else if reduced >= TAU {
        0.0 // rounding to 2 pi: the same point as 0
    } else {
        reduced // NaN (or an infinite x) stays NaN
    }
}

/// `theta` wrapped to `(-pi, pi]`: the one wrap of planarik (the Python package's
/// `planarik.angles.wrap` is this function).
pub fn wrap(theta: f64) -> f64 {
    let wrapped = if theta.abs() <= EXACT_REDUCTION {
        theta - TAU * (theta / TAU).round()
    } else {
        // Far out, TAU * round(theta / TAU) is no longer exact enough: fmod is (1e231 rad, a
        // fuzzer's seed, wrapped to 3e215 the cheap way).
        theta.rem_euclid(TAU)
    };
    if wrapped <= -PI {
        wrapped + TAU
    } else if wrapped > PI {
        wrapped - TAU
    } else {
        wrapped
    }
}
#[cfg(test)]
#[path = "limits_tests.rs"]
mod tests;
