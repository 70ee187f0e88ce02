//! The batch engine: many targets, many paths, many poses, over flat row-major buffers, in
//! parallel over rows. Inputs are checked before any work; the work shared by rows (the joint
//! points of a seed used by many targets) is done once.

use crate::chain::{Chain, Vec2};
use crate::error::{format_index, Error, Result};
use crate::manipulability::{of_points, Wrt};
use crate::parallel::{block_rows, for_each_block, Rows};
use crate::shapes::{plan_inputs, pose_rows, solve_inputs, ArrayRef, Broadcast, PlanInputs};
use crate::solver::RowSolver;
use crate::sweep::{angles_or_nan, reach, solve_points, Status};
use crate::validate::check_finite;

/// What to do with a target outside the workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unreachable {
    /// Refuse the whole call, naming the first unreachable target.
    Raise,
    /// A row of NaN and status 2.
    Nan,
    /// Solve for the nearest workspace point, status 1.
    Clamp,
}

impl Unreachable {
    /// Parses `"raise"`, `"nan"` or `"clamp"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "raise" => Ok(Self::Raise),
            "nan" => Ok(Self::Nan),
            "clamp" => Ok(Self::Clamp),
            other => Err(Error::BadOption {
                arg: "unreachable",
                allowed: "'raise', 'nan' or 'clamp'",
                got: format!("{other:?}"),
            }),
        }
    }
}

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

/// Link angles `(B, n)` and statuses `(B,)` of [`solve_batch`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// Link angles, row-major `(B, n)`; NaN rows for unreachable targets.
    pub link_angles: Vec<f64>,
    /// Status codes ([`Status`]) `(B,)`.
    pub status: Vec<u8>,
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

/// Solves `targets` `(B, 2)` from `seeds` (link angles, `(n,)` shared by all or `(B, n)`).
pub fn solve_batch(
    chain: &Chain,
    seeds: ArrayRef<'_>,
    targets: ArrayRef<'_>,
    policy: Unreachable,
    threads: Option<usize>,
) -> Result<Solved> {
    let (_, batch) = solve_inputs(chain.n(), seeds, targets)?;
    let mut out = Solved {
        link_angles: vec![0.0; batch * chain.n()],
        status: vec![0; batch],
    };
    solve_batch_into(
        chain,
        seeds,
        targets,
        policy,
        threads,
        &mut out.link_angles,
        &mut out.status,
    )?;
    Ok(out)
}

/// [`solve_batch`] into buffers the caller owns: `link_angles` `(B, n)` and `status` `(B,)`, row
/// major (the binding hands numpy's own arrays, so results need no copy).
pub fn solve_batch_into(
    chain: &Chain,
    seeds: ArrayRef<'_>,
    targets: ArrayRef<'_>,
    policy: Unreachable,
    threads: Option<usize>,
    link_angles: &mut [f64],
    status: &mut [u8],
) -> Result<()> {
    let n = chain.n();
    let (seeds_rows, batch) = solve_inputs(n, seeds, targets)?;
    check_output("link_angles", link_angles.len(), batch * n)?;
    check_output("status", status.len(), batch)?;
    check_finite("seeds", seeds.data, seeds.shape)?;
    check_finite("targets", targets.data, targets.shape)?;
    let (seeds, targets) = (seeds_rows, targets.data);
    if policy == Unreachable::Raise {
        refuse_unreachable(chain, "targets", targets, |row| vec![row])?;
    }
    let clamp = policy == Unreachable::Clamp;
    let buffers = (Rows::new(link_angles, n), Rows::new(status, 1));
    // A shared seed has one key, so its joint points are computed once per block and lane.
    let seed = |row: usize| (if seeds.shared { 0 } else { row }, seeds.row(row));
    let target = |row: usize| chain.internal(Vec2::new(targets[2 * row], targets[2 * row + 1]));
    for_each_block(threads, buffers, block_rows(n + 1), |first, (q, status)| {
        let mut solver = RowSolver::new(chain, clamp);
        let rows = first..first + status.data.len();
        solver.run(rows, seed, target, q.data, |row, code, _| {
            status.data[row - first] = code as u8;
        });
    })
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

/// Manipulability of each pose of `q` `(..., n)` (link angles), shape `q.shape[:-1]` flat.
pub fn manipulability_batch(
    chain: &Chain,
    q: ArrayRef<'_>,
    wrt: Wrt,
    threads: Option<usize>,
) -> Result<Vec<f64>> {
    let mut out = vec![0.0; pose_rows(chain.n(), q.shape)?];
    manipulability_batch_into(chain, q, wrt, threads, &mut out)?;
    Ok(out)
}

/// [`manipulability_batch`] into a buffer the caller owns, one value per pose.
pub fn manipulability_batch_into(
    chain: &Chain,
    q: ArrayRef<'_>,
    wrt: Wrt,
    threads: Option<usize>,
    out: &mut [f64],
) -> Result<()> {
    let n = chain.n();
    let rows = pose_rows(n, q.shape)?;
    check_output("manipulability", out.len(), rows)?;
    check_finite("q", q.data, q.shape)?;
    let q = q.data;
    for_each_block(threads, Rows::new(out, 1), block_rows(n + 1), |first, m| {
        let mut points = vec![Vec2::zeros(); n + 1];
        for (r, value) in m.data.iter_mut().enumerate() {
            let row = first + r;
            chain.joint_points(&q[row * n..(row + 1) * n], &mut points);
            *value = of_points(&points, wrt) * area(chain);
        }
    })
}

/// Joint points of each pose of `q` `(..., n)`: shape `(..., n + 1, 2)` flat.
pub fn forward_kinematics_batch(
    chain: &Chain,
    q: ArrayRef<'_>,
    threads: Option<usize>,
) -> Result<Vec<f64>> {
    let mut out = vec![0.0; pose_rows(chain.n(), q.shape)? * 2 * (chain.n() + 1)];
    forward_kinematics_batch_into(chain, q, threads, &mut out)?;
    Ok(out)
}

/// [`forward_kinematics_batch`] into a buffer the caller owns, `2 (n + 1)` values per pose.
pub fn forward_kinematics_batch_into(
    chain: &Chain,
    q: ArrayRef<'_>,
    threads: Option<usize>,
    out: &mut [f64],
) -> Result<()> {
    let n = chain.n();
    let rows = pose_rows(n, q.shape)?;
    let width = 2 * (n + 1);
    check_output("joint_points", out.len(), rows * width)?;
    check_finite("q", q.data, q.shape)?;
    let q = q.data;
    for_each_block(
        threads,
        Rows::new(out, width),
        block_rows(n + 1),
        |first, xy| {
            let mut points = vec![Vec2::zeros(); n + 1];
            for (r, row_out) in xy.data.chunks_exact_mut(width).enumerate() {
                let row = first + r;
                chain.joint_points(&q[row * n..(row + 1) * n], &mut points);
                for (pair, p) in row_out.chunks_exact_mut(2).zip(&points) {
                    pair.copy_from_slice(&[p.x * chain.scale(), p.y * chain.scale()]);
                }
            }
        },
    )
}

/// Fails unless an output buffer has the `expected` number of entries.
fn check_output(arg: &'static str, len: usize, expected: usize) -> Result<()> {
    if len == expected {
        Ok(())
    } else {
        Err(Error::Shape {
            arg,
            expected: format!("{expected} entries"),
            got: format!("{len} entries"),
        })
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

/// Manipulability is an area (length squared): internal units back to the user's.
#[inline]
fn area(chain: &Chain) -> f64 {
    chain.scale() * chain.scale()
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

/// Fails on the first unreachable point of the flat `(rows, 2)` array `targets`; `index` turns a
/// row into the multi-index the user sees.
fn refuse_unreachable(
    chain: &Chain,
    arg: &'static str,
    targets: &[f64],
    index: impl Fn(usize) -> Vec<usize>,
) -> Result<()> {
    for (row, xy) in targets.chunks_exact(2).enumerate() {
        let target = Vec2::new(xy[0], xy[1]);
        if !reach(chain, chain.internal(target), Vec2::zeros()).reachable {
            let (inner, outer) = chain.workspace();
            return Err(Error::Unreachable {
                arg,
                index: format_index(&index(row)),
                distance: target.x.hypot(target.y),
                inner,
                outer,
            });
        }
    }
    Ok(())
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
        let mut solver = RowSolver::new(self.chain, self.clamp);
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
