//! What a pose is chosen for among the exact solutions of a target: log manipulability, a
//! smooth distance to the joint limits, closeness to a rest pose; and the joint-limit violation
//! that feasibility minimises. Values and gradients with respect to the link angles, O(n).

use crate::chain::Chain;
use crate::error::{Error, Result};
use crate::kernel::Wrt;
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
            if rest.len() != n {
                return Err(Error::BadObjective {
                    field: "rest",
                    message: format!("expected shape ({n},), got ({},)", rest.len()),
                });
            }
            if let Some(k) = rest.iter().position(|v| !v.is_finite()) {
                return Err(Error::BadObjective {
                    field: "rest",
                    message: format!("entry [{k}] is {}; every entry must be finite", rest[k]),
                });
            }
        }
        Ok(Self {
            measure,
            limit_margin,
            rest,
            rest_weight,
        })
    }
}

/// Joint angles of link angles: `theta_1 = q_1`, `theta_k = q_k - q_(k-1)`.
pub(crate) fn joint_angles(q: &[f64], theta: &mut [f64]) {
    for k in 0..q.len() {
        theta[k] = if k == 0 { q[0] } else { q[k] - q[k - 1] };
    }
}

/// Joint angle `k` of link angles `q`.
#[inline]
pub(crate) fn joint_angle(q: &[f64], k: usize) -> f64 {
    if k == 0 {
        q[0]
    } else {
        q[k] - q[k - 1]
    }
}

/// Adds `d`, a derivative by `theta_k`, into the link-angle gradient `g`: `theta_k` grows with
/// `q_k` and shrinks with `q_(k-1)`.
#[inline]
fn add_joint_derivative(g: &mut [f64], k: usize, d: f64) {
    g[k] += d;
    if k > 0 {
        g[k - 1] -= d;
    }
}

/// The value of what the optimiser maximises, and its gradient in `g` (link angles).
pub(crate) trait Goal {
    /// `f(q)`, writing `df/dq` into `g`.
    fn value_and_gradient(&self, q: &[f64], g: &mut [f64]) -> f64;

    /// Whether `q` is good enough to stop at once.
    fn done(&self, _q: &[f64]) -> bool {
        false
    }
}

/// An [`Objective`] on an arm with its limits.
pub(crate) struct Scored<'a> {
    pub chain: &'a Chain,
    pub limits: Option<&'a Limits>,
    pub objective: &'a Objective,
}

impl Goal for Scored<'_> {
    fn value_and_gradient(&self, q: &[f64], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        let mut value = 0.0;
        if let Some(wrt) = self.objective.measure {
            value += log_manipulability(self.chain, q, wrt, g);
        }
        if let (Some(limits), true) = (self.limits, self.objective.limit_margin > 0.0) {
            let weight = self.objective.limit_margin;
            for k in 0..q.len() {
                // One-sided, free or fixed joints have no centre to keep away from the bounds.
                if let Some((off, half)) = limits.centred(k, joint_angle(q, k)) {
                    value -= weight * off * off;
                    add_joint_derivative(g, k, -weight * 2.0 * off / half);
                }
            }
        }
        if let (Some(rest), true) = (&self.objective.rest, self.objective.rest_weight > 0.0) {
            let weight = self.objective.rest_weight;
            for k in 0..q.len() {
                let off = wrap(joint_angle(q, k) - joint_angle(rest, k));
                value -= weight * off * off;
                add_joint_derivative(g, k, -weight * 2.0 * off);
            }
        }
        value
    }
}

/// Closeness to a pose `theta_near` (joint angles): `-|theta - theta_near|^2`, wrapped; what is
/// maximised under limits when no objective is given.
pub(crate) struct Nearest<'a> {
    pub near: &'a [f64],
}

impl Goal for Nearest<'_> {
    fn value_and_gradient(&self, q: &[f64], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        let mut value = 0.0;
        for k in 0..q.len() {
            let off = wrap(joint_angle(q, k) - self.near[k]);
            value -= off * off;
            add_joint_derivative(g, k, -2.0 * off);
        }
        value
    }
}

/// `sum_k violation_k^2` of the joint angles of `q` against `limits` with the bounds moved
/// `margin` inward (at most a quarter of each span), gradient into `g`.
pub(crate) fn violation_inside(limits: &Limits, margin: f64, q: &[f64], g: &mut [f64]) -> f64 {
    g.fill(0.0);
    let mut total = 0.0;
    for k in 0..q.len() {
        let excess = limits.excess(k, joint_angle(q, k), margin);
        if excess != 0.0 {
            total += excess * excess;
            add_joint_derivative(g, k, 2.0 * excess);
        }
    }
    total
}

/// `sum_k |violation_k|`: whether and by how much the limits are broken (not squared, so a
/// violation of 1e-170 rad does not underflow to "within").
pub(crate) fn violation_of(limits: &Limits, q: &[f64]) -> f64 {
    (0..q.len())
        .map(|k| limits.violation(k, joint_angle(q, k)))
        .sum()
}

/// `log m(q)` (internal units) and its gradient added into `g`.
///
/// With `u_k` the Jacobian's columns turned by 90 degrees (`l_k e_k` for link angles, `p_n -
/// p_(k-1)` for joint angles) and `G = sum u_k u_k^T`, `m^2 = det G`, and `d log m / dq_j =
/// (G^-1 U_j) . (l_j e_j^perp)` where `U_j` sums the columns that move with `q_j`.
fn log_manipulability(chain: &Chain, q: &[f64], wrt: Wrt, g: &mut [f64]) -> f64 {
    let lengths = chain.lengths();
    let link = |k: usize| {
        let (s, c) = q[k].sin_cos();
        (lengths[k] * c, lengths[k] * s)
    };
    let end = (0..q.len()).fold((0.0, 0.0), |e, k| {
        let l = link(k);
        (e.0 + l.0, e.1 + l.1)
    });
    // Columns u_k: link vectors, or the end effector seen from joint k - 1.
    let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
    let mut behind = (0.0, 0.0); // joint k - 1
    for k in 0..q.len() {
        let l = link(k);
        let u = match wrt {
            Wrt::Link => l,
            Wrt::Joint => (end.0 - behind.0, end.1 - behind.1),
        };
        behind = (behind.0 + l.0, behind.1 + l.1);
        xx += u.0 * u.0;
        yy += u.1 * u.1;
        xy += u.0 * u.1;
    }
    let det = xx * yy - xy * xy;
    if det.is_nan() || det <= 0.0 {
        return f64::NEG_INFINITY; // singular: no gradient to follow from here
    }
    let (ixx, iyy, ixy) = (yy / det, xx / det, -xy / det); // G^-1
    let (mut prefix, mut behind) = ((0.0, 0.0), (0.0, 0.0));
    for (k, slot) in g.iter_mut().enumerate().take(q.len()) {
        let l = link(k);
        let moving = match wrt {
            Wrt::Link => l,
            Wrt::Joint => {
                let u = (end.0 - behind.0, end.1 - behind.1);
                prefix = (prefix.0 + u.0, prefix.1 + u.1);
                prefix
            }
        };
        behind = (behind.0 + l.0, behind.1 + l.1);
        let solved = (
            ixx * moving.0 + ixy * moving.1,
            ixy * moving.0 + iyy * moving.1,
        );
        *slot += solved.0 * -l.1 + solved.1 * l.0;
    }
    0.5 * det.ln()
}
