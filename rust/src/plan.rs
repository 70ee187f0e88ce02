//! Motion planning in batches: every point of many paths, seeded from the initial configuration
//! (the paper's proposal) or from the previous point's solution (the Sheng et al. 2006 baseline).

use crate::batch::{area, check_output, refuse_unreachable, Unreachable};
use crate::chain::{Chain, Vec2};
use crate::error::{Error, Result};
use crate::manipulability::{of_points, Wrt};
use crate::parallel::{block_rows, for_each_block, Rows};
use crate::shapes::{plan_inputs, ArrayRef, Broadcast, PlanInputs};
use crate::solver::RowSolver;
use crate::sweep::{angles_or_nan, solve_points, Status};
use crate::validate::check_finite;

/// Which configuration each path point is solved from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seeding {
    /// Every point from the initial configuration (the paper's proposal).
    Initial,
    /// Each point from the previous point's solution (the Sheng et al. 2006 baseline).
    Previous,
}

impl Seeding {
    /// Parses `"initial"` or `"previous"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "initial" => Ok(Self::Initial),
            "previous" => Ok(Self::Previous),
            other => Err(Error::BadOption {
                arg: "seeding",
                allowed: "'initial' or 'previous'",
                got: format!("{other:?}"),
            }),
        }
    }
}

/// Link angles `(B, M, n)`, manipulability `(B, M)` and statuses `(B, M)` of [`plan_batch`].
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// `B`, the number of paths.
    pub batch: usize,
    /// `M`, the number of points on each path.
    pub points: usize,
    /// Link angles, row-major `(B, M, n)`.
    pub link_angles: Vec<f64>,
    /// Manipulability with respect to the link angles, `(B, M)`.
    pub manipulability: Vec<f64>,
    /// Status codes `(B, M)`.
    pub status: Vec<u8>,
}

/// Plans paths `(M, 2)` or `(B, M, 2)` from initial link angles `q0` `(n,)` or `(B, n)`,
/// seeding every point as `seeding` says. One path and one `q0` plan `B = 1`.
pub fn plan_batch(
    chain: &Chain,
    q0: ArrayRef<'_>,
    paths: ArrayRef<'_>,
    seeding: Seeding,
    policy: Unreachable,
    threads: Option<usize>,
) -> Result<Planned> {
    let PlanInputs { batch, points, .. } = plan_inputs(chain.n(), q0, paths)?;
    let rows = batch * points;
    let mut out = Planned {
        batch,
        points,
        link_angles: vec![0.0; rows * chain.n()],
        manipulability: vec![0.0; rows],
        status: vec![0; rows],
    };
    let buffers = PlanOut {
        link_angles: &mut out.link_angles,
        manipulability: &mut out.manipulability,
        status: &mut out.status,
    };
    plan_batch_into(chain, q0, paths, seeding, policy, threads, buffers)?;
    Ok(out)
}

/// Output buffers of [`plan_batch_into`], row major: `(B, M, n)`, `(B, M)` and `(B, M)`.
#[derive(Debug)]
pub struct PlanOut<'a> {
    /// Link angles.
    pub link_angles: &'a mut [f64],
    /// Manipulability with respect to the link angles.
    pub manipulability: &'a mut [f64],
    /// Status codes.
    pub status: &'a mut [u8],
}

/// [`plan_batch`] into buffers the caller owns.
pub fn plan_batch_into(
    chain: &Chain,
    q0: ArrayRef<'_>,
    paths: ArrayRef<'_>,
    seeding: Seeding,
    policy: Unreachable,
    threads: Option<usize>,
    out: PlanOut<'_>,
) -> Result<()> {
    let n = chain.n();
    let layout = plan_inputs(n, q0, paths)?;
    let rows = layout.batch * layout.points;
    check_output("link_angles", out.link_angles.len(), rows * n)?;
    check_output("manipulability", out.manipulability.len(), rows)?;
    check_output("status", out.status.len(), rows)?;
    check_finite("q0", q0.data, q0.shape)?;
    check_finite("paths", paths.data, paths.shape)?;
    let PlanInputs {
        q0, paths, points, ..
    } = layout;
    if policy == Unreachable::Raise {
        let shared = paths.shared;
        refuse_unreachable(chain, "paths", paths.data, |row| {
            let (b, m) = (row / points.max(1), row % points.max(1));
            if shared {
                vec![m]
            } else {
                vec![b, m]
            }
        })?;
    }
    let clamp = policy == Unreachable::Clamp;
    if rows == 0 {
        return Ok(()); // nothing to split (and chunks of width 0 do not exist)
    }
    let kernel = PlanKernel {
        chain,
        q0,
        paths,
        points,
        clamp,
    };
    match seeding {
        // Every point is independent: parallel over all points of all paths.
        Seeding::Initial => {
            let buffers = (
                Rows::new(out.link_angles, n),
                Rows::new(out.manipulability, 1),
                Rows::new(out.status, 1),
            );
            for_each_block(threads, buffers, block_rows(n + 1), |first, block| {
                kernel.initial(first, block)
            })
        }
        // Each path is a chain of dependent solves: parallel over paths.
        Seeding::Previous => {
            let buffers = (
                Rows::new(out.link_angles, points * n),
                Rows::new(out.manipulability, points),
                Rows::new(out.status, points),
            );
            let grain = block_rows(points.max(1) * (n + 1));
            for_each_block(threads, buffers, grain, |first, block| {
                kernel.previous(first, block)
            })
        }
    }
}

/// Solves one target into `new` and writes its link angles (NaN when unreachable).
#[inline]
fn solve_row(
    chain: &Chain,
    old: &[Vec2],
    target: Vec2,
    clamp: bool,
    new: &mut [Vec2],
    q: &mut [f64],
) -> Status {
    let status = solve_points(chain, old, target, clamp, new);
    angles_or_nan(status, new, q);
    status
}

/// The manipulability (link angles) of solved joint points, or NaN for an unreachable target.
#[inline]
fn measure(chain: &Chain, status: Status, points: &[Vec2]) -> f64 {
    if status == Status::Unreachable {
        f64::NAN
    } else {
        of_points(points, Wrt::Link) * area(chain)
    }
}

/// The per-block work of [`plan_batch`].
struct PlanKernel<'a> {
    chain: &'a Chain,
    q0: Broadcast<'a>,
    paths: Broadcast<'a>,
    points: usize,
    clamp: bool,
}

type PlanBlock<'b> = (Rows<'b, f64>, Rows<'b, f64>, Rows<'b, u8>);

impl PlanKernel<'_> {
    /// Rows are single path points `first..`; the seed's joint points are computed once per
    /// path (once in all when the paths share `q0`).
    fn initial(&self, first: usize, (q, m, status): PlanBlock<'_>) {
        let points = self.points;
        let mut solver = RowSolver::new(self.chain, self.clamp).keeping_points();
        let seed = |row: usize| {
            let b = row / points;
            (if self.q0.shared { 0 } else { b }, self.q0.row(b))
        };
        let target = |row: usize| {
            let xy = &self.paths.row(row / points)[2 * (row % points)..];
            self.chain.internal(Vec2::new(xy[0], xy[1]))
        };
        let rows = first..first + status.data.len();
        solver.run(rows, seed, target, q.data, |row, code, joints| {
            m.data[row - first] = measure(self.chain, code, joints);
            status.data[row - first] = code as u8;
        });
    }

    /// Rows are whole paths `first..`; each point is seeded from the last solved one.
    fn previous(&self, first: usize, (q, m, status): PlanBlock<'_>) {
        let n = self.chain.n();
        let mut old = vec![Vec2::zeros(); n + 1];
        let mut new = vec![Vec2::zeros(); n + 1];
        let (points, width) = (self.points, self.points * n);
        let paths = q
            .data
            .chunks_exact_mut(width)
            .zip(m.data.chunks_exact_mut(points));
        for (r, ((q_path, m_path), status_path)) in
            paths.zip(status.data.chunks_exact_mut(points)).enumerate()
        {
            let b = first + r;
            self.chain.joint_points(self.q0.row(b), &mut old);
            let path = self.paths.row(b);
            for point in 0..points {
                let target = self
                    .chain
                    .internal(Vec2::new(path[2 * point], path[2 * point + 1]));
                let q_row = &mut q_path[point * n..(point + 1) * n];
                let s = solve_row(self.chain, &old, target, self.clamp, &mut new, q_row);
                status_path[point] = s as u8;
                m_path[point] = measure(self.chain, s, &new);
                if s != Status::Unreachable {
                    old.copy_from_slice(&new); // an unreachable point is skipped as a seed
                }
            }
        }
    }
}
