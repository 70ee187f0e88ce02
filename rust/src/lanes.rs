//! The sweep for `LANES` targets at once. The sweep is a chain of roots and divisions, each
//! waiting on the last; interleaving independent rows keeps the processor busy meanwhile. Each
//! lane does what the scalar [`solve_points`](crate::sweep::solve_points) does, operation for
//! operation, so results are bitwise the same; the one case left to the scalar sweep is a joint
//! that sits exactly on its moved neighbour (no direction to move it in).

use crate::chain::{Chain, Vec2};
use crate::geometry::length;
use crate::sweep::{boundary, close, fold_with, onto_boundary, reach, Status};

/// Rows solved together.
pub const LANES: usize = 4;

/// Solves the targets of `LANES` rows from their seed points `old[lane]` into `new[joint][lane]`.
///
/// Returns each lane's status, or `None` for a lane the scalar sweep must solve (its `new`
/// entries are then meaningless, as are those of an unreachable lane).
pub fn solve_lanes(
    chain: &Chain,
    old: [&[Vec2]; LANES],
    targets: [Vec2; LANES],
    clamp: bool,
    new: &mut [[Vec2; LANES]],
) -> [Option<Status>; LANES] {
    let n = chain.n();
    debug_assert!(new.len() == n + 1 && old.iter().all(|o| o.len() == n + 1));
    let mut status = [Some(Status::Solved); LANES];
    // Lanes whose remaining joints are already placed (folded, unreachable or left to scalar).
    let mut done = [false; LANES];
    for lane in 0..LANES {
        let goal = reach(chain, targets[lane], old[lane][n]);
        new[n][lane] = goal.point;
        if !goal.reachable {
            status[lane] = Some(if clamp {
                Status::Clamped
            } else {
                Status::Unreachable
            });
            done[lane] = !clamp;
        }
        if let (false, Some(side)) = (done[lane], goal.side) {
            fold_lane(chain, n, side, new, lane);
            done[lane] = true;
        }
    }
    for k in (2..n).rev() {
        let link = chain.length(k + 1);
        for lane in 0..LANES {
            let next = new[k + 1][lane];
            let offset = old[lane][k] - next;
            let len = length(offset);
            let candidate = next + offset * (link / len);
            if done[lane] {
                continue;
            }
            if len == 0.0 {
                (status[lane], done[lane]) = (None, true);
            } else if let Some(side) = boundary(chain, k, candidate) {
                new[k][lane] = onto_boundary(chain, k, side, next, link, old[lane][k]);
                fold_lane(chain, k, side, new, lane);
                done[lane] = true;
            } else {
                new[k][lane] = candidate;
            }
        }
    }
    for lane in 0..LANES {
        if !done[lane] {
            new[1][lane] = close(chain, new[2][lane], old[lane][1]);
            new[0][lane] = Vec2::zeros();
        }
    }
    status
}

/// Folds lane `lane` below joint `k` (see the scalar sweep's `fold`).
fn fold_lane(
    chain: &Chain,
    k: usize,
    side: crate::sweep::Boundary,
    new: &mut [[Vec2; LANES]],
    lane: usize,
) {
    let top = new[k][lane];
    fold_with(chain, k, side, top, |j, point| new[j][lane] = point);
}
