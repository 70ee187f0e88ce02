//! Yoshikawa's manipulability on poses with known values.

mod common;

use common::{Chain, Wrt};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};

fn of(chain: &Chain, q: &[f64], wrt: Wrt) -> f64 {
    common::manipulability(chain, q, wrt)
}

#[test]
fn paper_initial_pose() {
    let arm = Chain::new(&[4.0, 3.5, 3.0, 2.5, 2.0]).unwrap();
    let q0 = [150.0_f64, 90.0, 80.0, 60.0, 40.0].map(f64::to_radians);
    assert!((of(&arm, &q0, Wrt::Link) - 22.5004).abs() < 5e-5);
}

#[test]
fn maximum_with_link_angles_is_half_the_sum_of_squares() {
    // m^2 = ((sum l^2)^2 - |sum l^2 e^{2iq}|^2) / 4: maximal when the doubled angles balance.
    let two = Chain::new(&[1.0, 1.0]).unwrap();
    assert!((of(&two, &[0.3, 0.3 + FRAC_PI_2], Wrt::Link) - 1.0).abs() < 1e-15);
    let three = Chain::new(&[1.0, 1.0, 1.0]).unwrap();
    assert!((of(&three, &[0.0, FRAC_PI_3, 2.0 * FRAC_PI_3], Wrt::Link) - 1.5).abs() < 1e-15);
}

#[test]
fn stretched_arm_is_singular_zero_not_nan() {
    let arm = Chain::new(&[4.0, 3.5, 3.0, 2.5, 2.0]).unwrap();
    for angle in [0.0, 0.7, FRAC_PI_2, -2.9] {
        for wrt in [Wrt::Link, Wrt::Joint] {
            let m = of(&arm, &[angle; 5], wrt);
            assert!(m.is_finite() && m.abs() < 1e-13, "angle {angle}: m = {m:e}");
        }
    }
}

#[test]
fn joint_angles_measure_differs_from_link_angles_measure() {
    // For two links both measures are l_1 l_2 |sin(q_2 - q_1)|.
    let arm = Chain::new(&[1.0, 1.0]).unwrap();
    let q = [0.0, 2.0 * FRAC_PI_3];
    let link = of(&arm, &q, Wrt::Link);
    let joint = of(&arm, &q, Wrt::Joint);
    assert!((link - (2.0 * FRAC_PI_3).sin()).abs() < 1e-15);
    assert!((joint - (2.0 * FRAC_PI_3).sin()).abs() < 1e-15);
    let three = Chain::new(&[1.0, 1.0, 1.0]).unwrap();
    let q3 = [0.0, FRAC_PI_2, FRAC_PI_2];
    // Not for three: link vectors (1,0),(0,1),(0,1) give sqrt(2); suffix sums (1,2),(0,2),(0,1)
    // give sqrt(5).
    assert!((of(&three, &q3, Wrt::Link) - 2.0_f64.sqrt()).abs() < 1e-15);
    assert!((of(&three, &q3, Wrt::Joint) - 5.0_f64.sqrt()).abs() < 1e-14);
}
