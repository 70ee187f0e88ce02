//! Helpers shared by the integration tests: owned-result forms of the entry points.
#![allow(dead_code, unused_imports)]

pub use planarik::{
    ArrayRef, Chain, Error, PlanOut, Redundancy, Run, Seeding, SimdPath, Status, Unreachable, Vec2,
    Wrt,
};

/// Link angles `(B, n)` and statuses `(B,)` of a batch.
#[derive(Debug)]
pub struct Solved {
    pub link_angles: Vec<f64>,
    pub status: Vec<u8>,
}

/// Link angles `(B, M, n)`, manipulability and statuses `(B, M)` of a plan.
#[derive(Debug)]
pub struct Planned {
    pub batch: usize,
    pub link_angles: Vec<f64>,
    pub manipulability: Vec<f64>,
    pub status: Vec<u8>,
}

/// How a test runs a call: threads and, optionally, a SIMD path.
pub fn run(threads: Option<usize>, path: Option<SimdPath>) -> Run<'static> {
    Run {
        threads,
        path,
        ..Run::default()
    }
}

pub fn solve_batch(
    chain: &Chain,
    seeds: ArrayRef<'_>,
    targets: ArrayRef<'_>,
    policy: Unreachable,
    threads: Option<usize>,
) -> planarik::Result<Solved> {
    solve_batch_on(chain, seeds, targets, policy, &run(threads, None))
}

pub fn solve_batch_on(
    chain: &Chain,
    seeds: ArrayRef<'_>,
    targets: ArrayRef<'_>,
    policy: Unreachable,
    run: &Run<'_>,
) -> planarik::Result<Solved> {
    let rows = planarik::solve_rows(chain, seeds, targets)?;
    let mut out = Solved {
        link_angles: vec![0.0; rows * chain.n()],
        status: vec![0; rows],
    };
    planarik::solve_batch_into(
        chain,
        seeds,
        targets,
        policy,
        &Redundancy::NONE,
        run,
        &mut out.link_angles,
        &mut out.status,
    )?;
    Ok(out)
}

pub fn plan_batch(
    chain: &Chain,
    q0: ArrayRef<'_>,
    paths: ArrayRef<'_>,
    seeding: Seeding,
    policy: Unreachable,
    threads: Option<usize>,
) -> planarik::Result<Planned> {
    plan_batch_on(chain, q0, paths, seeding, policy, &run(threads, None))
}

pub fn plan_batch_on(
    chain: &Chain,
    q0: ArrayRef<'_>,
    paths: ArrayRef<'_>,
    seeding: Seeding,
    policy: Unreachable,
    run: &Run<'_>,
) -> planarik::Result<Planned> {
    let (batch, points) = planarik::plan_shape(chain, q0, paths)?;
    let rows = batch * points;
    let mut out = Planned {
        batch,
        link_angles: vec![0.0; rows * chain.n()],
        manipulability: vec![0.0; rows],
        status: vec![0; rows],
    };
    let buffers = PlanOut {
        link_angles: &mut out.link_angles,
        manipulability: &mut out.manipulability,
        status: &mut out.status,
    };
    planarik::plan_batch_into(
        chain,
        q0,
        paths,
        seeding,
        policy,
        &Redundancy::NONE,
        run,
        buffers,
    )?;
    Ok(out)
}

/// Manipulability of one pose.
pub fn manipulability(chain: &Chain, q: &[f64], wrt: Wrt) -> f64 {
    let mut out = [0.0];
    let shape = [q.len()];
    let pose = ArrayRef::new(q, &shape);
    planarik::manipulability_into(chain, pose, wrt, &Run::default(), &mut out).unwrap();
    out[0]
}

/// Solves `target` from link angles `seed`; returns the status and the new joint points.
pub fn solve(chain: &Chain, seed: &[f64], target: Vec2, clamp: bool) -> (Status, Vec<Vec2>) {
    let (status, points, _) = solve_with_angles(chain, seed, target, clamp);
    (status, points)
}

/// [`solve`], with the link angles too.
pub fn solve_with_angles(
    chain: &Chain,
    seed: &[f64],
    target: Vec2,
    clamp: bool,
) -> (Status, Vec<Vec2>, Vec<f64>) {
    let policy = if clamp {
        Unreachable::Clamp
    } else {
        Unreachable::Nan
    };
    let xy = [target.x, target.y];
    let single = planarik::solve_one(
        chain,
        ArrayRef::new(seed, &[seed.len()]),
        ArrayRef::new(&xy, &[2]),
        policy,
        &Redundancy::NONE,
    )
    .unwrap();
    let points = single
        .joint_points
        .chunks_exact(2)
        .map(|p| Vec2::new(p[0], p[1]))
        .collect();
    (single.status, points, single.link_angles)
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
