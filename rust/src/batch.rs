//! The batch engine: many targets, many paths, many poses, over flat row-major buffers, in
//! parallel over rows. Inputs are checked before any work; the work shared by rows (the joint
//! points of a seed used by many targets) is done once. `solve_batch` lives here, `plan_batch`
//! in [`crate::plan`] and the pose functions in [`crate::poses`], re-exported here.

use crate::chain::{Chain, Vec2};
use crate::error::{format_index, Error, Result};
use crate::parallel::{block_rows, for_each_block, Rows};
use crate::shapes::{solve_inputs, ArrayRef};
use crate::solver::RowSolver;
use crate::sweep::reach;
use crate::validate::check_finite;

pub use crate::plan::{plan_batch, plan_batch_into, PlanOut, Planned, Seeding};
pub use crate::poses::{
    forward_kinematics_batch, forward_kinematics_batch_into, manipulability_batch,
    manipulability_batch_into,
};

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

/// Link angles `(B, n)` and statuses `(B,)` of [`solve_batch`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// Link angles, row-major `(B, n)`; NaN rows for unreachable targets.
    pub link_angles: Vec<f64>,
    /// Status codes ([`Status`]) `(B,)`.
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

/// Fails unless an output buffer has the `expected` number of entries.
pub(crate) fn check_output(arg: &'static str, len: usize, expected: usize) -> Result<()> {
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

/// Manipulability is an area (length squared): internal units back to the user's.
#[inline]
pub(crate) fn area(chain: &Chain) -> f64 {
    chain.scale() * chain.scale()
}

/// Fails on the first unreachable point of the flat `(rows, 2)` array `targets`; `index` turns a
/// row into the multi-index the user sees.
pub(crate) fn refuse_unreachable(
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
