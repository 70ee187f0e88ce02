//! Redundancy resolution for one target: among the exact poses of the target (its self-motion),
//! one within the joint limits that is locally best for an objective.
//!
//! Every candidate comes out of the sweep, so the end effector stays exact: a step is taken in
//! the null space of the end effector's 2 x n Jacobian (and along the joint bounds it rests on),
//! joint angles are clamped into their bounds, and the sweep, seeded at that pose, maps it back
//! onto the self-motion (a pose already on it comes back unchanged). Quasi-Newton (L-BFGS) steps
//! in those coordinates converge in a few dozen sweeps where plain gradient steps need hundreds.
//! Feasibility comes first (alternating clamps and sweeps, then a descent of the squared limit
//! violation), then the objective with the limits as hard bounds. Everything is sequential per
//! row, so results do not depend on the thread count.

use crate::chain::{Chain, Vec2};
use crate::engine::single;
use crate::kernel::{joint_points, sweep, Status};
use crate::lanes::{F, P};
use crate::limits::Limits;
use crate::objective::{
    joint_angles, violation_inside, violation_of, Goal, Nearest, Objective, Scored,
};
use nalgebra::{DMatrix, DVector};

/// How a target's pose is chosen: an objective, joint limits, and how many starting poses.
#[derive(Debug, Clone, Copy)]
pub struct Redundancy<'a> {
    /// What to maximise; `None` with limits: the feasible pose nearest the plain sweep's.
    pub objective: Option<&'a Objective>,
    /// Joint limits, hard.
    pub limits: Option<&'a Limits>,
    /// Starting poses: the seed's sweep and `starts - 1` more from a fixed low-discrepancy set.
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

/// Iterations of an ascent at most: far more than a converged solve takes.
const MAX_ITERATIONS: usize = 100;
/// Halvings of a step before "no improving step".
const MAX_HALVINGS: usize = 20;
/// Projected gradient below this (relative) is a local optimum.
const STATIONARY: f64 = 1e-9;
/// Clamp-and-sweep rounds when mapping a pose into the limits.
const ROUNDS: usize = 16;
/// How far inside its bounds the feasibility descent aims a joint (radians, at most a quarter of
/// the joint's span).
const FEASIBILITY_MARGIN: f64 = 0.05;
/// Clamp-and-sweep rounds for a trial step of a bounded ascent.
const TRIAL_ROUNDS: usize = 3;
/// Gauss-Newton corrections of a trial step's end effector at most.
const NEWTON_STEPS: usize = 4;
/// How far inside a bound a clamped joint is put (radians).
const SAFETY: f64 = 1e-12;
/// Curvature pairs kept by L-BFGS.
const MEMORY: usize = 6;

/// Resolves `target` (internal units) from link angles `seed`.
pub(crate) fn resolve(
    chain: &Chain,
    how: &Redundancy<'_>,
    seed: &[f64],
    target: Vec2,
    clamp: bool,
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
    let mut problem = Problem::new(chain, how.limits, chain.internal(solved));
    let mut plain_theta = vec![0.0; n];
    joint_angles(&plain.link_angles, &mut plain_theta);
    let nearest = Nearest { near: &plain_theta };
    let scored = how.objective.map(|objective| Scored {
        chain,
        limits: how.limits,
        objective,
    });
    let goal: &dyn Goal = match &scored {
        Some(scored) => scored,
        None => &nearest,
    };
    let mut best: Option<Candidate> = None;
    for start in 0..how.starts.max(1) {
        let from = if start == 0 {
            plain.link_angles.clone()
        } else {
            let mut q = extra_start(n, how.limits, start);
            problem.retract_into(&mut q, false);
            q
        };
        let candidate = problem.solve(goal, from);
        if best.as_ref().is_none_or(|b| candidate.beats(b)) {
            best = Some(candidate);
        }
    }
    let best = best.expect("at least one start");
    let status = if best.violation > 0.0 {
        Status::OutsideLimits
    } else {
        plain.status
    };
    Resolved { q: best.q, status }
}

/// A pose found from one start, with what ranks it.
struct Candidate {
    q: Vec<f64>,
    violation: f64,
    score: f64,
}

impl Candidate {
    /// Feasible beats infeasible; then the clearly higher score, or the smaller violation. An
    /// extra start must win by more than 1e-6 (relative): near-ties go to the seed's own start, so a path
    /// seeded from the previous point keeps tracking the same optimum.
    fn beats(&self, other: &Candidate) -> bool {
        match (self.violation == 0.0, other.violation == 0.0) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.score > other.score + 1e-6 * other.score.abs().max(1.0),
            (false, false) => self.violation < other.violation,
        }
    }
}

/// The `j`-th extra starting pose: joint angles from a Weyl (additive recurrence) sequence, inside
/// the limits where a joint has them, over the whole circle otherwise.
fn extra_start(n: usize, limits: Option<&Limits>, j: usize) -> Vec<f64> {
    use std::f64::consts::PI;
    let mut q = vec![0.0; n];
    let mut sum = 0.0;
    for (k, slot) in q.iter_mut().enumerate() {
        // Fractional parts of square roots of primes: a fixed low-discrepancy direction per joint.
        let alpha = f64::from(PRIMES[k % PRIMES.len()]).sqrt().fract();
        let u = (j as f64 * alpha + 0.5).fract();
        let (lower, upper) = limits.map_or((-PI, PI), |l| l.bounds(k));
        let (lower, upper) = (lower.max(-PI), upper.min(PI));
        sum += lower + u * (upper - lower);
        *slot = sum;
    }
    q
}

const PRIMES: [u32; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

/// One target's self-motion and limits, with the scratch its solves reuse.
struct Problem<'a> {
    chain: &'a Chain,
    limits: Option<&'a Limits>,
    /// The point the end effector stays on (internal units).
    target: Vec2,
    /// Seed joint points for the sweep.
    old: Vec<P<1>>,
    /// Joint angles.
    theta: Vec<f64>,
}

impl<'a> Problem<'a> {
    fn new(chain: &'a Chain, limits: Option<&'a Limits>, target: Vec2) -> Self {
        let n = chain.n();
        Self {
            chain,
            limits,
            target,
            old: vec![P::zero(); n + 1],
            theta: vec![0.0; n],
        }
    }

    /// From `q` (on the self-motion): into the limits, then uphill for `goal` within them.
    fn solve(&mut self, goal: &dyn Goal, q: Vec<f64>) -> Candidate {
        let mut q = self.feasible(q);
        let mut violation = self.violation(&q);
        if violation == 0.0 {
            q = self.ascend(goal, q, true);
            violation = self.violation(&q);
        }
        let score = goal.value_and_gradient(&q, &mut vec![0.0; q.len()]);
        Candidate {
            q,
            violation,
            score,
        }
    }

    fn violation(&self, q: &[f64]) -> f64 {
        self.limits.map_or(0.0, |l| violation_of(l, q))
    }

    /// `q` moved along the self-motion until no limit is broken, or the least-violating pose
    /// found: clamps and sweeps in turn, then a descent of the violation if they do not settle.
    fn feasible(&mut self, q: Vec<f64>) -> Vec<f64> {
        let Some(limits) = self.limits else {
            return q;
        };
        let before = self.violation(&q);
        if before == 0.0 {
            return q;
        }
        let mut clamped = q.clone();
        if self.retract_into(&mut clamped, true) {
            return clamped;
        }
        // Aim inside the bounds, and stop as soon as the real ones hold: a descent of the
        // violation itself would only creep up on them.
        let descent = Descent {
            limits,
            margin: FEASIBILITY_MARGIN,
        };
        let descended = self.ascend(&descent, q.clone(), false);
        let mut settled = descended.clone();
        self.retract_into(&mut settled, true);
        // The least violating of what was tried: never worse than the pose it started from.
        [settled, descended, clamped]
            .into_iter()
            .map(|p| (self.violation(&p), p))
            .fold(
                (before, q),
                |best, next| if next.0 < best.0 { next } else { best },
            )
            .1
    }

    /// L-BFGS ascent of `goal` along the self-motion from `q`; with `bounded`, the limits are
    /// hard bounds (a joint resting on one moves only away from it).
    fn ascend(&mut self, goal: &dyn Goal, mut q: Vec<f64>, bounded: bool) -> Vec<f64> {
        let n = q.len();
        let mut g = vec![0.0; n];
        let mut value = goal.value_and_gradient(&q, &mut g);
        if !value.is_finite() {
            return q;
        }
        let bounds = if bounded { self.limits } else { None };
        let mut history: Vec<(DVector<f64>, DVector<f64>)> = Vec::with_capacity(MEMORY);
        let mut last: Option<(Vec<f64>, DVector<f64>)> = None;
        let (mut trial, mut g_trial) = (vec![0.0; n], vec![0.0; n]);
        let mut last_step = f64::INFINITY;
        // The working set: joints held on a bound until the face they span is optimal.
        let mut fixed = vec![false; n];
        for _ in 0..MAX_ITERATIONS {
            let raw = DVector::from_column_slice(&g);
            let constraints = Constraints::new(self.chain, &q, &fixed);
            let gradient = constraints.project(&raw);
            // Optimal on this face, or (below) stuck on it: let go of a joint the objective
            // pulls off its bound and forget the curvature, or stop.
            let stuck = gradient.norm() <= STATIONARY * raw.norm().max(1.0);
            if stuck && self.let_go(bounds, &q, &raw, &mut fixed) {
                (history, last) = (Vec::with_capacity(MEMORY), None);
                continue;
            } else if stuck {
                break;
            }
            if let Some((last_q, last_gradient)) = last.take() {
                let s = DVector::from_iterator(n, q.iter().zip(&last_q).map(|(a, b)| a - b));
                let y = &last_gradient - &gradient; // of -f, which L-BFGS minimises
                if s.dot(&y) > 1e-300 {
                    if history.len() == MEMORY {
                        history.remove(0);
                    }
                    history.push((s, y));
                }
            }
            let mut direction = constraints.project(&two_loop(&history, &gradient));
            if direction.dot(&gradient) <= 0.0 {
                history.clear();
                direction = gradient.clone();
            }
            let slope = direction.dot(&gradient);
            // At most 0.5 rad in any joint, at most twice the last step that worked (the sweep
            // maps back what stays close), and no further than the first bound in the way.
            let largest = direction.amax();
            let mut cap = if largest > 0.5 { 0.5 / largest } else { 1.0 };
            let blocking = bounds.map(|l| self.blocking(l, &q, &direction, &fixed));
            if let Some(Some((_, at))) = blocking {
                cap = cap.min(at);
            }
            let mut step = cap.min(2.0 * last_step);
            let mut accepted = false;
            for _ in 0..MAX_HALVINGS {
                if step * slope <= 4.0 * f64::EPSILON * value.abs().max(1.0) {
                    break; // the gain would be lost in rounding: converged
                }
                for ((t, a), d) in trial.iter_mut().zip(&q).zip(direction.iter()) {
                    *t = a + step * d;
                }
                if self.retract_trial(&mut trial, bounded, &fixed) {
                    let v = goal.value_and_gradient(&trial, &mut g_trial);
                    if v > value + 1e-4 * step * slope {
                        value = v;
                        accepted = true;
                        break;
                    }
                }
                step *= 0.5;
            }
            if !accepted && self.let_go(bounds, &q, &raw, &mut fixed) {
                (history, last) = (Vec::with_capacity(MEMORY), None);
                continue;
            } else if !accepted {
                break; // no improving step
            }
            last_step = step;
            last = Some((q.clone(), gradient));
            std::mem::swap(&mut q, &mut trial);
            std::mem::swap(&mut g, &mut g_trial);
            if let Some(Some((k, at))) = blocking {
                if step >= at {
                    fixed[k] = true; // it reached its bound: hold it there
                    history.clear();
                    last = None;
                }
            }
            if goal.done(&q) {
                break;
            }
        }
        q
    }

    /// The first joint not in the working set that moving along `direction` brings onto a bound
    /// (to first order), and the step that does it.
    fn blocking(
        &mut self,
        limits: &Limits,
        q: &[f64],
        direction: &DVector<f64>,
        fixed: &[bool],
    ) -> Option<(usize, f64)> {
        joint_angles(q, &mut self.theta);
        let mut first: Option<(usize, f64)> = None;
        for k in (0..q.len()).filter(|&k| !fixed[k]) {
            let (down, up) = limits.room(k, self.theta[k]);
            let push = direction[k] - if k > 0 { direction[k - 1] } else { 0.0 };
            let room = if push > 0.0 { up } else { down };
            if push != 0.0 && room.is_finite() {
                let at = (room - SAFETY).max(0.0) / push.abs();
                if first.is_none_or(|(_, best)| at < best) {
                    first = Some((k, at));
                }
            }
        }
        first
    }

    /// Takes out of the working set the joint [`Self::released`] names; whether there was one.
    fn let_go(
        &mut self,
        bounds: Option<&Limits>,
        q: &[f64],
        g: &DVector<f64>,
        fixed: &mut [bool],
    ) -> bool {
        match bounds.and_then(|l| self.released(l, q, g, fixed)) {
            Some(k) => {
                fixed[k] = false;
                true
            }
            None => false,
        }
    }

    /// A joint of the working set that the objective's gradient `g` pulls off its bound (into
    /// the limits), if any: the one pulled hardest.
    fn released(
        &mut self,
        limits: &Limits,
        q: &[f64],
        g: &DVector<f64>,
        fixed: &[bool],
    ) -> Option<usize> {
        joint_angles(q, &mut self.theta);
        let mut best: Option<(usize, f64)> = None;
        for k in (0..q.len()).filter(|&k| fixed[k]) {
            let mut without = fixed.to_vec();
            without[k] = false;
            let direction = Constraints::new(self.chain, q, &without).project(g);
            let push = direction[k] - if k > 0 { direction[k - 1] } else { 0.0 };
            let (down, up) = limits.room(k, self.theta[k]);
            let inward = if up < down { -push } else { push };
            if inward > 0.0 && best.is_none_or(|(_, b)| inward > b) {
                best = Some((k, inward));
            }
        }
        best.map(|(k, _)| k)
    }

    /// Maps `q` onto the self-motion by the sweep seeded at it; with `bounded`, clamps its joint
    /// angles into the limits first, in turn with sweeps. Whether the result keeps the limits
    /// (always true without `bounded`).
    fn retract_into(&mut self, q: &mut [f64], bounded: bool) -> bool {
        let rounds = if bounded { ROUNDS } else { 1 };
        for _ in 0..rounds {
            if bounded {
                self.clamp(q);
            }
            self.sweep_into(q);
            if !bounded || self.violation(q) == 0.0 {
                return true;
            }
        }
        false
    }

    /// A trial step mapped back onto the self-motion, keeping the `fixed` joints on their
    /// bounds: a few Gauss-Newton corrections of the end effector that move only the other
    /// joints (clamped into their bounds first when `bounded`), then the sweep, which returns a
    /// pose already on the self-motion unchanged but for rounding. Whether the limits hold.
    fn retract_trial(&mut self, q: &mut [f64], bounded: bool, fixed: &[bool]) -> bool {
        let tolerance = 1e-15 * self.chain.reach();
        for _ in 0..TRIAL_ROUNDS {
            if bounded {
                self.clamp(q);
            }
            // Only held joints need Newton: the sweep alone maps the rest back.
            let steps = if fixed.contains(&true) {
                NEWTON_STEPS
            } else {
                0
            };
            for _ in 0..steps {
                let miss = self.end_effector(q) - self.target;
                if miss.norm() <= tolerance {
                    break;
                }
                let constraints = Constraints::new(self.chain, q, fixed);
                let mut residual = DVector::zeros(constraints.rows.nrows());
                residual[0] = -miss.x;
                residual[1] = -miss.y;
                for (slot, d) in q.iter_mut().zip(constraints.solve(&residual).iter()) {
                    *slot += d;
                }
            }
            if !bounded || self.violation(q) == 0.0 {
                break;
            }
        }
        self.sweep_into(q);
        !bounded || self.violation(q) == 0.0
    }

    /// The end effector of link angles `q` (internal units).
    fn end_effector(&self, q: &[f64]) -> Vec2 {
        q.iter()
            .zip(self.chain.lengths())
            .fold(Vec2::zeros(), |p, (&a, &l)| {
                p + Vec2::new(l * a.cos(), l * a.sin())
            })
    }

    /// The sweep seeded at `q`, onto the target, its link angles written back into `q`.
    fn sweep_into(&mut self, q: &mut [f64]) {
        let old = &mut self.old;
        joint_points(self.chain, |i| F([q[i]]), |k, p| old[k] = p);
        let target = P::new(F([self.target.x]), F([self.target.y]));
        sweep(self.chain, old, target, true, |k, _, angle| {
            q[k] = angle.0[0]
        });
    }

    /// Moves each joint angle of `q` outside the limits to the nearest angle within them.
    fn clamp(&mut self, q: &mut [f64]) {
        let Some(limits) = self.limits else {
            return;
        };
        joint_angles(q, &mut self.theta);
        let mut sum = 0.0;
        for (k, slot) in q.iter_mut().enumerate() {
            // A hair inside, so that rounding in the sweep that follows cannot push it out.
            sum += self.theta[k] - limits.excess(k, self.theta[k], SAFETY);
            *slot = sum;
        }
    }
}

/// The directions that keep the end effector still and the fixed joints' angles constant:
/// `v - C^T (C C^T)^-1 C v` with `C` the Jacobian's two rows and a row per fixed joint. With no
/// fixed joint (the usual case) `C C^T` is 2 x 2 and is inverted in closed form.
struct Constraints {
    rows: DMatrix<f64>,
    gram_inverse: Option<DMatrix<f64>>,
    /// `(C C^T)^-1` of the Jacobian alone, `(xx, yy, xy)`, when no joint is fixed.
    jacobian_only: Option<(f64, f64, f64)>,
}

impl Constraints {
    fn new(chain: &Chain, q: &[f64], fixed: &[bool]) -> Self {
        let n = q.len();
        let count = 2 + fixed.iter().filter(|f| **f).count();
        let mut rows = DMatrix::<f64>::zeros(count, n);
        for (k, (&angle, &l)) in q.iter().zip(chain.lengths()).enumerate() {
            let (s, c) = angle.sin_cos();
            rows[(0, k)] = -l * s;
            rows[(1, k)] = l * c;
        }
        if count == 2 {
            let (a, b) = (rows.row(0), rows.row(1));
            let (aa, bb, ab) = (a.dot(&a), b.dot(&b), a.dot(&b));
            let det = aa * bb - ab * ab;
            let jacobian_only = (det > 0.0).then(|| (bb / det, aa / det, -ab / det));
            return Self {
                rows,
                gram_inverse: None,
                jacobian_only,
            };
        }
        let joints = fixed
            .iter()
            .enumerate()
            .filter(|(_, f)| **f)
            .map(|(k, _)| k);
        for (row, k) in (2..).zip(joints) {
            rows[(row, k)] = 1.0;
            if k > 0 {
                rows[(row, k - 1)] = -1.0;
            }
        }
        let gram = &rows * rows.transpose();
        let gram_inverse = gram
            .clone()
            .try_inverse()
            .or_else(|| gram.pseudo_inverse(1e-12).ok());
        Self {
            rows,
            gram_inverse,
            jacobian_only: None,
        }
    }

    /// `C^T (C C^T)^-1 rhs`: the least-norm `d` with `C d = rhs`.
    fn solve(&self, rhs: &DVector<f64>) -> DVector<f64> {
        if self.rows.nrows() == 2 {
            let Some((ixx, iyy, ixy)) = self.jacobian_only else {
                return DVector::zeros(self.rows.ncols());
            };
            let (l0, l1) = (ixx * rhs[0] + ixy * rhs[1], ixy * rhs[0] + iyy * rhs[1]);
            return DVector::from_fn(self.rows.ncols(), |k, _| {
                self.rows[(0, k)] * l0 + self.rows[(1, k)] * l1
            });
        }
        match &self.gram_inverse {
            Some(inverse) => self.rows.transpose() * (inverse * rhs),
            None => DVector::zeros(self.rows.ncols()),
        }
    }

    fn project(&self, v: &DVector<f64>) -> DVector<f64> {
        if self.rows.nrows() == 2 && self.jacobian_only.is_none() {
            return DVector::zeros(v.len()); // singular: no direction keeps the target
        }
        v - self.solve(&(&self.rows * v))
    }
}

/// L-BFGS's two-loop recursion: the inverse-Hessian estimate (of `-f`) applied to `gradient`.
fn two_loop(history: &[(DVector<f64>, DVector<f64>)], gradient: &DVector<f64>) -> DVector<f64> {
    let mut r = gradient.clone();
    let mut alphas = Vec::with_capacity(history.len());
    for (s, y) in history.iter().rev() {
        let alpha = s.dot(&r) / s.dot(y);
        r -= alpha * y;
        alphas.push(alpha);
    }
    if let Some((s, y)) = history.last() {
        r *= s.dot(y) / y.dot(y);
    }
    for ((s, y), alpha) in history.iter().zip(alphas.into_iter().rev()) {
        let beta = y.dot(&r) / s.dot(y);
        r += (alpha - beta) * s;
    }
    r
}

/// Feasibility as an ascent: minus the squared violation of the bounds moved `margin` inward
/// (at most a quarter of each span); done once the real bounds hold.
struct Descent<'a> {
    limits: &'a Limits,
    margin: f64,
}

impl Goal for Descent<'_> {
    fn value_and_gradient(&self, q: &[f64], g: &mut [f64]) -> f64 {
        let v = violation_inside(self.limits, self.margin, q, g);
        for d in g.iter_mut() {
            *d = -*d;
        }
        -v
    }

    fn done(&self, q: &[f64]) -> bool {
        violation_of(self.limits, q) == 0.0
    }
}
