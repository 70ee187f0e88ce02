//! What a pose is chosen for among the exact solutions of a target: log manipulability, a
//! smooth distance to the joint limits, closeness to a rest pose. Values and gradients with
//! respect to the joint angles, O(n); the manipulability and its gradient come from the kernel.

use crate::chain::{Chain, Vec2};
use crate::error::{Error, Result};
use crate::kernel::{log_manipulability, Wrt};
use crate::lanes::{F, P};
use crate::limits::{wrap, Limits};

/// The objective to maximise over the self-motion of a target.
///
/// `f(q) = log m(q) + limit_margin * margin(q) - rest_weight * |theta(q) - theta(rest)|^2`, where
/// `m` is the manipulability in the chosen parametrisation (left out when `measure` is `None`),
/// `margin` is `-sum ((theta_k - centre_k) / half_span_k)^2` over the joints with two finite
/// bounds (0 at every centre, -1 at a bound), and joint-angle differences are wrapped.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// Which manipulability to maximise (its log), if any.
    pub measure: Option<Wrt>,
    /// Weight of the distance-to-limits term, `>= 0`.
    pub limit_margin: f64,
    /// A rest pose (link angles, `(n,)`), if any.
    pub rest: Option<Vec<f64>>,
    /// Weight of the squared joint-angle distance to `rest`, `>= 0`.
    pub rest_weight: f64,
}

impl Objective {
    /// Checks the weights (finite, `>= 0`) and the rest pose (`n` finite angles).
    pub fn new(
        n: usize,
        measure: Option<Wrt>,
        limit_margin: f64,
        rest: Option<Vec<f64>>,
        rest_weight: f64,
    ) -> Result<Self> {
        for (field, weight) in [("limit_margin", limit_margin), ("rest_weight", rest_weight)] {
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(Error::BadObjective {
                    field,
                    message: format!("must be a finite number >= 0, got {weight}"),
                });
            }
        }
        if let Some(rest) = &rest {
            if let Some(k) = rest.iter().position(|v| !v.is_finite()) {
                return Err(Error::BadObjective {
                    field: "rest",
                    message: format!("entry [{k}] is {}; every entry must be finite", rest[k]),
                });
            }
        }
        let objective = Self {
            measure,
            limit_margin,
            rest,
            rest_weight,
        };
        objective.check_links(n)?;
        Ok(objective)
    }

    /// Fails unless the rest pose, if any, has one angle per link of an arm of `n` links: an
    /// objective is checked once when made, and against each arm it is used with.
    pub fn check_links(&self, n: usize) -> Result<()> {
        match &self.rest {
            Some(rest) if rest.len() != n => Err(Error::BadObjective {
                field: "rest",
                message: format!("expected shape ({n},), got ({},)", rest.len()),
            }),
            _ => Ok(()),
        }
    }
}

/// The value of what the optimiser maximises at a pose, and its gradient by the joint angles.
pub(crate) trait Goal {
    /// `f` at the pose with joint angles `theta` (unwrapped) and joint points `points`
    /// (internal units), writing `df/dtheta` into `g`; `lanes` (`n`) is scratch.
    fn evaluate(&self, theta: &[f64], points: &[P<1>], lanes: &mut [F<1>], g: &mut [f64]) -> f64;

    /// A number no pose of the target scores above: once reached, no start can do better.
    fn bound(&self) -> f64;

    /// Whether `value` has reached [`Goal::bound`] (to `1e-12`, relative, its rounding).
    fn reached(&self, value: f64) -> bool {
        let bound = self.bound();
        value >= bound - 1e-12 * bound.abs().max(1.0)
    }
}

/// An [`Objective`] on an arm with its limits, for one target.
pub(crate) struct Scored<'a> {
    pub chain: &'a Chain,
    pub limits: Option<&'a Limits>,
    pub objective: &'a Objective,
    /// The target (internal units), for the bound.
    pub target: Vec2,
}

impl Objective {
    /// Whether this is the link measure alone on an arm `limited` or not (the other terms
    /// weigh nothing): its maximisers are then known in closed form (`optimize::maximisers`).
    pub(crate) fn link_measure_only(&self, limited: bool) -> bool {
        self.measure == Some(Wrt::Link)
            && (self.limit_margin == 0.0 || !limited)
            && (self.rest.is_none() || self.rest_weight == 0.0)
    }
}

impl Scored<'_> {
    /// [`Objective::link_measure_only`] on this arm.
    pub fn link_measure_only(&self) -> bool {
        self.objective.link_measure_only(self.limits.is_some())
    }
}

impl Goal for Scored<'_> {
    fn evaluate(&self, theta: &[f64], points: &[P<1>], lanes: &mut [F<1>], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        let n = theta.len();
        let mut value = 0.0;
        if let Some(wrt) = self.objective.measure {
            let log = log_manipulability(points, wrt, lanes).0[0];
            if !log.is_finite() {
                return f64::NEG_INFINITY; // singular: no gradient to follow from here
            }
            value += log;
            // By the link angles; joint angle k turns links k.. : suffix sums.
            let mut behind = 0.0;
            for k in (0..n).rev() {
                behind += lanes[k].0[0];
                g[k] = behind;
            }
        }
        if let (Some(limits), true) = (self.limits, self.objective.limit_margin > 0.0) {
            let weight = self.objective.limit_margin;
            for k in 0..n {
                // One-sided, free or fixed joints have no centre to keep away from the bounds.
                if let Some((off, half)) = limits.centred(k, theta[k]) {
                    value -= weight * off * off;
                    g[k] -= weight * 2.0 * off / half;
                }
            }
        }
        if let (Some(rest), true) = (&self.objective.rest, self.objective.rest_weight > 0.0) {
            let weight = self.objective.rest_weight;
            for k in 0..n {
                let rest_k = if k == 0 {
                    rest[0]
                } else {
                    rest[k] - rest[k - 1]
                };
                let off = wrap(theta[k] - rest_k);
                value -= weight * off * off;
                g[k] -= weight * 2.0 * off;
            }
        }
        value
    }

    /// The margin and rest terms are at most 0. With link angles `m <= sum(l^2) / 2` (from
    /// `4 m^2 = (sum l^2)^2 - |sum l_k^2 e^(2 i q_k)|^2`, reached where the sum vanishes); with
    /// joint angles `m <= trace(G) / 2` (the geometric mean of `G`'s two eigenvalues is at most
    /// their mean), and column `k`, `t - p_k`, is at most `min(|t| + R_k, R_n - R_k)` long.
    fn bound(&self) -> f64 {
        let reach = self.chain.reach();
        match self.objective.measure {
            None => 0.0,
            Some(Wrt::Link) => {
                let sum: f64 = self.chain.lengths().iter().map(|l| l * l).sum();
                (0.5 * sum).ln()
            }
            Some(Wrt::Joint) => {
                let t = self.target.norm();
                let trace: f64 = (0..self.chain.n())
                    .map(|k| {
                        let behind = self.chain.outer(k);
                        let longest = (t + behind).min(reach - behind);
                        longest * longest
                    })
                    .sum();
                (0.5 * trace).ln()
            }
        }
    }
}
#[cfg(test)]
#[path = "objective_tests.rs"]
mod tests;
