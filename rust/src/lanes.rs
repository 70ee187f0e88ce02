//! The sweep for `LANES` targets at once. The sweep is a chain of roots and divisions, each
//! waiting on the last; interleaving independent rows keeps the processor busy meanwhile. Only
//! the common case runs in lanes (a reachable target, no joint on a reach circle); a lane that
//! leaves it is handed back to the scalar sweep, so every row's result is bitwise the one
//! [`solve_points`](crate::sweep::solve_points) gives.

use crate::chain::{Chain, Vec2};
use crate::geometry::length;
use crate::sweep::{boundary, close, reach, Reach};

/// Rows solved together.
pub const LANES: usize = 4;

/// Solves the targets of `LANES` rows from their seed points `old[lane]` into `new[joint][lane]`.
///
/// Returns, per lane, whether it was solved here (status solved); a lane that returns `false`
/// must be solved by [`solve_points`](crate::sweep::solve_points), and its `new` entries are
/// meaningless.
pub fn solve_lanes(
    chain: &Chain,
    old: [&[Vec2]; LANES],
    targets: [Vec2; LANES],
    new: &mut [[Vec2; LANES]],
) -> [bool; LANES] {
    let n = chain.n();
    debug_assert!(new.len() == n + 1 && old.iter().all(|o| o.len() == n + 1));
    let mut regular = [true; LANES];
    for lane in 0..LANES {
        new[n][lane] = match reach(chain, targets[lane], old[lane][n]) {
            Reach::Inside(goal) if boundary(chain, n, goal).is_none() => goal,
            _ => {
                regular[lane] = false;
                targets[lane]
            }
        };
    }
    for k in (2..n).rev() {
        let link = chain.length(k + 1);
        let (inner, outer) = (chain.inner(k), chain.outer(k));
        for lane in 0..LANES {
            // The common case of the scalar `place_joint`, without branches.
            let next = new[k + 1][lane];
            let offset = old[lane][k] - next;
            let len = length(offset);
            let placed = next + offset * (link / len);
            let squared = placed.norm_squared();
            let free = squared < outer * outer && (inner == 0.0 || squared > inner * inner);
            regular[lane] &= len > 0.0 && free;
            new[k][lane] = placed;
        }
    }
    for lane in 0..LANES {
        new[1][lane] = close(chain, new[2][lane], old[lane][1]);
        new[0][lane] = Vec2::zeros();
    }
    regular
}
