//! Helpers shared by the integration tests.
#![allow(dead_code)]

use planarik::{Chain, Vec2};

/// Solves `target` from link angles `seed`; returns the status and the new joint points.
pub fn solve(
    chain: &Chain,
    seed: &[f64],
    target: Vec2,
    clamp: bool,
) -> (planarik::sweep::Status, Vec<Vec2>) {
    let mut old = vec![Vec2::zeros(); chain.n() + 1];
    chain.joint_points(seed, &mut old);
    let mut new = vec![Vec2::zeros(); chain.n() + 1];
    let status = planarik::sweep::solve_points(chain, &old, target, clamp, &mut new);
    (status, new)
}

/// Asserts every link keeps its length and the end effector is on `target`, to 1e-12 * R_n.
pub fn assert_exact(chain: &Chain, points: &[Vec2], target: Vec2) {
    let tol = 1e-12 * chain.reach();
    assert_eq!(points[0], Vec2::zeros());
    for k in 1..=chain.n() {
        let error = ((points[k] - points[k - 1]).norm() - chain.length(k)).abs();
        assert!(error <= tol, "link {k} off its length by {error:e}");
    }
    let miss = (points[chain.n()] - target).norm();
    assert!(miss <= tol, "end effector misses the target by {miss:e}");
}

/// A small deterministic generator (xorshift64*), so tests need no extra crates.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    /// A uniformly random point of the annulus `inner <= |p| <= outer`.
    pub fn annulus(&mut self, inner: f64, outer: f64) -> Vec2 {
        let r = (self.range(inner * inner, outer * outer)).sqrt();
        let a = self.range(-std::f64::consts::PI, std::f64::consts::PI);
        Vec2::new(r * a.cos(), r * a.sin())
    }
}
