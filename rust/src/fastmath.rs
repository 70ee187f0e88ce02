//! `atan2` and `sin_cos` across lanes, for the link angles going out of and into the sweep:
//! several times faster than glibc's, to 2 ulp.
//!
//! Why by hand: glibc's `atan2` is correctly rounded, with slow paths that make it a third of a
//! whole solve, and neither it nor `sin_cos` vectorizes. `atan2` uses fdlibm's `atan` polynomial
//! (as in FreeBSD's and musl's libm) after one reduction: with `t = min/max` of the coordinates,
//! `t > tan(pi/8)` becomes `pi/4 + atan((t - 1) / (t + 1))`, so the polynomial sees
//! `|x| <= tan(pi/8) < 7/16`. `sin_cos` reduces by the nearest multiple of pi/2 (Cody-Waite) and
//! evaluates fdlibm's kernels. Every step is a select, not a branch, so lanes stay together and
//! random directions cost no mispredictions; zeros, infinities, NaN and `|x| > 1e5` go to libm.

use crate::lanes::F;

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI};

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

/// `atan(y / x)` in the quadrant of `(x, y)`, radians in `[-pi, pi]`, lane by lane.
#[inline(always)]
pub(crate) fn atan2<const W: usize>(y: F<W>, x: F<W>) -> F<W> {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay.gt(ax);
    let small = steep.select(ax, ay);
    let large = steep.select(ay, ax);
    // (t - 1) / (t + 1) with t = small / large, in one division.
    let reduced = small.gt(F::splat(TAN_PI_8) * large);
    let numerator = reduced.select(small - large, small);
    let denominator = reduced.select(small + large, large);
    let u = numerator / denominator;
    let hi = reduced.select(F::splat(FRAC_PI_4), F::splat(0.0));
    let lo = reduced.select(F::splat(PIO4_LO), F::splat(0.0));
    let mut angle = hi - ((u * odd_series(u) - lo) - u);
    angle = steep.select((F::splat(FRAC_PI_2) - angle) + F::splat(PIO2_LO), angle);
    let left = x.lt(F::splat(0.0));
    angle = left.select((F::splat(PI) - angle) + F::splat(PI_LO), angle);
    angle = angle.copysign(y);
    // libm's conventions for zero, infinite and NaN directions.
    let special = !(ax.finite() & ay.finite()) | large.eq(F::splat(0.0));
    if special.any() {
        for i in 0..W {
            if special.get(i) {
                angle.0[i] = y.0[i].atan2(x.0[i]);
            }
        }
    }
    angle
}

/// [`atan2`] of one direction.
#[cfg(test)]
fn atan2_one(y: f64, x: f64) -> f64 {
    atan2(F([y]), F([x])).0[0]
}

/// `(x - atan(x)) / x` for `|x| < 7/16`, split in two interleaved Horner chains.
#[inline(always)]
fn odd_series<const W: usize>(x: F<W>) -> F<W> {
    let z = x * x;
    let w = z * z;
    let s1 = z
        * (F::splat(AT[0])
            + w * (F::splat(AT[2])
                + w * (F::splat(AT[4])
                    + w * (F::splat(AT[6]) + w * (F::splat(AT[8]) + w * F::splat(AT[10]))))));
    let s2 = w
        * (F::splat(AT[1])
            + w * (F::splat(AT[3])
                + w * (F::splat(AT[5]) + w * (F::splat(AT[7]) + w * F::splat(AT[9])))));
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

/// `(sin x, cos x)` lane by lane, for the link angles of the seeds.
///
/// Reduce by the nearest multiple `k` of pi/2 and pick the quadrant with selects; `k mod 4` is
/// read off the bits of `x * 2/pi + 1.5 * 2^52`, whose low mantissa bits hold `k`.
#[inline(always)]
pub(crate) fn sin_cos<const W: usize>(x: F<W>) -> (F<W>, F<W>) {
    let special = !x.abs().le(F::splat(REDUCTION_LIMIT)); // NaN too
    let x_in = special.select(F::splat(0.0), x);
    let shifted = x_in * F::splat(FRAC_2_PI) + F::splat(ROUND_MAGIC);
    let k = shifted - F::splat(ROUND_MAGIC);
    let r = ((x_in - k * F::splat(PIO2_1)) - k * F::splat(PIO2_2)) - k * F::splat(PIO2_3);
    let (s, c) = (sin_kernel(r), cos_kernel(r));
    let odd = shifted.bits_test(|b| b & 1 == 1);
    let sin = odd.select(c, s);
    let cos = odd.select(s, c);
    let sin = shifted.bits_test(|b| b & 2 == 2).select(-sin, sin);
    let mut cos = shifted.bits_test(|b| (b + 1) & 2 == 2).select(-cos, cos);
    let mut sin = sin;
    if special.any() {
        for i in 0..W {
            if special.get(i) {
                (sin.0[i], cos.0[i]) = x.0[i].sin_cos();
            }
        }
    }
    (sin, cos)
}

/// sin on `[-pi/4, pi/4]` (fdlibm's `__kernel_sin` without the tail).
#[inline(always)]
fn sin_kernel<const W: usize>(x: F<W>) -> F<W> {
    let z = x * x;
    let w = z * z;
    let r = F::splat(S[1])
        + z * (F::splat(S[2]) + z * F::splat(S[3]))
        + z * w * (F::splat(S[4]) + z * F::splat(S[5]));
    let v = z * x;
    x + v * (F::splat(S[0]) + z * r)
}

/// cos on `[-pi/4, pi/4]` (fdlibm's `__kernel_cos` without the tail): `1 - z/2` is formed so its
/// rounding error is recovered.
#[inline(always)]
fn cos_kernel<const W: usize>(x: F<W>) -> F<W> {
    let z = x * x;
    let w = z * z;
    let r = z * (F::splat(C[0]) + z * (F::splat(C[1]) + z * F::splat(C[2])))
        + w * w * (F::splat(C[3]) + z * (F::splat(C[4]) + z * F::splat(C[5])));
    let hz = F::splat(0.5) * z;
    let one = F::splat(1.0);
    let one_minus = one - hz;
    one_minus + (((one - one_minus) - hz) + z * r)
}

/// [`sin_cos`] of one angle.
#[cfg(test)]
fn sin_cos_one(x: f64) -> (f64, f64) {
    let (s, c) = sin_cos(F([x]));
    (s.0[0], c.0[0])
}

#[cfg(test)]
mod tests {
    //! Against libm's correctly rounded functions, and lane widths against each other.
    use super::{atan2_one as atan2, sin_cos, sin_cos_one, F};

    #[test]
    fn lanes_of_any_width_give_the_same_bits() {
        let xs = [0.3, -2.5, 1e-300, 7.0, -0.0, 3e5, f64::NAN, 1.0];
        let ys = [1.0, 0.0, -4.0, 1e-9, 2.0, -1.0, 0.5, f64::INFINITY];
        let wide = super::atan2(F(ys), F(xs));
        let (s8, c8) = sin_cos(F(xs));
        for i in 0..8 {
            assert_eq!(wide.0[i].to_bits(), atan2(ys[i], xs[i]).to_bits());
            let (s, c) = sin_cos_one(xs[i]);
            assert_eq!(
                (s8.0[i].to_bits(), c8.0[i].to_bits()),
                (s.to_bits(), c.to_bits())
            );
        }
    }

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 {
                i64::MIN - bits
            } else {
                bits
            }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn agrees_with_libm_to_two_ulp_around_the_circle() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0;
        for i in 0..2_000_000 {
            // Directions all around, at lengths over many orders of magnitude, plus near-axis cases.
            let angle = (next() * 2.0 - 1.0) * std::f64::consts::PI;
            let scale = 10f64.powf(next() * 12.0 - 6.0);
            let (mut x, mut y) = (scale * angle.cos(), scale * angle.sin());
            if i % 7 == 0 {
                y *= 1e-9;
            }
            if i % 11 == 0 {
                x *= 1e-12;
            }
            let error = ulps(atan2(y, x), y.atan2(x));
            worst = worst.max(error);
        }
        println!("worst error {worst} ulp");
        assert!(worst <= 2, "worst error {worst} ulp");
    }

    #[test]
    fn special_values_follow_libm() {
        let cases = [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (1.0, -0.0),
            (-1.0, -0.0),
        ];
        for (y, x) in cases {
            assert_eq!(
                atan2(y, x).to_bits(),
                y.atan2(x).to_bits(),
                "atan2({y}, {x})"
            );
        }
        for (y, x) in [(0.0, 1.0), (-0.0, 1.0), (0.0, -1.0), (-0.0, -1.0)] {
            assert_eq!(
                atan2(y, x).to_bits(),
                y.atan2(x).to_bits(),
                "atan2({y}, {x})"
            );
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::INFINITY) == 0.0);
        assert_eq!(atan2(1.0, 1.0), std::f64::consts::FRAC_PI_4);
    }

    #[test]
    fn sin_cos_agrees_with_libm_to_two_ulp() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut worst_sin, mut worst_cos) = (0, 0);
        for i in 0..2_000_000 {
            // Angles as users give them (a few turns either way), near multiples of pi/2, and large.
            let x = match i % 4 {
                0 => (next() * 2.0 - 1.0) * 20.0,
                1 => (i % 64) as f64 * std::f64::consts::FRAC_PI_2 + (next() - 0.5) * 1e-6,
                2 => (next() * 2.0 - 1.0) * 1e-3,
                _ => (next() * 2.0 - 1.0) * 2e5,
            };
            let (s, c) = sin_cos_one(x);
            worst_sin = worst_sin.max(ulps(s, x.sin()));
            worst_cos = worst_cos.max(ulps(c, x.cos()));
        }
        println!("sin worst {worst_sin} ulp, cos worst {worst_cos} ulp");
        assert!(
            worst_sin <= 2 && worst_cos <= 2,
            "sin {worst_sin} ulp, cos {worst_cos} ulp"
        );
    }

    #[test]
    fn sin_cos_special_values() {
        assert_eq!(sin_cos_one(0.0), (0.0, 1.0));
        let (s, c) = sin_cos_one(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        assert!(sin_cos_one(f64::INFINITY).0.is_nan());
    }
}
