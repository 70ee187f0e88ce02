//! The extra starting poses: deterministic functions of the start's index and the limits alone,
//! so results are reproducible and the same for every thread count.

use crate::limits::Limits;
use std::f64::consts::PI;

/// Start `j >= 1`, joint angles into `theta`: a Weyl (additive recurrence) sequence over each
/// joint's range, or the whole circle for a free joint. (The middle of the ranges is already
/// one of the feasibility step's own tries.)
pub(crate) fn extra_start(limits: Option<&Limits>, j: usize, theta: &mut [f64]) {
    for (k, slot) in theta.iter_mut().enumerate() {
        // Fractional parts of square roots of primes: a fixed low-discrepancy direction per joint.
        let alpha = f64::from(PRIMES[k % PRIMES.len()]).sqrt().fract();
        let u = (j as f64 * alpha + 0.5).fract();
        let arc = limits.and_then(|l| l.arc(k));
        *slot = match arc {
            Some((start, width)) => start + u * width.max(0.0),
            None => -PI + u * 2.0 * PI,
        };
    }
}

const PRIMES: [u32; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];
