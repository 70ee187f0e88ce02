//! The fast `atan2` against libm's correctly rounded one.

use planarik::fastmath::atan2;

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
    use planarik::fastmath::sin_cos;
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
        let (s, c) = sin_cos(x);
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
    use planarik::fastmath::sin_cos;
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    let (s, c) = sin_cos(f64::NAN);
    assert!(s.is_nan() && c.is_nan());
    assert!(sin_cos(f64::INFINITY).0.is_nan());
}
