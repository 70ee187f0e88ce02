//! Redundancy resolution for one target: among the exact poses of the target (its self-motion),
//! one within the joint limits and, with an objective, locally best for it.
//!
//! Every candidate comes out of the sweep, so the end effector stays exact. Per start:
//! - into the limits ([`feasibility`]): a pose that keeps them costs nothing more; one that
//!   does not is brought inside by projected Gauss-Newton, a few sweeps;
//! - uphill ([`ascent`]): L-BFGS along the self-motion with the limits as hard bounds.
//!
//! The starts ([`starts`]) stop early: with limits only, at the first feasible pose (the
//! seed's own, if it is, is never replaced); with an objective, once a pose reaches the
//! objective's bound (nothing can beat it). For two and three links the limits are decided
//! exactly ([`exact`]), so a feasible target is never status 3 there. Everything is sequential
//! per row with buffers allocated once per row, so results do not depend on the thread count;
//! `stop` is asked between iterations and starts, so a long row stops when asked.
//!
//! Cost, bounded: at most `starts x (NEWTON_STEPS + MAX_ITERATIONS x (1 + halvings))` sweeps
//! a row; typical figures are in `docs/redundancy.md`.

mod ascent;
mod avoid;
mod constraints;
mod exact;
mod feasibility;
mod maximisers;
mod problem;
mod starts;
#[cfg(test)]
mod tests;
mod workspace;

use crate::chain::{Chain, Vec2};
use crate::kernel::{single_into, Status};
use crate::limits::{wrap, Limits};
use crate::objective::{Goal, Objective, Scored};
use crate::scene::{contacts::point_gap, Scene};
use ascent::ascend;
use feasibility::feasible;

use problem::{joint_angles, link_angles, xy, Problem};
pub(crate) use starts::extra_start;
pub(crate) use workspace::Workspace;

/// How a target's pose is chosen: an objective, joint limits, and how many starting poses.
#[derive(Debug, Clone, Copy)]
pub struct Redundancy<'a> {
    /// What to maximise; `None` with limits: a feasible pose near the plain sweep's.
    pub objective: Option<&'a Objective>,
    /// Joint limits, hard.
    pub limits: Option<&'a Limits>,
    /// Starting poses: the seed's sweep and up to `starts - 1` more, tried only while they can
    /// still help.
    pub starts: usize,
    /// Obstacles and self-collision, hard: a pose that keeps clear of them (within the limits)
    /// beats one that does not; none found is [`Status::Collision`]. In the user's units at
    /// the entry points, which hand the optimiser the chain's internal ones.
    pub scene: Option<&'a Scene>,
}

impl Redundancy<'_> {
    /// The plain sweep: no objective, no limits, one start.
    pub const NONE: Redundancy<'static> = Redundancy {
        objective: None,
        limits: None,
        starts: 1,
        scene: None,
    };

    /// Whether anything beyond the plain sweep is asked for.
    pub fn active(&self) -> bool {
        self.objective.is_some() || self.limits.is_some() || self.scene.is_some()
    }
}

/// How much higher a later start's objective must be to replace an earlier one's: `1e-3` on
/// the log of the manipulability is 0.1% of the manipulability itself.
const CLEAR_WIN: f64 = 1e-3;

/// How close to the target (relative to the reach) a candidate's end effector must be: the
/// sweep's own answers are within about `1e-15`, the contract is `1e-12`.
const EXACT: f64 = 1e-13;

/// What ranks a pose found from one start.
#[derive(Clone, Copy)]
struct Rank {
    /// The plain sweep's pose untouched: its link angles are returned bit for bit.
    plain: bool,
    /// Whether the end effector is on the target to [`EXACT`] (the plain pose is the sweep's
    /// own answer, taken as it is). A pose the sweep mapped back from next to a degenerate
    /// configuration (a joint within rounding of a reach circle, a near-tangent closure) can
    /// miss by `sqrt(eps)`: such a candidate never replaces another.
    exact: bool,
    violation: f64,
    within: bool,
    /// The least gap to the scene (`+inf` without one): `>= 0` is clear.
    gap: f64,
    score: f64,
}

impl Rank {
    /// Feasible beats infeasible; then the clearly higher score, or the smaller violation. An
    /// extra start must win by more than [`CLEAR_WIN`]: near-ties go to the earlier start (the
    /// seed's own first), so a path seeded from the previous point keeps tracking the same
    /// optimum instead of hopping between nearly equal ones.
    fn beats(&self, other: &Rank, margin: f64) -> bool {
        if !self.exact {
            return false;
        }
        match (self.admissible(), other.admissible()) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.score > other.score + margin,
            // Within the limits first (the statuses' order), then the least penetration.
            (false, false) if self.within != other.within => self.within,
            (false, false) if self.within => self.gap > other.gap,
            (false, false) => self.violation < other.violation,
        }
    }

    /// Within the limits and clear of the scene.
    fn admissible(&self) -> bool {
        self.within && self.gap >= 0.0
    }
}

/// One row: its problem, its goal and the block's buffers.
struct Row<'a, 'w> {
    problem: Problem<'a>,
    goal: Option<Scored<'a>>,
    work: &'w mut Workspace,
}

impl Row<'_, '_> {
    /// The rank of the exact pose `theta`.
    fn rank(&mut self, theta: &[f64], plain: bool) -> Rank {
        let (violation, within) = self.problem.check(theta);
        let mut rank = Rank {
            plain,
            exact: true, // the plain pose is the sweep's own answer, taken as it is
            violation,
            within,
            gap: f64::INFINITY,
            score: 0.0,
        };
        if plain && self.goal.is_none() && self.problem.scene.is_none() {
            return rank; // nothing to measure: no forward kinematics
        }
        let scratch = &mut self.work.scratch;
        self.problem.place(theta, scratch);
        rank.gap = self.problem.gap(scratch);
        let close = self.problem.miss(scratch).norm() <= EXACT * self.problem.chain.reach();
        rank.exact = plain || close;
        if let Some(goal) = &self.goal {
            let g = &mut self.work.gradient;
            rank.score = goal.evaluate(theta, &scratch.points, &mut scratch.lanes, g);
        }
        rank
    }

    /// From the exact pose in `work.current`: into the limits (trying the seed first if
    /// `from_seed`), then uphill within them.
    fn improve(&mut self, from_seed: bool, stop: &dyn Fn() -> bool) -> bool {
        let work = &mut *self.work;
        let near = from_seed.then_some(work.seed.as_slice());
        let inside = feasible(
            &self.problem,
            &mut work.scratch,
            &mut work.steps,
            &mut work.bounds,
            &work.none_held,
            near,
            &mut work.current,
        );
        if inside && self.clear() {
            self.climb(stop);
            return true;
        }
        false
    }

    /// The exact feasible pose in `work.current` moved out of collision, within the limits;
    /// whether it is clear (always, without a scene).
    fn clear(&mut self) -> bool {
        let work = &mut *self.work;
        let bounds = self.problem.limits.map(|limits| {
            work.bounds.around(limits, &work.current);
            &work.bounds
        });
        let problem = &self.problem;
        let (scratch, steps, avoid) = (&mut work.scratch, &mut work.steps, &mut work.avoid);
        if avoid::clear(problem, scratch, steps, avoid, bounds, &mut work.current) {
            return true;
        }
        // Stuck against an obstacle: fold the arm over at the joints nearest the trouble.
        let mut pivots = std::mem::take(&mut work.pivots);
        avoid::pivots(problem, scratch, avoid, &work.current, &mut pivots);
        let mut cleared = false;
        for &k in &pivots {
            work.spare.copy_from_slice(&work.current);
            avoid::fold(problem, scratch, &mut work.spare, k);
            if !problem.within(&work.spare) {
                continue;
            }
            if avoid::clear(problem, scratch, steps, avoid, bounds, &mut work.spare) {
                std::mem::swap(&mut work.current, &mut work.spare);
                cleared = true;
                break;
            }
        }
        work.pivots = pivots;
        cleared
    }

    /// Uphill for the objective, if any, from the feasible exact pose in `work.current`: for
    /// the link measure alone, straight to a maximiser (from the anchor's sweep, else from
    /// here) where one keeps the limits; otherwise, or failing that, by the ascent.
    fn climb(&mut self, stop: &dyn Fn() -> bool) {
        let Some(goal) = &self.goal else {
            return;
        };
        let link_only = goal.link_measure_only();
        if link_only && reach_maximiser(&self.problem, self.work) {
            return;
        }
        let work = &mut *self.work;
        let problem = &self.problem;
        if link_only {
            let scratch = &mut work.scratch;
            if std::mem::take(&mut work.from_anchor) {
                // No maximiser from the anchor's sweep: climb from the seed's (a warm start)
                // if it can be brought within the limits, else from here.
                work.spare.copy_from_slice(&work.current);
                work.current.copy_from_slice(&work.seed);
                problem.retract(&mut work.current, scratch);
                let inside = feasible(
                    problem,
                    scratch,
                    &mut work.steps,
                    &mut work.bounds,
                    &work.none_held,
                    None,
                    &mut work.current,
                );
                if !inside {
                    std::mem::swap(&mut work.current, &mut work.spare);
                }
            }
        }
        let bounds = problem.limits.map(|limits| {
            work.bounds.around(limits, &work.current);
            &work.bounds
        });
        ascend(
            problem,
            &mut work.scratch,
            &mut work.steps,
            &mut work.ascent,
            goal,
            bounds,
            &mut work.current,
            stop,
        );
        if link_only {
            // The ascent may end next to the set of maxima (its last steps slow down there):
            // Newton from its pose, where it gets there, finishes the job exactly.
            reach_maximiser(problem, work);
        }
    }

    /// Whether `best` can no longer be beaten by another start.
    fn settled(&self, best: &Rank) -> bool {
        best.admissible()
            && self
                .goal
                .as_ref()
                .is_none_or(|goal| goal.reached(best.score))
    }

    /// Keeps the current start's pose if it beats `best`: clearly, for an extra start; at
    /// all, for the seed's own start against the sweep's pose it improved on.
    fn keep_if_better(&mut self, best: &mut Rank, extra: bool) {
        let work = &mut *self.work;
        let current = std::mem::take(&mut work.current);
        let rank = self.rank(&current, false);
        self.work.current = current;
        if rank.beats(best, if extra { CLEAR_WIN } else { 0.0 }) {
            *best = rank;
            std::mem::swap(&mut self.work.best, &mut self.work.current);
        }
    }
}

/// Newton from `work.current` onto a maximiser of the link measure; the pose replaces
/// `work.current` if it gets there within the limits. Whether it did.
fn reach_maximiser(problem: &Problem<'_>, work: &mut Workspace) -> bool {
    work.spare.copy_from_slice(&work.current);
    let (scratch, maximisers) = (&mut work.scratch, &mut work.maximisers);
    let reached = maximisers::reach(problem, scratch, maximisers, &mut work.spare)
        && problem.within(&work.spare)
        && problem.gap(scratch) >= 0.0;
    if reached {
        std::mem::swap(&mut work.current, &mut work.spare);
    }
    reached
}

/// Resolves `target` (internal units) from link angles `seed` into `q` (link angles; NaN if
/// unreachable) and returns the status. `anchor` (link angles) breaks ties between equally good
/// poses (the seed of a row, the first pose of a path); `stop` says whether to give up (the
/// row's result is then discarded by the caller).
#[allow(clippy::too_many_arguments)] // the arm, the options, the row, its stop, buffers, output
pub(crate) fn resolve(
    chain: &Chain,
    how: &Redundancy<'_>,
    seed: &[f64],
    anchor: &[f64],
    target: Vec2,
    clamp: bool,
    stop: &dyn Fn() -> bool,
    work: &mut Workspace,
    q: &mut [f64],
) -> Status {
    let n = chain.n();
    // The link measure's maximisers are a whole set: the one reached from the anchor's sweep
    // is the tie-break (see `maximisers`).
    let link_only = how
        .objective
        .is_some_and(|o| o.link_measure_only(how.limits.is_some()));
    work.from_anchor = link_only && anchor != seed;
    let start = if link_only { anchor } else { seed };
    let (old, solved) = (&mut work.old, &mut work.solved);
    let status = single_into(chain, start, target, clamp, old, solved, q);
    if status == Status::Unreachable {
        q.fill(f64::NAN);
        return status;
    }
    if !how.active() {
        return status;
    }
    joint_angles(q, &mut work.best);
    joint_angles(seed, &mut work.seed);
    // A seed may hold any angle (1e231 rad): wrapped, it keeps its bits for the Newton steps.
    work.seed.iter_mut().for_each(|angle| *angle = wrap(*angle));
    let target = xy(work.solved[n]);
    // A scene no pose can keep clear of (it holds the base or the target too close) is not
    // searched: the limits alone choose the pose, and the status says it collides.
    let hopeless = how
        .scene
        .is_some_and(|scene| hopeless(chain, scene, target));
    let problem = Problem {
        chain,
        limits: how.limits,
        scene: how.scene.filter(|_| !hopeless),
        // The point solved (the target, or the nearest workspace point when clamped).
        target,
    };
    if how.objective.is_none() && problem.within(&work.best) {
        let clear = problem.scene.is_none_or(|_| {
            problem.place(&work.best, &mut work.scratch);
            problem.gap(&mut work.scratch) >= 0.0
        });
        if clear {
            return if hopeless { Status::Collision } else { status }; // one sweep
        }
    }
    let goal = how.objective.map(|objective| Scored {
        chain,
        limits: how.limits,
        objective,
        target: problem.target,
    });
    let mut row = Row {
        problem,
        goal,
        work,
    };
    let best = if n == 2 {
        two_links(&mut row)
    } else {
        starts(&mut row, how, stop)
    };
    if !best.plain {
        // Link angles in (-pi, pi], as the sweep gives them.
        link_angles(&row.work.best, q);
        q.iter_mut().for_each(|angle| *angle = wrap(*angle));
    }
    if !best.within {
        Status::OutsideLimits
    } else if hopeless || best.gap < 0.0 {
        Status::Collision
    } else {
        status
    }
}

/// Whether the scene (internal units) holds the base or the end effector's point `target`
/// closer than its link's radius and the clearance: then every pose collides.
fn hopeless(chain: &Chain, scene: &Scene, target: Vec2) -> bool {
    let n = chain.n();
    let end = [target.x, target.y];
    point_gap(scene, [0.0, 0.0], scene.radius(0)) < 0.0
        || point_gap(scene, end, scene.radius(n - 1)) < 0.0
}

/// The least-norm move from `seed` (link angles) onto `target` (internal units, in reach):
/// Newton steps of the joints (within the limits' box around the seed), made exact by the
/// sweep, then out of collision and uphill as [`resolve`] does, into `q` (link angles in
/// `(-pi, pi]`). A path's continuation that moves no more than it must, so that the motion
/// from the seed can be certified clear. Whether it ended within the limits and clear; if not,
/// `q` is untouched and the caller resolves the point instead.
pub(crate) fn track(
    chain: &Chain,
    how: &Redundancy<'_>,
    seed: &[f64],
    target: Vec2,
    stop: &dyn Fn() -> bool,
    work: &mut Workspace,
    q: &mut [f64],
) -> bool {
    joint_angles(seed, &mut work.current);
    work.current
        .iter_mut()
        .for_each(|angle| *angle = wrap(*angle));
    let problem = Problem {
        chain,
        limits: how.limits,
        scene: how.scene,
        target,
    };
    match how.limits {
        Some(limits) => work.bounds.around(limits, &work.current),
        None => work.bounds.unbounded(),
    }
    let (scratch, steps, held) = (&mut work.scratch, &mut work.steps, &work.none_held);
    if !feasibility::newton(
        &problem,
        scratch,
        steps,
        &work.bounds,
        held,
        &mut work.current,
    ) {
        return false;
    }
    let goal = how.objective.map(|objective| Scored {
        chain,
        limits: how.limits,
        objective,
        target,
    });
    let mut row = Row {
        problem,
        goal,
        work,
    };
    if !row.clear() {
        return false;
    }
    row.work.from_anchor = false;
    row.climb(stop);
    link_angles(&row.work.current, q);
    q.iter_mut().for_each(|angle| *angle = wrap(*angle));
    true
}

/// Two links: the sweep's pose (in `work.best`) or its mirror image, the first that keeps the
/// limits (the better one with an objective).
fn two_links(row: &mut Row<'_, '_>) -> Rank {
    let work = &mut *row.work;
    exact::mirror(
        &row.problem,
        &work.best,
        &mut work.current,
        &mut work.scratch,
    );
    let best = std::mem::take(&mut row.work.best);
    let mut rank = row.rank(&best, true);
    row.work.best = best;
    row.keep_if_better(&mut rank, false);
    rank
}

/// The seed's start (the sweep's pose, in `work.best`), then extra ones while they can still
/// help.
fn starts(row: &mut Row<'_, '_>, how: &Redundancy<'_>, stop: &dyn Fn() -> bool) -> Rank {
    let n = row.problem.n();
    let plain = std::mem::take(&mut row.work.best);
    let mut best = row.rank(&plain, true);
    row.work.current.copy_from_slice(&plain);
    row.work.best = plain;
    for start in 0..how.starts.max(1) {
        row.work.ascent.warm = start == 0 && row.work.carry;
        if start > 0 {
            if stop() || row.settled(&best) {
                break;
            }
            let work = &mut *row.work;
            starts::extra_start(row.problem.limits, start, &mut work.current);
            row.problem.retract(&mut work.current, &mut work.scratch);
        }
        // The seed's own start may move from the seed itself (see `feasible`).
        let mut found = row.improve(start == 0, stop);
        if !found && start == 0 && n == 3 && !row.problem.within(&row.work.current) {
            // Three links outside the limits: decide them exactly instead of by luck with
            // starts.
            let limits = row.problem.limits.expect("infeasible only with limits");
            let work = &mut *row.work;
            // Near the sweep's own pose, still in work.best.
            found = exact::three_links(
                &row.problem,
                limits,
                &work.best,
                &mut work.current,
                &mut work.scratch,
            );
            if !found {
                break; // no pose of the target keeps the limits: the least violating stays
            }
            found = row.clear();
            if found {
                row.climb(stop);
            }
        }
        row.keep_if_better(&mut best, start > 0);
        if found && row.goal.is_none() {
            break; // limits only: the first feasible pose
        }
    }
    best
}
