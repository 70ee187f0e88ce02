//! Row-parallel execution: split output buffers into blocks of whole rows and run a kernel on
//! each block, on all cores or on a pool of a chosen size. Every row is computed by the same code
//! whatever the split, so results do not depend on the thread count.

use crate::error::{Error, Result};
use rayon::{ThreadPool, ThreadPoolBuilder};
use std::sync::{Arc, Mutex, OnceLock};

/// Output rows of a row-major buffer: `data.len() / width` rows of `width` entries.
#[derive(Debug)]
pub struct Rows<'a, T> {
    /// The flat buffer.
    pub data: &'a mut [T],
    /// Entries per row.
    pub width: usize,
}

impl<'a, T> Rows<'a, T> {
    /// Wraps `data` as rows of `width` entries.
    pub fn new(data: &'a mut [T], width: usize) -> Self {
        Self { data, width }
    }
}

/// Output buffers that can be cut between rows; tuples cut all their members at the same row.
pub trait SplitRows: Send + Sized {
    /// The number of rows.
    fn rows(&self) -> usize;
    /// The rows before `at` and the rows from `at`.
    fn split(self, at: usize) -> (Self, Self);
}

impl<T: Send> SplitRows for Rows<'_, T> {
    fn rows(&self) -> usize {
        self.data.len().checked_div(self.width).unwrap_or(0)
    }
    fn split(self, at: usize) -> (Self, Self) {
        let (head, tail) = self.data.split_at_mut(at * self.width);
        (Rows::new(head, self.width), Rows::new(tail, self.width))
    }
}

impl<A: SplitRows, B: SplitRows> SplitRows for (A, B) {
    fn rows(&self) -> usize {
        self.0.rows()
    }
    fn split(self, at: usize) -> (Self, Self) {
        let ((a0, a1), (b0, b1)) = (self.0.split(at), self.1.split(at));
        ((a0, b0), (a1, b1))
    }
}

impl<A: SplitRows, B: SplitRows, C: SplitRows> SplitRows for (A, B, C) {
    fn rows(&self) -> usize {
        self.0.rows()
    }
    fn split(self, at: usize) -> (Self, Self) {
        let ((a0, a1), (b0, b1), (c0, c1)) = (self.0.split(at), self.1.split(at), self.2.split(at));
        ((a0, b0, c0), (a1, b1, c1))
    }
}

/// Rows per block for rows costing about `cost` units each: blocks of ~32k units amortise the
/// per-block scratch allocation and scheduling while leaving many blocks to balance.
pub fn block_rows(cost: usize) -> usize {
    (32_768 / cost.max(1)).max(1)
}

/// Runs `kernel(first_row, block)` over blocks of at most `grain` rows of `out`.
///
/// `threads = None` uses rayon's global pool (all cores, or `RAYON_NUM_THREADS`), `Some(k)` a
/// pool of `k` threads kept for later calls. A job of one block runs on the calling thread.
pub fn for_each_block<O, F>(threads: Option<usize>, out: O, grain: usize, kernel: F) -> Result<()>
where
    O: SplitRows,
    F: Fn(usize, O) + Sync,
{
    let grain = grain.max(1);
    if out.rows() <= grain {
        kernel(0, out);
        return Ok(());
    }
    match threads {
        None => split_and_run(out, 0, grain, &kernel),
        Some(k) => pool(k)?.install(|| split_and_run(out, 0, grain, &kernel)),
    }
    Ok(())
}

fn split_and_run<O: SplitRows, F: Fn(usize, O) + Sync>(
    out: O,
    first: usize,
    grain: usize,
    kernel: &F,
) {
    let rows = out.rows();
    if rows <= grain {
        kernel(first, out);
        return;
    }
    let half = rows / 2;
    let (head, tail) = out.split(half);
    rayon::join(
        || split_and_run(head, first, grain, kernel),
        || split_and_run(tail, first + half, grain, kernel),
    );
}

/// How many pools (of distinct sizes) are kept for later calls.
const KEPT_POOLS: usize = 4;

/// The pools built so far, by size, oldest first.
type Pools = Vec<(usize, Arc<ThreadPool>)>;

/// A pool of `k` threads, built once per size and kept: building one costs far more than a
/// small batch.
fn pool(k: usize) -> Result<Arc<ThreadPool>> {
    static POOLS: OnceLock<Mutex<Pools>> = OnceLock::new();
    let mut pools = POOLS
        .get_or_init(|| Mutex::new(Vec::new()))
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some((_, found)) = pools.iter().find(|(size, _)| *size == k) {
        return Ok(Arc::clone(found));
    }
    let built = ThreadPoolBuilder::new()
        .num_threads(k)
        .thread_name(|i| format!("planarik-{i}"))
        .build()
        .map_err(|e| Error::ThreadPool(e.to_string()))?;
    let built = Arc::new(built);
    // Keep a few sizes: a caller sweeping over thread counts must not pile up idle threads.
    if pools.len() >= KEPT_POOLS {
        pools.remove(0);
    }
    pools.push((k, Arc::clone(&built)));
    Ok(built)
}
