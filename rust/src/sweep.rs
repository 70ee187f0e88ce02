//! The geometric sweep for one target (DESIGN.md section 2): walk back from the end effector,
//! putting each joint on the line toward its old position, keep it inside its reach annulus,
//! and close the first two links with a circle intersection.

use crate::chain::{Chain, Vec2};
use crate::fastmath;
use crate::geometry::{nearer_intersection, toward, unit};

/// A target this close to the workspace (relative to the reach `R_n`) counts as on its boundary:
/// it is moved onto the boundary and solved, so that an end effector read off a stretched pose
/// can be solved again.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// The outcome for one target; the numbers are the public status codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Status {
    /// The end effector is on the target.
    Solved = 0,
    /// The target was outside the workspace; the nearest workspace point was solved instead.
    Clamped = 1,
    /// The target was outside the workspace and nothing was solved.
    Unreachable = 2,
}

/// What a target becomes: the point to solve for, whether the target was reachable, and the
/// reach circle that point is on, if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// The target, or the nearest workspace point if it is outside (or within
    /// [`REACH_TOLERANCE`] outside, then counted as reachable).
    pub point: Vec2,
    /// Whether the target is in the workspace (to the tolerance).
    pub reachable: bool,
    /// The circle of the annulus `point` is on. A projected point is on it by construction,
    /// whatever the rounding of its coordinates.
    pub side: Option<Boundary>,
}

/// Classifies `target`; `toward` picks the direction to clamp a target at the origin.
pub fn reach(chain: &Chain, target: Vec2, toward: Vec2) -> Goal {
    let n = chain.n();
    let (inner, outer) = (chain.inner(n), chain.outer(n));
    let slack = REACH_TOLERANCE * outer;
    // Targets come from users: x^2 + y^2 overflows beyond 1e154 (and loses digits below
    // 1e-154), so only such targets pay for `hypot` and a scaled direction.
    let squared = target.norm_squared();
    let distance = if squared.is_finite() && squared >= f64::MIN_POSITIVE {
        squared.sqrt()
    } else {
        target.x.hypot(target.y)
    };
    let onto = |radius: f64, side: Boundary, reachable: bool| {
        let direction = unit(target / target.amax())
            .or_else(|| unit(toward))
            .unwrap_or(Vec2::x());
        Goal {
            point: direction * radius,
            reachable,
            side: Some(side),
        }
    };
    if distance > outer {
        onto(outer, Boundary::Outer, distance <= outer + slack)
    } else if distance < inner {
        onto(inner, Boundary::Inner, distance >= inner - slack)
    } else {
        Goal {
            point: target,
            reachable: true,
            side: boundary(chain, n, target),
        }
    }
}

/// Solves one target from the seed's joint points `old` (`n + 1`, base first) into `new`.
///
/// With `clamp` an unreachable target is replaced by the nearest workspace point
/// ([`Status::Clamped`]); without it `new` is left untouched ([`Status::Unreachable`]).
/// O(n), no iteration, no allocation.
///
/// ```
/// use planarik::{sweep::{solve_points, Status}, Chain, Vec2};
/// let arm = Chain::new(&[1.0, 1.0, 1.0]).unwrap();
/// let mut old = [Vec2::zeros(); 4];
/// arm.joint_points(&[1.0, 0.5, 0.0], &mut old);
/// let mut new = [Vec2::zeros(); 4];
/// let status = solve_points(&arm, &old, Vec2::new(1.5, 1.0), false, &mut new);
/// assert_eq!(status, Status::Solved);
/// assert!((new[3] - Vec2::new(1.5, 1.0)).norm() < 1e-15);
/// for k in 1..4 {
///     assert!(((new[k] - new[k - 1]).norm() - 1.0).abs() < 1e-14);
/// }
/// ```
pub fn solve_points(
    chain: &Chain,
    old: &[Vec2],
    target: Vec2,
    clamp: bool,
    new: &mut [Vec2],
) -> Status {
    let n = chain.n();
    debug_assert!(old.len() == n + 1 && new.len() == n + 1);
    let goal = reach(chain, target, old[n]);
    let status = match (goal.reachable, clamp) {
        (true, _) => Status::Solved,
        (false, true) => Status::Clamped,
        (false, false) => return Status::Unreachable,
    };
    new[n] = goal.point;
    match goal.side {
        Some(side) => fold(chain, n, side, new),
        None => sweep_from(chain, n - 1, old, new),
    }
    status
}

/// Which reach circle of joint `k` a point is on (or beyond).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// `|p| >= R_k`: links `1..=k` stretched.
    Outer,
    /// `|p| <= r_k` with `r_k > 0`: the longest link out, the others folded back.
    Inner,
}

/// Whether joint `k` at `p` is on a boundary of its annulus.
#[inline]
pub fn boundary(chain: &Chain, k: usize, p: Vec2) -> Option<Boundary> {
    let squared = p.norm_squared();
    let (inner, outer) = (chain.inner(k), chain.outer(k));
    if squared >= outer * outer {
        Some(Boundary::Outer)
    } else if inner > 0.0 && squared <= inner * inner {
        Some(Boundary::Inner)
    } else {
        None
    }
}

/// Places joints `top` down to 1, given joints `top + 1..=n` in `new`.
pub(crate) fn sweep_from(chain: &Chain, top: usize, old: &[Vec2], new: &mut [Vec2]) {
    for k in (2..=top).rev() {
        let (point, side) = place_joint(chain, k, new[k + 1], old[k], old[k + 1]);
        new[k] = point;
        if let Some(side) = side {
            fold(chain, k, side, new);
            return;
        }
    }
    new[1] = close(chain, new[2], old[1]);
    new[0] = Vec2::zeros();
}

/// Joint point `k` given the already placed joint `k + 1` (paper steps 1-5 and 9), and the
/// boundary it was put on, if any.
#[inline]
fn place_joint(
    chain: &Chain,
    k: usize,
    next: Vec2,
    old: Vec2,
    old_next: Vec2,
) -> (Vec2, Option<Boundary>) {
    let link = chain.length(k + 1);
    // No direction toward the old joint when it sits on the moved neighbour: keep the old link's.
    let candidate = toward(next, old, link)
        .or_else(|| toward(next, next + (old - old_next), link))
        .unwrap_or(next + Vec2::x() * link);
    match boundary(chain, k, candidate) {
        None => (candidate, None),
        Some(side) => (onto_boundary(chain, k, side, next, link, old), Some(side)),
    }
}

/// Joint `k` on its reach circle `side`, `link` away from joint `k + 1` at `next`, nearer `old`
/// (paper step 9; the inner circle is beyond the paper).
#[inline]
pub(crate) fn onto_boundary(
    chain: &Chain,
    k: usize,
    side: Boundary,
    next: Vec2,
    link: f64,
    old: Vec2,
) -> Vec2 {
    let radius = match side {
        Boundary::Outer => chain.outer(k),
        Boundary::Inner => chain.inner(k),
    };
    nearer_intersection(radius, next, link, old)
}

/// Joints `0..k` once joint `k` is on a boundary, where the pose of links `1..=k` is unique.
///
/// The sweep would find the same pose through tangent circle intersections, each turning one
/// rounding into an error near `sqrt(eps)`; writing the unique pose down directly keeps every
/// link to its length to rounding.
#[inline]
fn fold(chain: &Chain, k: usize, side: Boundary, new: &mut [Vec2]) {
    let top = new[k];
    fold_with(chain, k, side, top, |j, point| new[j] = point);
}

/// [`fold`] for any layout of points: `put(j, p)` stores joint `j < k` given joint `k` at `top`.
#[inline]
pub(crate) fn fold_with(
    chain: &Chain,
    k: usize,
    side: Boundary,
    top: Vec2,
    mut put: impl FnMut(usize, Vec2),
) {
    let direction = unit(top).unwrap_or(Vec2::x());
    put(0, Vec2::zeros());
    match side {
        Boundary::Outer => {
            for j in 1..k {
                put(j, direction * chain.outer(j));
            }
        }
        Boundary::Inner => {
            let longest = chain.longest(k);
            let mut along = 0.0;
            for j in 1..k {
                along += if j == longest {
                    chain.length(j)
                } else {
                    -chain.length(j)
                };
                put(j, direction * along);
            }
        }
    }
}

/// Joint point 1: circle(0, `l_1`) meets circle(`p_2`, `l_2`) nearer the old joint (steps 6-8).
/// `p_2 = 0` (only when `l_1 = l_2`) keeps the old joint's direction.
#[inline]
pub(crate) fn close(chain: &Chain, second: Vec2, old_first: Vec2) -> Vec2 {
    nearer_intersection(chain.length(1), second, chain.length(2), old_first)
}

/// The link angles of solved joint points, or NaN for an unreachable target.
#[inline]
pub fn angles_or_nan(status: Status, points: &[Vec2], q: &mut [f64]) {
    if status == Status::Unreachable {
        q.fill(f64::NAN);
    } else {
        link_angles(points, q);
    }
}

/// Link angles of joint points: `q_i = atan2` of link `i`, radians in `[-pi, pi]`.
#[inline]
pub fn link_angles(points: &[Vec2], q: &mut [f64]) {
    for (angle, pair) in q.iter_mut().zip(points.windows(2)) {
        let link = pair[1] - pair[0];
        *angle = fastmath::atan2(link.y, link.x);
    }
}
