//! Whether the straight motion in link angles between two poses keeps clear of a scene,
//! certified rather than sampled.
//!
//! Along `q(s) = q_a + s dq`, `s` in `[0, 1]`, `dq` the link angles' differences wrapped to
//! `(-pi, pi]` (each link turns the short way), a point of link `k` travels at most
//! `M_k = sum_{j <= k} l_j |dq_j|`, and the relative motion of two links `i < j` at most
//! `sum_{i <= m <= j} l_m |dq_m|` (the links before `i` move both alike). A gap (signed
//! distance less what the scene asks for) shrinks no faster than its points move, so at `s` it
//! is at least `max(g_a - s M, g_b - (1 - s) M)`, whose least over `s` is
//! `(g_a + g_b - M) / 2`: the motion is certified when every constraint has
//! `g_a >= 0`, `g_b >= 0` and `g_a + g_b >= M`. Where one does not, the motion is halved at its
//! middle pose and each half certified the same way, down to [`DEPTH`] halvings; a pose found
//! colliding, or the depth reached, leaves it uncertified.

use super::contacts::gaps;
use super::distance::Pt;
use super::Scene;
use crate::chain::Chain;
use crate::kernel::joint_points_of;
use crate::lanes::P;
use crate::limits::wrap;

/// Halvings at most: a motion uncertified at pieces of 1/4096 of it comes too close.
pub(crate) const DEPTH: u32 = 12;

/// Buffers of one certification, allocated once per block of rows.
pub(crate) struct Certify {
    lanes: Vec<P<1>>,
    points: Vec<Pt>,
}

impl Certify {
    pub fn new(n: usize) -> Self {
        Self {
            lanes: vec![P::zero(); n + 1],
            points: vec![[0.0; 2]; n + 1],
        }
    }

    /// Every constraint's gap at link angles `q`, in [`gaps`]' order.
    pub(crate) fn gaps_at(&mut self, chain: &Chain, scene: &Scene, q: &[f64]) -> Vec<f64> {
        joint_points_of(chain, q, &mut self.lanes);
        for (slot, p) in self.points.iter_mut().zip(&self.lanes) {
            *slot = [p.x.0[0], p.y.0[0]];
        }
        let mut out = Vec::new();
        gaps(scene, &self.points, &mut out);
        out
    }
}

/// Whether the straight motion in link angles from `from` to `to` is certified clear of
/// `scene` (in the internal units of `chain`, the arm: see [`Scene::scaled`]).
pub(crate) fn certified(
    chain: &Chain,
    scene: &Scene,
    from: &[f64],
    to: &[f64],
    work: &mut Certify,
) -> bool {
    let (ga, gb) = (
        work.gaps_at(chain, scene, from),
        work.gaps_at(chain, scene, to),
    );
    certified_between(chain, scene, (from, &ga), (to, &gb), work)
}

/// [`certified`] with the ends' gaps known ([`Certify::gaps_at`]): a planner that tries many
/// motions between the same poses measures each pose once.
pub(crate) fn certified_between(
    chain: &Chain,
    scene: &Scene,
    (from, ga): (&[f64], &[f64]),
    (to, gb): (&[f64], &[f64]),
    work: &mut Certify,
) -> bool {
    halves(chain, scene, from, ga, to, gb, DEPTH, work)
}

#[allow(clippy::too_many_arguments)] // two poses with their gaps, the depth left, buffers
fn halves(
    chain: &Chain,
    scene: &Scene,
    a: &[f64],
    ga: &[f64],
    b: &[f64],
    gb: &[f64],
    depth: u32,
    work: &mut Certify,
) -> bool {
    if ga.iter().chain(gb).any(|g| g.is_nan() || *g < 0.0) {
        return false; // an end collides (or a NaN pose)
    }
    let n = chain.n();
    let lengths = chain.lengths();
    // How far each link's points may travel: its own turn (l_k |dq_k|), internal units.
    let turn: Vec<f64> = (0..n)
        .map(|k| lengths[k] * wrap(b[k] - a[k]).abs())
        .collect();
    let bounds = motion_bounds(scene, &turn);
    // Rounding slack: the gaps and bounds are each a few roundings of lengths up to the reach.
    let slack = 1e-12 * chain.reach();
    if ga
        .iter()
        .zip(gb)
        .zip(&bounds)
        .all(|((x, y), m)| x + y >= m + slack)
    {
        return true;
    }
    if depth == 0 {
        return false;
    }
    let middle: Vec<f64> = (0..n).map(|k| a[k] + 0.5 * wrap(b[k] - a[k])).collect();
    let gm = work.gaps_at(chain, scene, &middle);
    halves(chain, scene, a, ga, &middle, &gm, depth - 1, work)
        && halves(chain, scene, &middle, &gm, b, gb, depth - 1, work)
}

/// Each constraint's travel bound, in [`gaps`]' order, from the links' own turns `turn`:
/// link `k` against an obstacle, `sum_{j <= k} turn_j`; links `i < j`, `sum_{i..=j} turn`.
fn motion_bounds(scene: &Scene, turn: &[f64]) -> Vec<f64> {
    let n = turn.len();
    let obstacles = scene.circles.len() + scene.polygons.len();
    let mut prefix = vec![0.0; n + 1];
    for k in 0..n {
        prefix[k + 1] = prefix[k] + turn[k];
    }
    let mut out = Vec::with_capacity(n * obstacles);
    for k in 0..n {
        out.extend(std::iter::repeat_n(prefix[k + 1], obstacles));
    }
    if scene.self_collision {
        for i in 0..n {
            for j in i + 2..n {
                out.push(prefix[j + 1] - prefix[i]);
            }
        }
    }
    out
}
