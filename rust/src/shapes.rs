//! Shapes of the batch inputs: which arrays are shared by all rows, how many rows and points
//! there are, and the error that names the argument when a shape does not fit.

use crate::error::Result;
use crate::validate::{format_shape, shape_error};

/// A borrowed row-major float64 array: its entries and its shape.
#[derive(Debug, Clone, Copy)]
pub struct ArrayRef<'a> {
    /// The entries, row-major.
    pub data: &'a [f64],
    /// The shape; its product is `data.len()`.
    pub shape: &'a [usize],
}

impl<'a> ArrayRef<'a> {
    /// Pairs `data` with `shape`.
    pub fn new(data: &'a [f64], shape: &'a [usize]) -> Self {
        debug_assert_eq!(shape.iter().product::<usize>(), data.len());
        Self { data, shape }
    }

    /// The array as one shared row (shape `row`) or one row per batch row (shape `(B, *row)`).
    fn broadcast(
        &self,
        arg: &'static str,
        row: &[usize],
        expected: &str,
    ) -> Result<(Broadcast<'a>, Option<usize>)> {
        let width = row.iter().product();
        if self.shape == row {
            Ok((
                Broadcast {
                    data: self.data,
                    width,
                    shared: true,
                },
                None,
            ))
        } else if self.shape.len() == row.len() + 1 && &self.shape[1..] == row {
            Ok((
                Broadcast {
                    data: self.data,
                    width,
                    shared: false,
                },
                Some(self.shape[0]),
            ))
        } else {
            Err(shape_error(arg, expected, self.shape))
        }
    }
}

/// A row-major input whose rows are either all the same (`shared`, one row stored) or one per
/// batch row.
#[derive(Debug, Clone, Copy)]
pub struct Broadcast<'a> {
    /// The stored rows, flat.
    pub data: &'a [f64],
    /// Entries per row.
    pub width: usize,
    /// One row for every batch row.
    pub shared: bool,
}

impl<'a> Broadcast<'a> {
    /// Row `b` of the batch.
    #[inline]
    pub fn row(&self, b: usize) -> &'a [f64] {
        let start = if self.shared { 0 } else { b * self.width };
        &self.data[start..start + self.width]
    }
}

/// Seeds `(n,)` or `(B, n)` for targets `(B, 2)`: the seeds as a broadcast, and `B`.
pub fn solve_inputs<'a>(
    n: usize,
    seeds: ArrayRef<'a>,
    targets: ArrayRef<'_>,
) -> Result<(Broadcast<'a>, usize)> {
    let batch = match targets.shape {
        [rows, 2] => *rows,
        _ => return Err(shape_error("targets", "(B, 2)", targets.shape)),
    };
    let (seeds, rows) = seeds.broadcast("seeds", &[n], &format!("({n},) or (B, {n})"))?;
    match rows {
        Some(rows) if rows != batch => Err(shape_error(
            "seeds",
            &format!(
                "({n},) or ({batch}, {n}) to match targets {}",
                format_shape(targets.shape)
            ),
            &[rows, n],
        )),
        _ => Ok((seeds, batch)),
    }
}

/// The batch layout of [`crate::batch::plan_batch`].
#[derive(Debug, Clone, Copy)]
pub struct PlanInputs<'a> {
    /// Initial link angles, one row of `n`.
    pub q0: Broadcast<'a>,
    /// Paths, one row of `2 M`.
    pub paths: Broadcast<'a>,
    /// `B`: the number of paths planned.
    pub batch: usize,
    /// `M`: the number of points on each path.
    pub points: usize,
}

/// `q0` `(n,)` or `(B, n)` and `paths` `(M, 2)` or `(B, M, 2)`; one of each plans `B = 1`.
pub fn plan_inputs<'a>(n: usize, q0: ArrayRef<'a>, paths: ArrayRef<'a>) -> Result<PlanInputs<'a>> {
    let points = match paths.shape {
        [m, 2] | [_, m, 2] => *m,
        _ => return Err(shape_error("paths", "(M, 2) or (B, M, 2)", paths.shape)),
    };
    let (path_rows, paths_batch) = paths.broadcast("paths", &[points, 2], "(M, 2) or (B, M, 2)")?;
    let (q0_rows, q0_batch) = q0.broadcast("q0", &[n], &format!("({n},) or (B, {n})"))?;
    let batch = match (q0_batch, paths_batch) {
        (Some(a), Some(b)) if a != b => {
            let expected = format!(
                "({n},) or ({b}, {n}) to match paths {}",
                format_shape(paths.shape)
            );
            return Err(shape_error("q0", &expected, q0.shape));
        }
        (Some(rows), _) | (None, Some(rows)) => rows,
        (None, None) => 1,
    };
    Ok(PlanInputs {
        q0: q0_rows,
        paths: path_rows,
        batch,
        points,
    })
}

/// The number of poses in `q` of shape `(..., n)`.
pub fn pose_rows(n: usize, q: &[usize]) -> Result<usize> {
    match q.split_last() {
        Some((&last, leading)) if last == n => Ok(leading.iter().product()),
        _ => Err(shape_error("q", &format!("(..., {n})"), q)),
    }
}

/// Checks that `lengths` is one-dimensional.
pub fn check_lengths_shape(shape: &[usize]) -> Result<()> {
    match shape {
        [_] => Ok(()),
        _ => Err(shape_error("lengths", "(n,)", shape)),
    }
}
