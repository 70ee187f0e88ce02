//! The entry point over poses and a scene: how near each pose comes to the obstacles and to
//! itself ([`crate::scene::nearest`]), rows in parallel (each row alone: the same bits on any
//! number of threads).

use super::check_output;
use crate::chain::Chain;
use crate::engine::Run;
use crate::error::Result;
use crate::kernel::joint_points_of;
use crate::lanes::P;
use crate::layout::{pose_rows, ArrayRef};
use crate::parallel::{block_rows, for_each_block, Rows};
use crate::scene::{nearest, Scene};

/// Where [`clearance_into`] writes, one entry per pose: the signed distance, what it is to
/// (0 an obstacle, 1 a link, -1 nothing to measure), the link and the obstacle or other link
/// (-1 when nothing).
pub struct ClearanceOut<'a> {
    /// The signed distance (negative: overlap), user units.
    pub distance: &'a mut [f64],
    /// 0 obstacle, 1 link pair, -1 none.
    pub kind: &'a mut [i64],
    /// The link nearest (the lower of a pair).
    pub link: &'a mut [i64],
    /// The obstacle's number (circles first) or the other link.
    pub other: &'a mut [i64],
}

/// The nearest obstacle or link pair of one pose, link angles `q` `(n,)`, in `scene` (the
/// user's units; measured in the chain's, see [`clearance_into`]).
pub fn nearest_pose(chain: &Chain, q: &[f64], scene: &Scene) -> Result<crate::scene::Nearest> {
    scene.check_links(chain.n())?;
    let mut lanes = vec![P::<1>::zero(); chain.n() + 1];
    joint_points_of(chain, q, &mut lanes);
    let points: Vec<[f64; 2]> = lanes.iter().map(|p| [p.x.0[0], p.y.0[0]]).collect();
    let mut found = nearest(&scene.scaled(1.0 / chain.scale()), &points);
    found.distance *= chain.scale();
    Ok(found)
}

/// The nearest obstacle or link pair of each pose of `q` `(..., n)` (link angles) in `scene`.
pub fn clearance_into(
    chain: &Chain,
    q: ArrayRef<'_>,
    scene: &Scene,
    run: &Run<'_>,
    out: ClearanceOut<'_>,
) -> Result<()> {
    let n = chain.n();
    let rows = pose_rows(n, q)?;
    scene.check_links(n)?;
    for (arg, len) in [
        ("distance", out.distance.len()),
        ("kind", out.kind.len()),
        ("link", out.link.len()),
        ("other", out.other.len()),
    ] {
        check_output(arg, len, rows)?;
    }
    let obstacles = scene.circles.len() + scene.polygons.len();
    let out = (
        Rows::new(out.distance, 1),
        Rows::new(out.kind, 1),
        (Rows::new(out.link, 1), Rows::new(out.other, 1)),
    );
    let cost = 1 + (obstacles + n) / 4; // a pose's distances, in link-solves (roughly)
    let scale = chain.scale();
    // Measured in the chain's internal units (points of order 1: no square overflows), the
    // distance scaled back (exact: the scale is a power of 2).
    let inside = scene.scaled(1.0 / scale);
    for_each_block(
        run.threads,
        run.interrupted,
        out,
        block_rows(cost),
        |first, (distance, kind, (link, other)), _| {
            let mut lanes = vec![P::<1>::zero(); n + 1];
            let mut points = vec![[0.0; 2]; n + 1];
            for (row, d) in distance.data.iter_mut().enumerate() {
                let b = first + row;
                joint_points_of(chain, &q.data[b * n..(b + 1) * n], &mut lanes);
                for (point, lane) in points.iter_mut().zip(&lanes) {
                    *point = [lane.x.0[0], lane.y.0[0]];
                }
                let found = nearest(&inside, &points);
                *d = found.distance * scale;
                let (k, l, o) = match found.kind {
                    Some(what) => (what as i64, found.link as i64, found.other as i64),
                    None => (-1, -1, -1),
                };
                kind.data[row] = k;
                link.data[row] = l;
                other.data[row] = o;
            }
        },
    )
}
