//! Many poses at once: manipulability and forward kinematics of link angles `(..., n)`.

use crate::batch::{area, check_output};
use crate::chain::{Chain, Vec2};
use crate::error::Result;
use crate::manipulability::{of_points, Wrt};
use crate::parallel::{block_rows, for_each_block, Rows};
use crate::shapes::{pose_rows, ArrayRef};
use crate::validate::check_finite;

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
