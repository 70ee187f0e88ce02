//! Joint limits against hand-derived values: what `Limits::new` refuses and which entry it
//! names, `within` on both sides of `LIMIT_TOLERANCE`, arcs across `pi`, one-sided bounds at
//! `+-pi` (one angle of the circle), one-sided bounds beyond `+-pi` refused, the continuity of `excess`, and `wrap` and
//! `along_circle` against the remainder computed exactly in integer arithmetic.

use super::{along_circle, wrap, Limits, LIMIT_TOLERANCE};
use crate::error::Error;
use crate::kernel::tests::Numbers;
use std::f64::consts::{PI, TAU};

const INF: f64 = f64::INFINITY;

fn one(lower: f64, upper: f64) -> Limits {
    Limits::new(1, &[lower, upper]).unwrap()
}

/// The entry `Limits::new` names, and its value, or a panic if it accepted the data.
fn refused(n: usize, data: &[f64]) -> ([usize; 2], f64) {
    match Limits::new(n, data) {
        Err(Error::BadLimits { index, value, .. }) => (index, value),
        other => panic!("{data:?}: expected BadLimits, got {other:?}"),
    }
}

/// The distance of two angles along the circle (both in `[-pi, pi]`).
fn circle_gap(a: f64, b: f64) -> f64 {
    let d = a - b;
    if d > PI {
        (d - TAU).abs()
    } else if d < -PI {
        (d + TAU).abs()
    } else {
        d.abs()
    }
}

/// The spacing of doubles at `x > 0`.
fn ulp(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1) - x
}

#[test]
fn bad_bounds_are_refused_naming_the_first_bad_entry() {
    let nan = f64::NAN;
    let (index, value) = refused(2, &[-1.0, 1.0, nan, 1.0]);
    assert_eq!(index, [1, 0]);
    assert!(value.is_nan());
    let (index, value) = refused(3, &[-1.0, 1.0, -1.0, 1.0, 0.0, nan]);
    assert_eq!(index, [2, 1]);
    assert!(value.is_nan());
    // Only the first of two bad joints is named.
    assert_eq!(refused(3, &[0.0, 1.0, nan, 0.0, nan, nan]).0, [1, 0]);
    // +inf cannot start an arc, -inf cannot end one.
    assert_eq!(refused(1, &[INF, INF]), ([0, 0], INF));
    assert_eq!(refused(1, &[-INF, -INF]), ([0, 1], -INF));
    // The wrong way round: named by its upper bound.
    assert_eq!(refused(2, &[0.0, 1.0, 0.5, 0.4]), ([1, 1], 0.4));
    // More than the whole circle: 2 pi is allowed (the f64 TAU is exactly 2 x the f64 PI), one
    // ulp more is not.
    assert!(Limits::new(1, &[-PI, PI]).is_ok());
    assert!(Limits::new(1, &[0.0, TAU]).is_ok());
    let over = f64::from_bits(TAU.to_bits() + 1);
    assert_eq!(refused(1, &[0.0, over]), ([0, 1], over));
    assert_eq!(refused(1, &[-10.0, -3.0]), ([0, 1], -3.0));
    // A span is only measured between two finite bounds (a one-sided bound beyond +-pi is
    // refused for another reason, below); a fixed joint is an arc of width 0.
    assert!(Limits::new(2, &[-1e300, 1e300, 0.0, 1e-300]).is_err());
    assert_eq!(refused(2, &[-1e300, INF, -INF, 1e300]), ([0, 0], -1e300));
    assert!(Limits::new(1, &[0.3, 0.3]).is_ok());
    // (n, 2) entries: three numbers are not the limits of two joints.
    match Limits::new(2, &[0.0, 1.0, 2.0]) {
        Err(Error::Shape { arg, expected, .. }) => {
            assert_eq!((arg, &*expected), ("limits", "(2, 2)"))
        }
        other => panic!("expected a shape error, got {other:?}"),
    }
}

#[test]
fn within_holds_to_the_tolerance_and_not_beyond() {
    // [-1, 1]: theta - lower is computed to an ulp of 2 (4.4e-16), so 1e-14 either side of the
    // tolerance is decided by the tolerance, not by rounding.
    let limits = one(-1.0, 1.0);
    let margin = 1e-14;
    for sign in [1.0, -1.0] {
        assert!(limits.within(0, sign * (1.0 + LIMIT_TOLERANCE - margin)));
        assert!(!limits.within(0, sign * (1.0 + LIMIT_TOLERANCE + margin)));
        assert_eq!(limits.violation(0, sign * 0.999), 0.0);
        assert!((limits.violation(0, sign * 1.5) - 0.5).abs() <= 1e-15);
    }
    // A fixed joint keeps its one angle to the same tolerance.
    let fixed = one(0.3, 0.3);
    assert!(fixed.within(0, 0.3 + 0.5 * LIMIT_TOLERANCE));
    assert!(!fixed.within(0, 0.3 + 2.0 * LIMIT_TOLERANCE));
}

#[test]
fn an_arc_across_pi_holds_the_angles_on_it_in_any_turn() {
    // [3.0, 3.5] runs counter-clockwise through pi: -3.0 is 2 pi - 3.0 = 3.28 on it.
    let limits = one(3.0, 3.5);
    assert_eq!(limits.arc(0), Some((3.0, 0.5)));
    for turns in [-3.0, -1.0, 0.0, 1.0, 5.0] {
        for theta in [3.0, 3.2, PI, -PI, -3.0, 3.5] {
            assert!(
                limits.within(0, theta + turns * TAU),
                "{theta} + {turns} turns"
            );
        }
    }
    // Short of the start by 0.1; past the end (at 2 pi - 2.7 = 3.58) by 2 pi - 6.2.
    assert!((limits.excess(0, 2.9) + 0.1).abs() <= 1e-15);
    assert!((limits.excess(0, -2.7) - (TAU - 6.2)).abs() <= 1e-15);
    assert!((limits.violation(0, -2.7) - (TAU - 6.2)).abs() <= 1e-15);
    // Opposite the arc's middle (3.25 - pi = 0.108) both ends are pi - 0.25 away; just
    // counter-clockwise of it the start is nearer (short of it), just clockwise the end (past).
    let opposite = 3.25 - PI;
    assert!((limits.excess(0, opposite + 1e-9) + (PI - 0.25)).abs() <= 1e-8);
    assert!((limits.excess(0, opposite - 1e-9) - (PI - 0.25)).abs() <= 1e-8);
    // The mirror image crosses -pi.
    let mirror = one(-3.5, -3.0);
    assert!(mirror.within(0, 3.0) && mirror.within(0, PI) && mirror.within(0, 2.9));
    assert!(!mirror.within(0, 2.7) && !mirror.within(0, 3.3)); // -3.58 and -2.98
                                                               // The whole circle is no limit at all.
    let whole = one(-PI, PI);
    assert_eq!(whole.arc(0), None);
    assert!([0.0, PI, -PI, 1e300, -7.5]
        .iter()
        .all(|&t| whole.within(0, t)));
}

#[test]
fn one_sided_bounds_meet_at_pi_which_is_minus_pi() {
    // Lower 3.0: the arc [3.0, pi]. -pi is pi; -pi + 1e-12 is 1e-12 past pi (within the
    // tolerance); -pi + 1e-9 is 1e-9 past, not 2 pi - 3.0 - 1e-9 as a compare of the wrapped
    // angle with 3.0 would say.
    let lower = one(3.0, INF);
    assert!(lower.within(0, PI) && lower.within(0, -PI) && lower.within(0, -PI + 1e-12));
    assert!(!lower.within(0, -PI + 1e-9));
    assert!((lower.violation(0, -PI + 1e-9) - 1e-9).abs() <= 1e-15);
    assert!((lower.excess(0, 2.0) + 1.0).abs() <= 1e-15);
    // Upper -3.0: the arc [-pi, -3.0]; pi - 1e-9 is 1e-9 short of its start.
    let upper = one(-INF, -3.0);
    assert!(upper.within(0, PI) && upper.within(0, -PI) && upper.within(0, PI - 1e-12));
    assert!((upper.excess(0, PI - 1e-9) + 1e-9).abs() <= 1e-15);
    assert!((upper.excess(0, -2.0) - 1.0).abs() <= 1e-15);
    // A bound of exactly +-pi keeps the one angle +-pi.
    for limits in [one(-INF, -PI), one(PI, INF)] {
        assert!(limits.within(0, PI) && limits.within(0, -PI));
        assert!(limits.within(0, PI - 1e-11) && limits.within(0, -PI + 1e-11));
        assert!(!limits.within(0, PI - 1e-9) && !limits.within(0, -PI + 1e-9));
        assert!((limits.violation(0, 0.0) - PI).abs() <= 1e-15);
    }
}

#[test]
fn a_one_sided_bound_beyond_pi_is_refused() {
    // One finite bound is compared with the angle wrapped to (-pi, pi]: beyond +-pi it would
    // keep no angle (upper -4, lower 4) or every angle (lower -4, upper 4). Exactly +-pi is kept.
    let beyond = f64::from_bits(PI.to_bits() + 1);
    for (data, entry) in [
        ([-INF, -4.0], [0, 1]),
        ([4.0, INF], [0, 0]),
        ([-4.0, INF], [0, 0]),
        ([-INF, 4.0], [0, 1]),
        ([-INF, -beyond], [0, 1]),
        ([beyond, INF], [0, 0]),
    ] {
        assert_eq!(refused(1, &data).0, entry, "{data:?}");
    }
    for data in [[-INF, -PI], [PI, INF], [-INF, PI], [-PI, INF]] {
        assert!(Limits::new(1, &data).is_ok(), "{data:?}");
    }
}

#[test]
fn excess_does_not_jump_where_the_wrapped_angle_does() {
    // Steps of h across pi (and once around the circle from there): the excess is a distance
    // along the circle, so it changes by at most h, plus the rounding of theta - start (an ulp
    // of 2 pi). Each arc's middle is far from pi, so its sign does not flip there either.
    let h = 1e-6;
    let arcs = [
        one(3.0, 3.5),
        one(-3.5, -3.0),
        one(3.0, INF),
        one(-INF, -3.0),
        one(-INF, -PI),
        one(-INF, -3.0),
        one(3.0, INF),
        one(-1.0, 0.5),
        one(0.5, 2.0),
    ];
    for (i, limits) in arcs.iter().enumerate() {
        let start = PI - 1e-3;
        let mut last = limits.excess(0, start);
        for j in 1..=2000 {
            let theta = start + j as f64 * h;
            let now = limits.excess(0, theta);
            assert!(
                (now - last).abs() <= h + 1e-14,
                "arc {i} at {theta}: {last} -> {now}"
            );
            last = now;
        }
        // pi and -pi are one angle, in any turn.
        for turns in [-2.0, 0.0, 3.0] {
            let (at_pi, at_minus_pi) = (
                limits.excess(0, PI + turns * TAU),
                limits.excess(0, -PI + turns * TAU),
            );
            assert!((at_pi - at_minus_pi).abs() <= 1e-14, "arc {i}");
        }
    }
    // The violation does not jump anywhere, not even opposite an arc's middle, where the
    // excess changes sign: [-1, 1] is missed by pi - 1 on both sides of pi.
    let limits = one(-1.0, 1.0);
    let mut last = limits.violation(0, -4.0);
    for j in 1..=8000 {
        let now = limits.violation(0, -4.0 + j as f64 * 1e-3);
        assert!((now - last).abs() <= 1e-3 + 1e-14);
        last = now;
    }
    assert!((limits.excess(0, PI) - (PI - 1.0)).abs() <= 1e-15);
}

#[test]
fn the_centre_and_half_span_of_a_two_sided_arc() {
    let limits = Limits::new(5, &[-1.0, 3.0, 3.0, 3.5, 2.0, INF, 0.3, 0.3, -PI, PI]).unwrap();
    // [-1, 3]: centre 1, half span 2.
    for (theta, off) in [
        (1.0, 0.0),
        (3.0, 1.0),
        (-1.0, -1.0),
        (2.0, 0.5),
        (1.0 + TAU, 0.0),
    ] {
        let (got, half) = limits.centred(0, theta).unwrap();
        assert!((got - off).abs() <= 1e-15 && half == 2.0, "{theta}: {got}");
    }
    // Across pi: the centre 3.25 is also 3.25 - 2 pi.
    let (off, half) = limits.centred(1, 3.25 - TAU).unwrap();
    assert!(off.abs() <= 1e-14 && (half - 0.25).abs() <= 1e-15);
    let (off, _) = limits.centred(1, -3.0).unwrap(); // 2 pi - 3 = 3.283: 0.033 past the centre
    assert!((off - (TAU - 3.0 - 3.25) / 0.25).abs() <= 1e-13);
    // One-sided, fixed and whole-circle joints have no centre.
    assert!((2..5).all(|k| limits.centred(k, 0.0).is_none()));
}

/// The f64 `TAU` as `M x 2^-50`: it lies in [4, 8), so its 53-bit significand has exponent 2.
fn tau_significand() -> u128 {
    let bits = TAU.to_bits();
    assert_eq!((bits >> 52) as i64 - 1075, -50);
    u128::from(bits & ((1 << 52) - 1) | (1 << 52))
}

/// `base^exp mod m` (`m < 2^53`, so every product fits in 106 bits).
fn pow_mod(mut base: u128, mut exp: u64, m: u128) -> u128 {
    let mut result = 1 % m;
    base %= m;
    while exp > 0 {
        if exp & 1 == 1 {
            result = result * base % m;
        }
        base = base * base % m;
        exp >>= 1;
    }
    result
}

/// `theta` minus the multiple of the f64 `TAU` that leaves it in `(-pi, pi]`, exactly: for
/// `|theta| >= 8` both are integers times `2^-50` (theta = `m 2^e` with `e >= -49`), so the
/// remainder is an integer remainder, and the result (below `2^53 x 2^-50`) is a double.
fn exact_wrap(theta: f64) -> f64 {
    let bits = theta.abs().to_bits();
    let (significand, exponent) = (
        u128::from(bits & ((1 << 52) - 1) | (1 << 52)),
        (bits >> 52) as i64 - 1075,
    );
    assert!(exponent >= -50 && theta.is_finite(), "{theta}");
    let m = tau_significand();
    let mut r = significand % m * pow_mod(2, (exponent + 50) as u64, m) % m;
    if theta < 0.0 && r != 0 {
        r = m - r;
    }
    // TAU is exactly 2 PI in f64, so (-pi, pi] is (-M/2, M/2] in these units.
    let wrapped = if 2 * r > m {
        r as i128 - m as i128
    } else {
        r as i128
    };
    wrapped as f64 * 2f64.powi(-50)
}

#[test]
fn the_exact_remainder_is_right_on_known_angles() {
    // The integer remainder above, checked where the answer is known without it.
    assert_eq!(exact_wrap(8.0), 8.0 - TAU); // one turn off, exact (Sterbenz)
    assert_eq!(exact_wrap(-8.0), TAU - 8.0);
    assert_eq!(exact_wrap(TAU * 1024.0), 0.0);
    assert_eq!(exact_wrap(TAU * 4.0 + 1.0), 1.0); // 4 TAU + 1 = 26.1, a double: ulp 2^-48
                                                  // PI's significand ends in three zero bits, so 3 PI is a double; (-pi, pi] keeps pi.
    assert_eq!(exact_wrap(3.0 * PI), PI);
    assert_eq!(exact_wrap(-3.0 * PI), PI);
}

#[test]
fn huge_angles_wrap_to_the_exact_remainder() {
    // Beyond 1e6 rad `wrap` reduces by fmod, which is exact. For theta < 0 rem_euclid adds TAU
    // to fmod's negative remainder, also exactly: beyond 8 every double is a multiple of 2^-50,
    // as TAU is, and so is the sum, which is below 8. So the result is the exact remainder.
    for k in [20, 40, 52, 53, 60, 100, 300, 700, 1000, 1021] {
        let turns = TAU * 2f64.powi(k); // exact: a power of two times TAU
        assert_eq!(wrap(turns), 0.0, "2^{k} turns");
        assert_eq!(wrap(-turns), 0.0, "-2^{k} turns");
    }
    let mut random = Numbers::new(41);
    for _ in 0..20_000 {
        let exponent = 1023 + 20 + (random.next() * 1000.0) as u64; // 2^20 .. 2^1019
        let mantissa = (random.next() * (1u64 << 52) as f64) as u64;
        let theta = f64::from_bits(exponent << 52 | mantissa);
        assert_eq!(wrap(theta), exact_wrap(theta), "{theta:e}");
        assert_eq!(wrap(-theta), exact_wrap(-theta), "{:e}", -theta);
    }
    // The fuzzer's seed angle (optimize/tests.rs), which the cheap reduction left at 3e215.
    let seed = -3.0265752975167667e231;
    assert_eq!(wrap(seed), exact_wrap(seed));
}

#[test]
fn moderate_angles_wrap_to_within_one_rounding_of_their_size() {
    // Up to 1e6 rad, `wrap` subtracts TAU x round(theta / TAU): the product is rounded once
    // (half an ulp of itself, at most |theta| + pi), the subtraction and the final +-TAU are
    // exact (Sterbenz). So the error is half an ulp of |theta| + pi: 6e-11 at 1e6 rad.
    let mut random = Numbers::new(43);
    for _ in 0..20_000 {
        let size = 8.0 * (random.next() * (1e6f64 / 8.0).ln()).exp(); // 8 .. 1e6, log-uniform
        for theta in [size, -size] {
            let got = wrap(theta);
            assert!(got > -PI && got <= PI, "{theta}: {got}");
            let bound = 0.5 * ulp(size + PI + 1.0);
            let gap = circle_gap(got, exact_wrap(theta));
            assert!(gap <= bound, "{theta}: {gap:e} > {bound:e}");
        }
    }
    // And below one turn, the exact values a reader can check.
    assert_eq!(wrap(PI), PI);
    assert_eq!(wrap(-PI), PI);
    let above = f64::from_bits(PI.to_bits() + 1);
    let below = f64::from_bits(PI.to_bits() - 1);
    assert_eq!(wrap(above), -below); // pi + u - 2 pi = -(pi - u), exact
    assert_eq!(wrap(0.0), 0.0);
    assert_eq!(wrap(1.0), 1.0);
}

#[test]
fn along_circle_stays_in_zero_to_two_pi() {
    // [0, 2 pi), and the same point of the circle as the exact remainder: beyond 1e6 rad
    // exactly (rem_euclid, as for `wrap`), below to the one rounding of TAU x floor(x / TAU),
    // a product at most |x| + 2 pi in size (the rest is exact: multiples of 2^-50 below 8).
    let mut random = Numbers::new(47);
    for _ in 0..20_000 {
        let size = 8.0 * (random.next() * (1e12f64 / 8.0).ln()).exp();
        for x in [size, -size] {
            let got = along_circle(x);
            assert!((0.0..TAU).contains(&got), "{x}: {got}");
            let exact = exact_wrap(x);
            let bound = if size > 1e6 {
                0.0
            } else {
                0.5 * ulp(size + TAU + 1.0)
            };
            // wrap(got) is exact: got - TAU for got >= pi (Sterbenz).
            let gap = circle_gap(wrap(got), exact);
            assert!(gap <= bound, "{x}: {gap:e} > {bound:e}");
        }
    }
    // Rounding to 2 pi itself gives 0, the same point; a tiny negative angle is that case.
    assert_eq!(along_circle(-1e-300), 0.0);
    assert_eq!(along_circle(3.0), 3.0);
    assert_eq!(along_circle(-PI), PI);
    assert!(along_circle(f64::NAN).is_nan());
}
