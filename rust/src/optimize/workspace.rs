//! The buffers of one row of the optimiser, allocated once per block of rows and reused for
//! each: the engine makes one per block, so no row allocates.

use super::ascent::Ascent;
use super::avoid::Avoid;
use super::feasibility::Steps;
use super::maximisers::Maximisers;
use super::problem::{Bounds, Scratch};
use crate::chain::Chain;
use crate::kernel::{joint_points_of, manipulability, Wrt};
use crate::lanes::P;

/// The buffers of one row, allocated once per block of rows and reused for each.
pub(crate) struct Workspace {
    /// The plain sweep's seed points and solution.
    pub(super) old: Vec<P<1>>,
    pub(super) solved: Vec<P<1>>,
    pub(super) scratch: Scratch,
    pub(super) steps: Steps,
    pub(super) ascent: Ascent,
    pub(super) avoid: Avoid,
    /// The joints [`super::avoid::fold`] tries.
    pub(super) pivots: Vec<usize>,
    pub(super) bounds: Bounds,
    /// No joint held (for the feasibility step).
    pub(super) none_held: Vec<bool>,
    /// The gradient of a candidate's score (not read).
    pub(super) gradient: Vec<f64>,
    pub(super) maximisers: Maximisers,
    /// The best pose so far and the current start's, joint angles.
    pub(super) best: Vec<f64>,
    pub(super) current: Vec<f64>,
    /// The seed of the row, joint angles, and a spare pose.
    pub(super) seed: Vec<f64>,
    pub(super) spare: Vec<f64>,
    /// Whether the sweep was seeded at the anchor instead of the seed (the link measure's
    /// tie-break, see `maximisers`).
    pub(super) from_anchor: bool,
    /// See [`Workspace::continue_path`].
    pub(super) carry: bool,
}

impl Workspace {
    /// Buffers for an arm of `n` links.
    pub fn new(n: usize) -> Self {
        Self {
            old: vec![P::zero(); n + 1],
            solved: vec![P::zero(); n + 1],
            scratch: Scratch::new(n),
            steps: Steps::new(n),
            ascent: Ascent::new(n),
            avoid: Avoid::new(n),
            pivots: Vec::new(),
            bounds: Bounds::new(n),
            none_held: vec![false; n],
            gradient: vec![0.0; n],
            maximisers: Maximisers::new(n),
            best: vec![0.0; n],
            current: vec![0.0; n],
            seed: vec![0.0; n],
            spare: vec![0.0; n],
            from_anchor: false,
            carry: false,
        }
    }

    /// Whether the next row continues a path from the previous one's pose: its ascent then
    /// starts with the previous ascent's curvature estimate. Set per path point by the caller
    /// (never across paths or rows, whose results must not depend on their neighbours).
    pub fn continue_path(&mut self, on: bool) {
        self.carry = on;
    }

    /// The manipulability (link angles, internal units) of link angles `q`.
    pub fn manipulability(&mut self, chain: &Chain, q: &[f64]) -> f64 {
        joint_points_of(chain, q, &mut self.scratch.points);
        manipulability(&self.scratch.points, Wrt::Link).0[0]
    }
}
