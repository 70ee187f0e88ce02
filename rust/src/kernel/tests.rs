//! The kernel's measures against independent formulas: the gradient of log manipulability
//! against central finite differences of the determinant written out by Cauchy-Binet, and
//! the careful determinant against Cauchy-Binet near a singular pose.

use super::{joint_points_of, log_manipulability, manipulability, Wrt};
use crate::chain::Chain;
use crate::lanes::{F, P};

/// A fixed pseudo-random sequence in `[0, 1)` (xorshift), so the tests need no crate.
pub(crate) struct Numbers(u64);

impl Numbers {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// `det(J J^T)` by Cauchy-Binet from libm trigonometry: `sum_{i<j} (u_i x u_j)^2` over the
/// columns (link vectors, or end effector minus joint point).
pub(crate) fn det_by_cauchy_binet(lengths: &[f64], q: &[f64], wrt: Wrt) -> f64 {
    let n = q.len();
    let links: Vec<(f64, f64)> = (0..n)
        .map(|k| (lengths[k] * q[k].cos(), lengths[k] * q[k].sin()))
        .collect();
    let columns: Vec<(f64, f64)> = (0..n)
        .map(|k| match wrt {
            Wrt::Link => links[k],
            Wrt::Joint => links[k..]
                .iter()
                .fold((0.0, 0.0), |s, l| (s.0 + l.0, s.1 + l.1)),
        })
        .collect();
    let mut det = 0.0;
    for i in 0..n {
        for j in i + 1..n {
            let cross = columns[i].0 * columns[j].1 - columns[i].1 * columns[j].0;
            det += cross * cross;
        }
    }
    det
}

fn points_of(chain: &Chain, q: &[f64]) -> Vec<P<1>> {
    let mut points = vec![P::zero(); q.len() + 1];
    joint_points_of(chain, q, &mut points);
    points
}

#[test]
fn the_gradient_of_log_manipulability_matches_central_differences() {
    let mut random = Numbers::new(7);
    for n in [2, 3, 5, 9, 16] {
        let lengths: Vec<f64> = (0..n).map(|_| random.between(0.5, 2.0)).collect();
        let chain = Chain::new(&lengths).unwrap();
        for wrt in [Wrt::Link, Wrt::Joint] {
            for _ in 0..20 {
                let q: Vec<f64> = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
                let mut gradient = vec![F([0.0]); n];
                let log = log_manipulability(&points_of(&chain, &q), wrt, &mut gradient).0[0];
                let exact = 0.5 * det_by_cauchy_binet(&lengths, &q, wrt).ln();
                assert!(
                    (log - exact).abs() <= 1e-11 * exact.abs().max(1.0),
                    "{log} {exact}"
                );
                let h = 1e-5;
                if gradient.iter().any(|g| g.0[0].abs() > 50.0) {
                    continue; // next to a singular pose, where differences are not accurate
                }
                for k in 0..n {
                    let mut plus = q.clone();
                    let mut minus = q.clone();
                    plus[k] += h;
                    minus[k] -= h;
                    let difference = 0.25
                        * (det_by_cauchy_binet(&lengths, &plus, wrt).ln()
                            - det_by_cauchy_binet(&lengths, &minus, wrt).ln())
                        / h;
                    let g = gradient[k].0[0];
                    assert!(
                        (g - difference).abs() <= 1e-6 * difference.abs().max(1.0),
                        "n={n} {wrt:?} joint {k}: {g} vs {difference}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_careful_determinant_stays_accurate_next_to_a_stretched_pose() {
    // A stretched arm bent by eps at the middle joint: m ~ eps, where the textbook
    // xx*yy - xy^2 cancels to about 1e-8 absolute. The reference is Cauchy-Binet with each
    // cross product as l_i l_j sin(q_j - q_i), exact for these angle differences.
    let lengths = [1.0, 2.0, 1.5, 0.5];
    let chain = Chain::new(&lengths).unwrap();
    for eps in [1e-3, 1e-5, 1e-7] {
        let q = [0.3, 0.3, 0.3 + eps, 0.3 + eps];
        let m = manipulability(&points_of(&chain, &q), Wrt::Link).0[0];
        let mut det = 0.0;
        for i in 0..4 {
            for j in i + 1..4 {
                let cross: f64 = lengths[i] * lengths[j] * (q[j] - q[i]).sin();
                det += cross * cross;
            }
        }
        let exact = det.sqrt();
        assert!((m - exact).abs() <= 1e-13, "eps {eps}: {m} vs {exact}");
    }
    let stretched = manipulability(&points_of(&chain, &[0.3; 4]), Wrt::Link).0[0];
    assert!((0.0..1e-14).contains(&stretched));
}

#[test]
fn one_row_forward_kinematics_has_the_bits_of_the_lane_kernel() {
    let mut random = Numbers::new(3);
    for n in [2, 3, 4, 5, 7, 8, 13] {
        let lengths: Vec<f64> = (0..n).map(|_| random.between(0.1, 3.0)).collect();
        let chain = Chain::new(&lengths).unwrap();
        let q: Vec<f64> = (0..n).map(|_| random.between(-40.0, 40.0)).collect();
        let mut lanes = vec![P::<1>::zero(); n + 1];
        super::joint_points(&chain, |i| F([q[i]]), |k, p| lanes[k] = p);
        assert_eq!(points_of(&chain, &q), lanes);
    }
}
