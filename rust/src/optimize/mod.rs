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
mod constraints;
mod exact;
mod feasibility;
mod problem;
mod starts;

use crate::chain::{Chain, Vec2};
use crate::kernel::{single, Status};
use crate::limits::Limits;
use crate::objective::{Goal, Objective, Scored};
use ascent::{ascend, Ascent};
use feasibility::{feasible, Steps};
use problem::{joint_angles, link_angles, Bounds, Problem, Scratch};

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
}

impl Redundancy<'_> {
    /// The plain sweep: no objective, no limits, one start.
    pub const NONE: Redundancy<'static> = Redundancy {
        objective: None,
        limits: None,
        starts: 1,
    };

    /// Whether anything beyond the plain sweep is asked for.
    pub fn active(&self) -> bool {
        self.objective.is_some() || self.limits.is_some()
    }
}

/// The pose found for one target.
#[derive(Debug, Clone)]
pub(crate) struct Resolved {
    /// Link angles, radians.
    pub q: Vec<f64>,
    pub status: Status,
}

/// A pose found from one start, with what ranks it.
struct Candidate {
    /// Joint angles (unwrapped).
    theta: Vec<f64>,
    /// The plain sweep's own link angles, when the candidate is that pose untouched: returned
    /// bit for bit.
    plain: Option<Vec<f64>>,
    violation: f64,
    within: bool,
    score: f64,
}

impl Candidate {
    /// Feasible beats infeasible; then the clearly higher score, or the smaller violation. An
    /// extra start must win by more than 1e-6 (relative): near-ties go to the earlier start
    /// (the seed's own first), so a path seeded from the previous point keeps tracking the
    /// same optimum.
    fn beats(&self, other: &Candidate) -> bool {
        match (self.within, other.within) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.score > other.score + 1e-6 * other.score.abs().max(1.0),
            (false, false) => self.violation < other.violation,
        }
    }
}

/// One row's problem and buffers.
struct Row<'a> {
    problem: Problem<'a>,
    goal: Option<Scored<'a>>,
    scratch: Scratch,
    steps: Steps,
    ascent: Ascent,
    bounds: Bounds,
    /// No joint held (for the feasibility step).
    none_held: Vec<bool>,
    /// The gradient of a candidate's score (not read).
    gradient: Vec<f64>,
}

impl Row<'_> {
    /// The candidate of the exact pose `theta`.
    fn candidate(&mut self, theta: Vec<f64>, plain: Option<Vec<f64>>) -> Candidate {
        let score = match &self.goal {
            Some(goal) => {
                self.problem.place(&theta, &mut self.scratch);
                let g = &mut self.gradient;
                goal.evaluate(&theta, &self.scratch.points, &mut self.scratch.lanes, g)
            }
            None => 0.0,
        };
        Candidate {
            violation: self.problem.violation(&theta),
            within: self.problem.within(&theta),
            theta,
            plain,
            score,
        }
    }

    /// From the exact pose `theta`: into the limits, then uphill within them.
    fn improve(&mut self, theta: &mut [f64], stop: &dyn Fn() -> bool) -> bool {
        let inside = feasible(
            &self.problem,
            &mut self.scratch,
            &mut self.steps,
            &mut self.bounds,
            &self.none_held,
            theta,
        );
        if inside {
            self.climb(theta, stop);
        }
        inside
    }

    /// Uphill for the objective, if any, from the feasible exact pose `theta`.
    fn climb(&mut self, theta: &mut [f64], stop: &dyn Fn() -> bool) {
        let Some(goal) = &self.goal else {
            return;
        };
        let bounds = self.problem.limits.map(|limits| {
            self.bounds.around(limits, theta);
            &self.bounds
        });
        ascend(
            &self.problem,
            &mut self.scratch,
            &mut self.steps,
            &mut self.ascent,
            goal,
            bounds,
            theta,
            stop,
        );
    }

    /// Whether `best` can no longer be beaten by another start.
    fn settled(&self, best: &Candidate) -> bool {
        best.within
            && self.goal.as_ref().is_none_or(|goal| {
                let bound = goal.bound();
                best.score >= bound - 1e-12 * bound.abs().max(1.0)
            })
    }
}

/// Resolves `target` (internal units) from link angles `seed`; `stop` says whether to give up
/// (the row's result is then discarded by the caller).
pub(crate) fn resolve(
    chain: &Chain,
    how: &Redundancy<'_>,
    seed: &[f64],
    target: Vec2,
    clamp: bool,
    stop: &dyn Fn() -> bool,
) -> Resolved {
    let plain = single(chain, seed, target, clamp);
    if plain.status == Status::Unreachable || !how.active() {
        return Resolved {
            q: plain.link_angles,
            status: plain.status,
        };
    }
    let n = chain.n();
    // The point solved (the target, or the nearest workspace point when clamped).
    let solved = Vec2::new(plain.joint_points[2 * n], plain.joint_points[2 * n + 1]);
    let problem = Problem {
        chain,
        limits: how.limits,
        target: chain.internal(solved),
    };
    let goal = how.objective.map(|objective| Scored {
        chain,
        limits: how.limits,
        objective,
        target: problem.target,
    });
    let mut row = Row {
        problem,
        goal,
        scratch: Scratch::new(n),
        steps: Steps::new(n),
        ascent: Ascent::new(n),
        bounds: Bounds::new(n),
        none_held: vec![false; n],
        gradient: vec![0.0; n],
    };
    let mut theta = vec![0.0; n];
    joint_angles(&plain.link_angles, &mut theta);
    let best = if n == 2 {
        two_links(&mut row, theta, plain.link_angles)
    } else {
        starts(&mut row, how, theta, plain.link_angles, stop)
    };
    let status = if best.within {
        plain.status
    } else {
        Status::OutsideLimits
    };
    let q = match best.plain {
        Some(q) => q,
        None => {
            let mut q = vec![0.0; n];
            link_angles(&best.theta, &mut q);
            q
        }
    };
    Resolved { q, status }
}

/// Two links: the sweep's pose or its mirror image, the first that keeps the limits (the
/// better one with an objective).
fn two_links(row: &mut Row<'_>, theta: Vec<f64>, plain: Vec<f64>) -> Candidate {
    let mut mirrored = vec![0.0; 2];
    exact::mirror(&row.problem, &theta, &mut mirrored, &mut row.scratch);
    let first = row.candidate(theta, Some(plain));
    let second = row.candidate(mirrored, None);
    if second.beats(&first) {
        second
    } else {
        first
    }
}

/// The seed's start, then extra ones while they can still help.
fn starts(
    row: &mut Row<'_>,
    how: &Redundancy<'_>,
    theta: Vec<f64>,
    plain: Vec<f64>,
    stop: &dyn Fn() -> bool,
) -> Candidate {
    let n = theta.len();
    let untouched = row.problem.within(&theta) && row.goal.is_none();
    let mut best = row.candidate(theta.clone(), Some(plain));
    if untouched {
        return best; // limits only, already kept: one sweep
    }
    let mut start_theta = theta;
    for start in 0..how.starts.max(1) {
        if start > 0 {
            if stop() || row.settled(&best) {
                break;
            }
            start_theta = vec![0.0; n];
            starts::extra_start(row.problem.limits, start, &mut start_theta);
            row.problem.retract(&mut start_theta, &mut row.scratch);
        }
        let mut found = row.improve(&mut start_theta, stop);
        if !found && start == 0 && n == 3 {
            // Three links: decide the limits exactly instead of by luck with starts.
            let limits = row.problem.limits.expect("infeasible only with limits");
            let near = &best.theta; // the sweep's own pose
            found = exact::three_links(
                &row.problem,
                limits,
                near,
                &mut start_theta,
                &mut row.scratch,
            );
            if found {
                row.climb(&mut start_theta, stop);
            } else {
                break; // no pose of the target keeps the limits: the least violating stays
            }
        }
        let candidate = row.candidate(std::mem::take(&mut start_theta), None);
        if candidate.beats(&best) {
            best = candidate;
        }
        if found && row.goal.is_none() {
            break; // limits only: the first feasible pose
        }
    }
    best
}
