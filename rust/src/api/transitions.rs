//! The entry point over plans and a scene: whether the motion into each point of each path is
//! certified clear ([`crate::scene::transition`]), paths in parallel (each alone: the same bits
//! on any number of threads).

use super::check_output;
use crate::chain::Chain;
use crate::engine::Run;
use crate::error::Result;
use crate::layout::{shape_error, ArrayRef};
use crate::parallel::{block_rows, for_each_block, Rows};
use crate::scene::transition::{certified, Certify};
use crate::scene::Scene;

/// For plans `q` `(B, M, n)` (or one, `(M, n)`) from `q0` `(B, n)` (or `(n,)`, shared): into
/// `clear` `(B, M)`, 1 where the straight motion in link angles into point `m` (from the last
/// point before it whose pose is not NaN, or from `q0`) is certified clear of `scene`, else 0.
/// A NaN pose (an unreachable point) is not clear.
pub fn transitions_into(
    chain: &Chain,
    q0: ArrayRef<'_>,
    q: ArrayRef<'_>,
    scene: &Scene,
    run: &Run<'_>,
    clear: &mut [u8],
) -> Result<()> {
    let n = chain.n();
    scene.check_links(n)?;
    let (batch, points) = match q.shape {
        [m, k] if *k == n => (1, *m),
        [b, m, k] if *k == n => (*b, *m),
        _ => {
            return Err(shape_error(
                "q",
                &format!("(M, {n}) or (B, M, {n})"),
                q.shape,
            ))
        }
    };
    let shared = match q0.shape {
        [k] if *k == n => true,
        [b, k] if *k == n && *b == batch => false,
        _ => {
            return Err(shape_error(
                "q0",
                &format!("({n},) or ({batch}, {n})"),
                q0.shape,
            ))
        }
    };
    q0.check_finite("q0")?;
    check_output("clear", clear.len(), batch * points)?;
    if batch * points == 0 {
        return Ok(());
    }
    let cost = points * (1 + (scene.circles.len() + scene.polygons.len() + n) / 2);
    let scene = &scene.scaled(1.0 / chain.scale()); // the chain's units, as the certifier's
    for_each_block(
        run.threads,
        run.interrupted,
        Rows::new(clear, points),
        block_rows(cost),
        |first, rows, stop| {
            let mut work = Certify::new(n);
            for (p, out) in rows.data.chunks_exact_mut(points).enumerate() {
                let b = first + p;
                let mut from = if shared {
                    q0.data
                } else {
                    &q0.data[b * n..(b + 1) * n]
                };
                for (m, slot) in out.iter_mut().enumerate() {
                    if stop.requested() {
                        return;
                    }
                    let to = &q.data[(b * points + m) * n..(b * points + m + 1) * n];
                    if to.iter().any(|x| !x.is_finite()) {
                        *slot = 0;
                        continue;
                    }
                    *slot = u8::from(certified(chain, scene, from, to, &mut work));
                    from = to;
                }
            }
        },
    )
}
