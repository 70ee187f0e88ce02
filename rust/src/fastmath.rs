//! `atan2` for the sweep's output angles, several times faster than glibc's.
//!
//! glibc's `atan2` is correctly rounded, with slow paths that make it a third of a whole solve.
//! This one uses fdlibm's `atan` polynomial (as in FreeBSD's and musl's libm) after one
//! reduction: with `t = min/max` of the coordinates, `t > tan(pi/8)` becomes
//! `pi/4 + atan((t - 1) / (t + 1))`, so the polynomial sees `|x| <= tan(pi/8) < 7/16`. Every step is
//! a select, not a branch: directions of random links would defeat branch prediction. Accurate
//! to 2 ulp (tested against libm over the whole circle); zeros, infinities and NaN go to libm.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Low parts: `FRAC_PI_4 + PIO4_LO`, `FRAC_PI_2 + PIO2_LO` and `PI + PI_LO` are pi/4, pi/2 and
/// pi to twice f64 precision.
const PIO4_LO: f64 = 3.061_616_997_868_383e-17;
const PIO2_LO: f64 = 6.123_233_995_736_766e-17;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

/// `tan(pi/8) = sqrt(2) - 1`.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// fdlibm's minimax coefficients of `(x - atan(x)) / x^3` in `x^2`, for `|x| < 7/16`.
const AT: [f64; 11] = [
    3.333_333_333_333_293_2e-1,
    -1.999_999_999_987_648_3e-1,
    1.428_571_427_250_346_6e-1,
    -1.111_111_040_546_235_6e-1,
    9.090_887_133_436_507e-2,
    -7.691_876_205_044_83e-2,
    6.661_073_137_387_531e-2,
    -5.833_570_133_790_573e-2,
    4.976_877_994_615_932_4e-2,
    -3.653_157_274_421_691_6e-2,
    1.628_582_011_536_578_2e-2,
];

/// `atan(y / x)` in the quadrant of `(x, y)`, radians in `[-pi, pi]`.
///
/// ```
/// let a = planarik::fastmath::atan2(1.0, -1.0);
/// assert!((a - 0.75 * std::f64::consts::PI).abs() < 1e-15);
/// ```
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let (small, large) = if steep { (ax, ay) } else { (ay, ax) };
    if !(large > 0.0 && large.is_finite()) {
        return y.atan2(x);
    }
    let t = small / large;
    let reduced = t > TAN_PI_8;
    let u = if reduced { (t - 1.0) / (t + 1.0) } else { t };
    let (hi, lo) = if reduced {
        (FRAC_PI_4, PIO4_LO)
    } else {
        (0.0, 0.0)
    };
    let mut angle = hi - ((u * odd_series(u) - lo) - u);
    angle = if steep {
        (FRAC_PI_2 - angle) + PIO2_LO
    } else {
        angle
    };
    angle = if x < 0.0 { (PI - angle) + PI_LO } else { angle };
    angle.copysign(y)
}

/// `(x - atan(x)) / x` for `|x| < 7/16`, split in two interleaved Horner chains.
#[inline]
fn odd_series(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    s1 + s2
}
