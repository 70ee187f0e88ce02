//! `atan2` and `sin_cos` for the link angles going out of and into the sweep, several times
//! faster than glibc's, to 2 ulp.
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
#[allow(clippy::excessive_precision)] // fdlibm's digits, as published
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
    if !finite_direction(y, x) {
        return y.atan2(x);
    }
    atan2_finite(y, x)
}

/// [`atan2`] of `L` directions at once, lane by lane bitwise the same: written as a loop of
/// selects over lanes, it compiles to vector instructions.
#[inline]
pub fn atan2_lanes<const L: usize>(y: [f64; L], x: [f64; L]) -> [f64; L] {
    let mut angles = [0.0; L];
    let mut special = false;
    for lane in 0..L {
        special |= !finite_direction(y[lane], x[lane]);
        angles[lane] = atan2_finite(y[lane], x[lane]);
    }
    if special {
        for lane in 0..L {
            angles[lane] = atan2(y[lane], x[lane]);
        }
    }
    angles
}

/// Whether `(x, y)` is a nonzero, finite direction (else libm's conventions apply).
#[inline]
fn finite_direction(y: f64, x: f64) -> bool {
    let large = x.abs().max(y.abs());
    large > 0.0 && large.is_finite()
}

/// The angle of a nonzero, finite `(x, y)`.
#[inline]
fn atan2_finite(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let small = if steep { ax } else { ay };
    let large = if steep { ay } else { ax };
    // (t - 1) / (t + 1) with t = small / large, in one division.
    let reduced = small > TAN_PI_8 * large;
    let numerator = if reduced { small - large } else { small };
    let denominator = if reduced { small + large } else { large };
    let u = numerator / denominator;
    let hi = if reduced { FRAC_PI_4 } else { 0.0 };
    let lo = if reduced { PIO4_LO } else { 0.0 };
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

/// Cody-Waite split of pi/2 (fdlibm's): `PIO2_1` has 33 bits, so `k * PIO2_1` is exact for the
/// `|k| < 2^20` used here, and the three parts together carry pi/2 to about 2^-150.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;

/// Above this `|x|` the three-part reduction loses digits: libm reduces those.
const REDUCTION_LIMIT: f64 = 1.0e5;

/// 1.5 * 2^52: adding and subtracting it rounds a double below 2^51 to the nearest integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// fdlibm's minimax coefficients of sin and cos on `[-pi/4, pi/4]`.
#[allow(clippy::excessive_precision)]
const S: [f64; 6] = [
    -1.666_666_666_666_663_2e-1,
    8.333_333_333_322_49e-3,
    -1.984_126_982_985_795e-4,
    2.755_731_370_707_006_8e-6,
    -2.505_076_025_340_686_3e-8,
    1.589_690_995_211_55e-10,
];
#[allow(clippy::excessive_precision)]
const C: [f64; 6] = [
    4.166_666_666_666_660_2e-2,
    -1.388_888_888_887_411e-3,
    2.480_158_728_947_673e-5,
    -2.755_731_435_139_066_3e-7,
    2.087_572_321_298_175e-9,
    -1.135_964_755_778_819_5e-11,
];

/// `(sin x, cos x)`, several times faster than glibc's `sincos` for the link angles of a seed.
///
/// Reduce by the nearest multiple `k` of pi/2, evaluate fdlibm's kernels, and pick the quadrant
/// with selects (no branches, which random angles would mispredict). Accurate to 2 ulp (tested
/// against libm); `|x| > 1e5`, infinities and NaN go to libm.
///
/// ```
/// let (s, c) = planarik::fastmath::sin_cos(2.0);
/// assert!((s - 2f64.sin()).abs() < 1e-16 && (c - 2f64.cos()).abs() < 1e-16);
/// ```
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > REDUCTION_LIMIT {
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = (sin_kernel(r), cos_kernel(r));
    let quadrant = (k as i64) & 3;
    let (sin, cos) = if quadrant & 1 == 1 { (c, s) } else { (s, c) };
    let sin = if quadrant & 2 == 2 { -sin } else { sin };
    let cos = if (quadrant + 1) & 2 == 2 { -cos } else { cos };
    (sin, cos)
}

/// sin on `[-pi/4, pi/4]` (fdlibm's `__kernel_sin` without the tail).
#[inline]
fn sin_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    let v = z * x;
    x + v * (S[0] + z * r)
}

/// cos on `[-pi/4, pi/4]` (fdlibm's `__kernel_cos` without the tail): `1 - z/2` is formed so its
/// rounding error is recovered.
#[inline]
fn cos_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    one_minus + (((1.0 - one_minus) - hz) + z * r)
}
