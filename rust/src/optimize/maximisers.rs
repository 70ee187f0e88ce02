//! The link measure's maximisers, reached directly: with link angles
//! `4 m^2 = (sum l^2)^2 - |S|^2`, `S = sum_k l_k^2 e^(2 i q_k)`, so every pose of the target with
//! `S = 0` is a global maximum, `m = sum(l^2) / 2`. Where such poses exist they form a whole
//! set, `(n - 4)`-dimensional, and an ascent would stop anywhere on it (and, seeded from the
//! previous point of a path, wander along it). Here:
//!
//! [`reach`] is Newton on the four equations "end effector on the target, `S = 0`" with
//! least-norm steps (a 4 x 4 solve, O(n) a step): quadratic convergence from a nearby pose, a
//! few steps from the sweep's. `S` and its derivatives come from the link vectors `(dx, dy)`:
//! `l^2 e^(2iq) = dx^2 - dy^2 + 2 i dx dy`, no trigonometry.
//!
//! The tie between the maximisers is broken by where Newton starts: the sweep of an anchor
//! pose (the seed of a row, the first pose `q0` of a path), not the previous point's optimum.
//! The least-norm steps from there reach the maximiser "nearest" the anchor's own sweep, a
//! function of the target and the anchor alone, so a closed path seeded point by point comes
//! back to its start, and consecutive points move as little as the anchor's sweeps do.

use super::problem::{first_step, xy, Problem, Scratch, NEWTON_TURN};
use crate::chain::Vec2;
use nalgebra::{Matrix4, Vector4};

/// Newton steps of [`reach`] at most.
const STEPS: usize = 12;
/// Halvings of a Newton step.
const HALVINGS: usize = 6;
/// Steps in a row that do not halve the residual before giving up: far from a root Newton
/// may creep for a step or two, near one it converges quadratically.
const SLOW_STEPS: usize = 3;
/// A residual below this (relative to the reach, or to `sum(l^2)` for `S`) is rounding.
const CLOSE: f64 = 1e-13;

/// Buffers of the maximiser steps.
pub(super) struct Maximisers {
    /// The four constraint rows' column per joint: end effector (x, y), `S` (re, im) / reach.
    columns: Vec<Vector4<f64>>,
    step: Vec<f64>,
    trial: Vec<f64>,
}

impl Maximisers {
    pub fn new(n: usize) -> Self {
        Self {
            columns: vec![Vector4::zeros(); n],
            step: vec![0.0; n],
            trial: vec![0.0; n],
        }
    }
}

/// The constraints at the pose of `scratch.points`: `(p_n - t, S / reach)`, with their columns
/// into `columns`.
fn constraints(
    problem: &Problem<'_>,
    scratch: &Scratch,
    columns: &mut [Vector4<f64>],
) -> Vector4<f64> {
    let n = problem.n();
    let reach = problem.chain.reach();
    let points = &scratch.points;
    let end = xy(points[n]);
    // Column j of S: sum over k >= j of d(l_k^2 e^(2 i q_k))/dq_k = 2i l_k^2 e^(2 i q_k).
    let (mut s, mut behind) = (Vec2::zeros(), Vec2::zeros());
    for k in (0..n).rev() {
        let d = xy(points[k + 1]) - xy(points[k]);
        let square = Vec2::new(d.x * d.x - d.y * d.y, 2.0 * d.x * d.y);
        s += square;
        behind += Vec2::new(-2.0 * square.y, 2.0 * square.x) / reach;
        let arm = end - xy(points[k]);
        columns[k] = Vector4::new(-arm.y, arm.x, behind.x, behind.y);
    }
    let miss = end - problem.target;
    Vector4::new(miss.x, miss.y, s.x / reach, s.y / reach)
}

/// `(C C^T)^-1 r` over the columns, `None` at a pose where the four rows are dependent.
fn solve(columns: &[Vector4<f64>], r: Vector4<f64>) -> Option<Vector4<f64>> {
    let gram: Matrix4<f64> = columns.iter().map(|c| c * c.transpose()).sum();
    gram.cholesky().map(|c| c.solve(&r))
}

/// Newton from `theta` onto a maximiser of the target; `theta` exact (swept) either way.
/// Whether it got there.
pub(super) fn reach(
    problem: &Problem<'_>,
    scratch: &mut Scratch,
    work: &mut Maximisers,
    theta: &mut [f64],
) -> bool {
    let reach = problem.chain.reach();
    problem.place(theta, scratch);
    let mut residual = constraints(problem, scratch, &mut work.columns);
    let mut converged = false;
    let mut slow = 0;
    for _ in 0..STEPS {
        let size = residual.norm();
        if size <= CLOSE * reach {
            converged = true;
            break;
        }
        if slow == SLOW_STEPS {
            break; // Newton near a root at least halves the residual: no maximiser near
        }
        let Some(lambda) = solve(&work.columns, residual) else {
            break;
        };
        for (step, column) in work.step.iter_mut().zip(&work.columns) {
            *step = -column.dot(&lambda);
        }
        let mut alpha = first_step(&work.step, NEWTON_TURN);
        let mut accepted = false;
        for _ in 0..HALVINGS {
            for ((t, a), d) in work.trial.iter_mut().zip(theta.iter()).zip(&work.step) {
                *t = a + alpha * d;
            }
            problem.place(&work.trial, scratch);
            let trial = constraints(problem, scratch, &mut work.columns);
            if trial.norm() < (1.0 - 1e-4 * alpha) * size {
                theta.copy_from_slice(&work.trial);
                slow = if trial.norm() <= 0.5 * size {
                    0
                } else {
                    slow + 1
                };
                residual = trial;
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            // Rounding, or no maximiser from here: the columns may be a trial's, so refresh.
            problem.place(theta, scratch);
            residual = constraints(problem, scratch, &mut work.columns);
            converged = residual.norm() <= 1e3 * CLOSE * reach;
            break;
        }
    }
    problem.retract(theta, scratch);
    converged
}
