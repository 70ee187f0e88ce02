//! Each term of the objective (`Goal::evaluate`) on its own, against formulas written apart from
//! it: log manipulability (link and joint measure) by Cauchy-Binet (`kernel/tests.rs`), the limit
//! margin and the rest term as plain sums of squares; their gradients against finite differences of those formulas,
//! and their values against hand-computed ones.

use super::{Goal, Objective, Scored};
use crate::chain::{Chain, Vec2};
use crate::kernel::tests::{det_by_cauchy_binet, Numbers};
use crate::kernel::{joint_points_of, Wrt};
use crate::lanes::{F, P};
use crate::limits::Limits;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Link angles of joint angles: prefix sums.
fn link_angles(theta: &[f64]) -> Vec<f64> {
    theta
        .iter()
        .scan(0.0, |sum, t| {
            *sum += t;
            Some(*sum)
        })
        .collect()
}

/// `Goal::evaluate` of `objective` on the arm at joint angles `theta`: value and gradient.
fn evaluate(
    lengths: &[f64],
    limits: Option<&Limits>,
    objective: &Objective,
    theta: &[f64],
) -> (f64, Vec<f64>) {
    let n = theta.len();
    let chain = Chain::new(lengths).unwrap();
    assert_eq!(chain.scale(), 1.0); // internal units are the lengths given
    let mut points = vec![P::zero(); n + 1];
    joint_points_of(&chain, &link_angles(theta), &mut points);
    let scored = Scored {
        chain: &chain,
        limits,
        objective,
        target: Vec2::zeros(),
    };
    let (mut lanes, mut g) = (vec![F([0.0]); n], vec![0.0; n]);
    let value = scored.evaluate(theta, &points, &mut lanes, &mut g);
    (value, g)
}

/// `log m = log sqrt(det J J^T)`, the determinant by Cauchy-Binet from libm trigonometry.
fn log_manipulability(lengths: &[f64], theta: &[f64], wrt: Wrt) -> f64 {
    0.5 * det_by_cauchy_binet(lengths, &link_angles(theta), wrt).ln()
}

/// Step of the finite differences, radians.
const H: f64 = 1e-3;

/// `df/dx_k` by central differences at `H` and `H / 2`, Richardson-extrapolated, and an error
/// estimate. Central differences err by `c h^2 + O(h^4)` plus rounding `~ eps |f| / h`; the
/// extrapolation `(4 D(H/2) - D(H)) / 3` cancels the `h^2` term, so its error is far below
/// `|D(H/2) - D(H)| = 3/4 c H^2` wherever the expansion holds, and its rounding is about
/// `3 eps |f| / H`, 4e-13 |f|. A gradient that agrees to that estimate plus `1e-10 max(1, |df|)`
/// is right to the accuracy differences can tell; a wrong term is off by O(1).
fn derivative(f: &dyn Fn(&[f64]) -> f64, x: &[f64], k: usize) -> (f64, f64) {
    let central = |h: f64| {
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[k] += h;
        minus[k] -= h;
        (f(&plus) - f(&minus)) / (2.0 * h)
    };
    let (coarse, fine) = (central(H), central(0.5 * H));
    ((4.0 * fine - coarse) / 3.0, (fine - coarse).abs())
}

/// Asserts `g` is the gradient of `f` at `x` (see [`derivative`]).
fn assert_gradient(f: &dyn Fn(&[f64]) -> f64, x: &[f64], g: &[f64], what: &str) {
    for (k, &gradient) in g.iter().enumerate() {
        let (difference, error) = derivative(f, x, k);
        let tolerance = error + 1e-10 * difference.abs().max(1.0);
        assert!(
            (gradient - difference).abs() <= tolerance,
            "{what}, joint {k}: {gradient} vs {difference} (tolerance {tolerance:e})"
        );
    }
}

#[test]
fn two_links_give_log_l1_l2_sin_theta2_and_its_cotangent() {
    // Both measures: the one cross product is l1 l2 sin(q2 - q1) = l1 l2 sin(theta_2).
    let lengths = [1.5, 0.5];
    for wrt in [Wrt::Link, Wrt::Joint] {
        let objective = Objective::new(2, Some(wrt), 0.0, None, 0.0).unwrap();
        for theta in [[0.3, 1.0], [-2.0, 2.5], [1.0, -0.4], [0.0, FRAC_PI_2]] {
            let (value, g) = evaluate(&lengths, None, &objective, &theta);
            let expected = (0.75 * theta[1].sin().abs()).ln();
            assert!(
                (value - expected).abs() <= 1e-14,
                "{wrt:?} {theta:?}: {value}"
            );
            assert!(g[0].abs() <= 1e-14, "{wrt:?} {theta:?}: {g:?}");
            let cot = theta[1].cos() / theta[1].sin();
            assert!((g[1] - cot).abs() <= 1e-13, "{wrt:?} {theta:?}: {g:?}");
        }
    }
}

#[test]
fn log_manipulability_matches_cauchy_binet_and_its_differences() {
    let mut random = Numbers::new(51);
    for n in [3, 4, 6, 9] {
        let lengths: Vec<f64> = (0..n).map(|_| random.between(0.5, 2.0)).collect();
        for wrt in [Wrt::Link, Wrt::Joint] {
            let objective = Objective::new(n, Some(wrt), 0.0, None, 0.0).unwrap();
            let f = |theta: &[f64]| log_manipulability(&lengths, theta, wrt);
            for _ in 0..25 {
                let theta: Vec<f64> = (0..n).map(|_| random.between(-PI, PI)).collect();
                let (value, g) = evaluate(&lengths, None, &objective, &theta);
                let expected = f(&theta);
                // The kernel's careful determinant and Cauchy-Binet differ by roundings of
                // the n^2 cross products: relative 1e-12 away from a singular pose.
                assert!(
                    (value - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                    "{wrt:?}: {value} vs {expected}"
                );
                assert_gradient(&f, &theta, &g, &format!("n={n} {wrt:?}"));
            }
        }
    }
}

#[test]
fn the_link_bound_is_reached_where_the_doubled_angles_cancel() {
    // Four unit links at 0, pi/2, 0.7, 0.7 + pi/2: sum e^(2iq) = 1 - 1 + e^1.4i - e^1.4i = 0,
    // so m = sum(l^2) / 2 = 2, the bound.
    let lengths = [1.0; 4];
    let q = [0.0, FRAC_PI_2, 0.7, 0.7 + FRAC_PI_2];
    let theta = [q[0], q[1] - q[0], q[2] - q[1], q[3] - q[2]];
    let objective = Objective::new(4, Some(Wrt::Link), 0.0, None, 0.0).unwrap();
    let (value, _) = evaluate(&lengths, None, &objective, &theta);
    assert!((value - 2f64.ln()).abs() <= 1e-14, "{value}");
    let chain = Chain::new(&lengths).unwrap();
    let scored = Scored {
        chain: &chain,
        limits: None,
        objective: &objective,
        target: Vec2::zeros(),
    };
    assert!((scored.bound() - 2f64.ln()).abs() <= 1e-15 && scored.reached(value));
    assert!(!scored.reached(value - 1e-9));
    // Without a measure there is nothing to gain: the bound is 0, the value of no term.
    let nothing = Objective::new(4, None, 0.0, None, 0.0).unwrap();
    let scored = Scored {
        objective: &nothing,
        ..scored
    };
    assert_eq!(scored.bound(), 0.0);
    assert_eq!(
        evaluate(&lengths, None, &nothing, &theta),
        (0.0, vec![0.0; 4])
    );
}

/// Joint limits of six joints: two-sided arcs (one across pi), then a one-sided bound, a free
/// joint and a fixed one, which have no centre and take no part in the margin.
fn six_limits() -> (Limits, [(f64, f64); 3]) {
    let inf = f64::INFINITY;
    let arcs = [(-1.0, 0.5), (3.0, 3.9), (-2.5, 0.5)];
    let mut data: Vec<f64> = arcs.iter().flat_map(|&(lo, hi)| [lo, hi]).collect();
    data.extend([-0.4, inf, -inf, inf, 0.2, 0.2]);
    let limits = Limits::new(6, &data).unwrap();
    // (centre, half span) of the arcs.
    let centres = arcs.map(|(lo, hi)| (0.5 * (lo + hi), 0.5 * (hi - lo)));
    (limits, centres)
}

#[test]
fn the_limit_margin_is_minus_the_squared_offset_over_the_half_span() {
    let (limits, centres) = six_limits();
    let weight = 0.7;
    let objective = Objective::new(6, None, weight, None, 0.0).unwrap();
    let lengths = [1.0, 0.9, 0.8, 0.7, 0.6, 0.5];
    let run = |theta: &[f64]| evaluate(&lengths, Some(&limits), &objective, theta);
    // 0 at every centre, whatever the joints without a centre do; -weight per joint at a bound.
    let mut theta = [centres[0].0, centres[1].0, centres[2].0, 2.0, -3.0, 0.2];
    let (value, g) = run(&theta);
    assert!(
        value.abs() <= 1e-28 && g.iter().all(|d| d.abs() <= 1e-14),
        "{value} {g:?}"
    );
    theta[0] = -1.0;
    assert!((run(&theta).0 + weight).abs() <= 1e-15);
    theta[1] = 3.9 - TAU; // the upper bound of the arc across pi, one turn down
    assert!((run(&theta).0 + 2.0 * weight).abs() <= 1e-14);
    // Off the centres: -weight sum (offset / half)^2, the offsets within pi so no turn is taken
    // off; the gradient against differences of that formula.
    let margin = |theta: &[f64]| {
        -weight
            * centres
                .iter()
                .zip(theta)
                .map(|(&(c, half), t)| ((t - c) / half).powi(2))
                .sum::<f64>()
    };
    let mut random = Numbers::new(53);
    for _ in 0..200 {
        let theta: Vec<f64> = (0..6)
            .map(|k| match centres.get(k) {
                Some(&(c, half)) => c + random.between(-1.3, 1.3) * half,
                None => random.between(-PI, PI),
            })
            .collect();
        let (value, g) = run(&theta);
        assert!((value - margin(&theta)).abs() <= 1e-13, "{value}");
        assert_gradient(&margin, &theta, &g, "limit margin");
        assert!(g[3..].iter().all(|&d| d == 0.0), "{g:?}");
    }
}

#[test]
fn the_rest_term_is_minus_the_squared_wrapped_distance_to_rest() {
    let n = 5;
    let weight = 0.3;
    let rest = vec![0.4, -0.2, 1.5, 1.0, 2.8]; // link angles
    let rest_theta: Vec<f64> = (0..n)
        .map(|k| {
            if k == 0 {
                rest[0]
            } else {
                rest[k] - rest[k - 1]
            }
        })
        .collect();
    let objective = Objective::new(n, None, 0.0, Some(rest), weight).unwrap();
    let lengths = [1.0, 0.9, 0.8, 0.7, 0.6];
    let run = |theta: &[f64]| evaluate(&lengths, None, &objective, theta);
    // 0 at rest, and at rest one turn round; half a radian off costs weight / 4.
    assert_eq!(run(&rest_theta), (0.0, vec![0.0; n]));
    for k in 0..n {
        let mut theta = rest_theta.clone();
        theta[k] += TAU;
        assert!(run(&theta).0.abs() <= 1e-28);
        theta[k] = rest_theta[k] + 0.5;
        let (value, g) = run(&theta);
        assert!((value + 0.25 * weight).abs() <= 1e-15, "joint {k}: {value}");
        assert!((g[k] + weight).abs() <= 1e-15, "joint {k}: {g:?}"); // -2 weight 0.5
                                                                     // pi + 0.1 off is pi - 0.1 off the other way round, and the gradient points that way.
        theta[k] = rest_theta[k] + PI + 0.1;
        let (value, g) = run(&theta);
        assert!(
            (value + weight * (PI - 0.1).powi(2)).abs() <= 1e-14,
            "joint {k}: {value}"
        );
        assert!(
            (g[k] - 2.0 * weight * (PI - 0.1)).abs() <= 1e-14,
            "joint {k}: {g:?}"
        );
    }
    let distance = |theta: &[f64]| {
        -weight
            * theta
                .iter()
                .zip(&rest_theta)
                .map(|(t, r)| (t - r).powi(2))
                .sum::<f64>()
    };
    let mut random = Numbers::new(57);
    for _ in 0..200 {
        let theta: Vec<f64> = rest_theta
            .iter()
            .map(|r| r + random.between(-3.0, 3.0))
            .collect();
        let (value, g) = run(&theta);
        assert!((value - distance(&theta)).abs() <= 1e-13, "{value}");
        assert_gradient(&distance, &theta, &g, "rest");
    }
}

#[test]
fn the_terms_add_up() {
    // Each term is computed on its own above; the full objective is their weighted sum.
    let (limits, _) = six_limits();
    let lengths = [1.0, 0.9, 0.8, 0.7, 0.6, 0.5];
    let rest = vec![0.1, 0.5, 3.2, 3.0, 1.0, 1.2];
    let mut random = Numbers::new(59);
    for wrt in [Wrt::Link, Wrt::Joint] {
        let all = Objective::new(6, Some(wrt), 0.7, Some(rest.clone()), 0.3).unwrap();
        let parts = [
            Objective::new(6, Some(wrt), 0.0, None, 0.0).unwrap(),
            Objective::new(6, None, 0.7, None, 0.0).unwrap(),
            Objective::new(6, None, 0.0, Some(rest.clone()), 0.3).unwrap(),
        ];
        for _ in 0..50 {
            let theta: Vec<f64> = (0..6).map(|_| random.between(-3.0, 3.0)).collect();
            let (value, g) = evaluate(&lengths, Some(&limits), &all, &theta);
            let (mut sum, mut g_sum) = (0.0, vec![0.0; 6]);
            for part in &parts {
                let (v, d) = evaluate(&lengths, Some(&limits), part, &theta);
                sum += v;
                g_sum.iter_mut().zip(&d).for_each(|(s, x)| *s += x);
            }
            assert!(
                (value - sum).abs() <= 1e-13 * sum.abs().max(1.0),
                "{value} vs {sum}"
            );
            for k in 0..6 {
                assert!((g[k] - g_sum[k]).abs() <= 1e-13 * g_sum[k].abs().max(1.0));
            }
        }
    }
}
