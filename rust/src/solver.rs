//! Solving a run of rows, `LANES` at a time: the scratch a block of the batch engine needs, and
//! the seed points kept between rows that share a seed.

use crate::chain::{Chain, Vec2};
use crate::fastmath::atan2_lanes;
use crate::lanes::{solve_lanes, LANES};
use crate::sweep::{angles_or_nan, solve_points, Status};
use std::ops::Range;

/// Per-block scratch: allocated once per block of rows, never per row.
pub struct RowSolver<'c> {
    chain: &'c Chain,
    clamp: bool,
    /// Seed joint points of each lane, and which seed they belong to.
    seeds: Vec<Vec<Vec2>>,
    seed_keys: [Option<usize>; LANES],
    /// Solved points of a lane group, `[joint][lane]`.
    lanes: Vec<[Vec2; LANES]>,
    /// One row's solved points, contiguous.
    points: Vec<Vec2>,
    /// Whether `emit` needs the points (gathering them out of the lanes costs a copy per row).
    keep_points: bool,
}

impl<'c> RowSolver<'c> {
    /// Scratch for `chain`; `clamp` as in [`solve_points`].
    pub fn new(chain: &'c Chain, clamp: bool) -> Self {
        let joints = chain.n() + 1;
        Self {
            chain,
            clamp,
            seeds: vec![vec![Vec2::zeros(); joints]; LANES],
            seed_keys: [None; LANES],
            lanes: vec![[Vec2::zeros(); LANES]; joints],
            points: vec![Vec2::zeros(); joints],
            keep_points: false,
        }
    }

    /// Hand each row's joint points to `emit` (otherwise it gets an empty slice).
    pub fn keeping_points(mut self) -> Self {
        self.keep_points = true;
        self
    }

    /// Solves `rows`, writing their link angles (NaN if unreachable) into `angles`, `n` per row
    /// from `rows.start`. `seed(row)` names the row's seed, `(key, link angles)`: rows with the
    /// same key share a seed, whose joint points are then computed once. `emit(row, status,
    /// points)` receives each row's joint points if [`Self::keeping_points`] asked for them
    /// (meaningless when the status is unreachable), an empty slice otherwise.
    pub fn run<'s>(
        &mut self,
        rows: Range<usize>,
        seed: impl Fn(usize) -> (usize, &'s [f64]),
        target: impl Fn(usize) -> Vec2,
        angles: &mut [f64],
        mut emit: impl FnMut(usize, Status, &[Vec2]),
    ) {
        let n = self.chain.n();
        let first = rows.start;
        let mut row = rows.start;
        while row + LANES <= rows.end {
            for lane in 0..LANES {
                self.load_seed(lane, seed(row + lane));
            }
            let targets: [Vec2; LANES] = std::array::from_fn(|lane| target(row + lane));
            let old = std::array::from_fn(|lane| self.seeds[lane].as_slice());
            let status = solve_lanes(self.chain, old, targets, self.clamp, &mut self.lanes);
            let block = &mut angles[(row - first) * n..(row - first + LANES) * n];
            self.lane_angles(block);
            for (lane, code) in status.into_iter().enumerate() {
                let row_angles = &mut block[lane * n..(lane + 1) * n];
                let code = match code {
                    Some(code) => {
                        if self.keep_points {
                            for (point, joint) in self.points.iter_mut().zip(&self.lanes) {
                                *point = joint[lane];
                            }
                        }
                        if code == Status::Unreachable {
                            row_angles.fill(f64::NAN);
                        }
                        code
                    }
                    None => self.solve_alone(lane, targets[lane], row_angles),
                };
                emit(row + lane, code, self.emitted());
            }
            row += LANES;
        }
        for row in row..rows.end {
            self.load_seed(0, seed(row));
            let status = self.solve_alone(
                0,
                target(row),
                &mut angles[(row - first) * n..(row - first + 1) * n],
            );
            emit(row, status, self.emitted());
        }
    }

    /// What `emit` gets: the row's points, or nothing if they were not asked for.
    fn emitted(&self) -> &[Vec2] {
        if self.keep_points {
            &self.points
        } else {
            &[]
        }
    }

    /// The link angles of a lane group, `LANES` rows of `n`, computed across lanes at once.
    fn lane_angles(&self, rows: &mut [f64]) {
        let n = self.chain.n();
        for (link, pair) in self.lanes.windows(2).enumerate() {
            let y = std::array::from_fn::<f64, LANES, _>(|lane| pair[1][lane].y - pair[0][lane].y);
            let x = std::array::from_fn::<f64, LANES, _>(|lane| pair[1][lane].x - pair[0][lane].x);
            for (lane, angle) in atan2_lanes(y, x).into_iter().enumerate() {
                rows[lane * n + link] = angle;
            }
        }
    }

    /// Solves one row with the scalar sweep from the seed in lane `lane`.
    fn solve_alone(&mut self, lane: usize, target: Vec2, angles: &mut [f64]) -> Status {
        let status = solve_points(
            self.chain,
            &self.seeds[lane],
            target,
            self.clamp,
            &mut self.points,
        );
        angles_or_nan(status, &self.points, angles);
        status
    }

    fn load_seed(&mut self, lane: usize, (key, angles): (usize, &[f64])) {
        if self.seed_keys[lane] != Some(key) {
            self.chain.joint_points(angles, &mut self.seeds[lane]);
            self.seed_keys[lane] = Some(key);
        }
    }
}
