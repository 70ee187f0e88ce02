//! Row-parallel execution: output buffers cut into blocks of whole rows, a kernel run on each
//! block on a thread pool, and a caller that can stop the job between blocks.
//!
//! Every row is computed by the same code whatever the split, so results do not depend on the
//! thread count. The pools are planarik's own, not rayon's global one, so that a process forked
//! after using them (Linux's default for `multiprocessing`) builds fresh ones instead of waiting
//! forever on threads that do not exist in the child.

use crate::error::{Error, Result};
use rayon::{ThreadPool, ThreadPoolBuilder};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// Whether a job has been asked to stop, for the long rows (the optimiser) to check between
/// iterations. On a worker it reads the flag the waiting caller sets; on the calling thread
/// itself it asks the caller's `interrupted()` directly, at most every [`POLL`].
pub(crate) struct Stop<'a> {
    flag: &'a AtomicBool,
    ask: Option<&'a (dyn Fn() -> bool + Sync)>,
    calls: Cell<u32>,
    asked: Cell<Option<Instant>>,
}

impl<'a> Stop<'a> {
    /// Never asks: reads `flag` alone.
    pub fn flag(flag: &'a AtomicBool) -> Self {
        Self {
            flag,
            ask: None,
            calls: Cell::new(0),
            asked: Cell::new(None),
        }
    }

    /// Asks `interrupted()` now and then (only on the thread that may call it), and raises
    /// `flag` once it says yes.
    pub fn asking(flag: &'a AtomicBool, interrupted: &'a (dyn Fn() -> bool + Sync)) -> Self {
        Self {
            ask: Some(interrupted),
            ..Self::flag(flag)
        }
    }

    /// Whether to stop now. Cheap: a relaxed load, and a clock read every 64 calls.
    pub fn requested(&self) -> bool {
        if self.flag.load(Ordering::Relaxed) {
            return true;
        }
        let Some(ask) = self.ask else {
            return false;
        };
        let calls = self.calls.get().wrapping_add(1);
        self.calls.set(calls);
        if !calls.is_multiple_of(64) {
            return false;
        }
        let now = Instant::now();
        if self.asked.get().is_some_and(|at| now - at < POLL) {
            return false;
        }
        self.asked.set(Some(now));
        if ask() {
            self.flag.store(true, Ordering::Relaxed);
            return true;
        }
        false
    }
}

/// Output rows of a row-major buffer: `data.len() / width` rows of `width` entries.
#[derive(Debug)]
pub(crate) struct Rows<'a, T> {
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
pub(crate) trait SplitRows: Send + Sized {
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

/// An optional output: cut when present.
impl<A: SplitRows> SplitRows for Option<A> {
    fn rows(&self) -> usize {
        self.as_ref().map_or(usize::MAX, SplitRows::rows)
    }
    fn split(self, at: usize) -> (Self, Self) {
        match self {
            Some(a) => {
                let (head, tail) = a.split(at);
                (Some(head), Some(tail))
            }
            None => (None, None),
        }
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

/// Rows per block for rows costing about `cost` link-solves each: blocks of ~32k amortise the
/// per-block scratch and scheduling, stay well under a millisecond (so a stop request is seen
/// quickly), and leave many blocks to balance; never fewer rows than the widest lane group.
pub(crate) fn block_rows(cost: usize) -> usize {
    (32_768 / cost.max(1)).max(16)
}

/// How often the caller asks whether to stop while the workers run.
const POLL: Duration = Duration::from_millis(20);

/// Runs `kernel(first_row, block)` over blocks of at most `grain` rows of `out`.
///
/// `threads = None` uses the default pool (`RAYON_NUM_THREADS`, else all cores), `Some(k)` a
/// pool of `min(k, cores)` threads. A job of one block, or on one thread, runs on the calling
/// thread, asking `interrupted()` between blocks and, through its [`Stop`], within them.
/// Otherwise the calling thread waits, asking `interrupted()` every 20 ms. Once it says yes, no
/// further block starts, the running ones see their `Stop` raised, and the call fails with
/// [`Error::Interrupted`] (what was written is to be discarded).
pub(crate) fn for_each_block<O, F>(
    threads: Option<usize>,
    interrupted: &(dyn Fn() -> bool + Sync),
    out: O,
    grain: usize,
    kernel: F,
) -> Result<()>
where
    O: SplitRows,
    F: Fn(usize, O, &Stop<'_>) + Sync,
{
    let grain = grain.max(1);
    let stop = AtomicBool::new(false);
    let stopped = |stop: &AtomicBool| {
        if stop.load(Ordering::Relaxed) {
            Err(Error::Interrupted)
        } else {
            Ok(())
        }
    };
    if out.rows() <= grain {
        kernel(0, out, &Stop::asking(&stop, interrupted));
        return stopped(&stop);
    }
    let blocks = split_into_blocks(out, grain);
    if threads == Some(1) {
        let asking = Stop::asking(&stop, interrupted);
        for (first, block) in blocks {
            if interrupted() {
                return Err(Error::Interrupted);
            }
            kernel(first, block, &asking);
            stopped(&stop)?;
        }
        return Ok(());
    }
    let pool = pool(threads)?;
    let remaining = AtomicUsize::new(blocks.len());
    let finished = (Mutex::new(()), Condvar::new());
    pool.in_place_scope(|scope| {
        for (first, block) in blocks {
            let (kernel, stop, remaining, finished) = (&kernel, &stop, &remaining, &finished);
            scope.spawn(move |_| {
                // A guard, so a panicking kernel still counts its block as done.
                let _done = Done(remaining, finished);
                if !stop.load(Ordering::Relaxed) {
                    kernel(first, block, &Stop::flag(stop));
                }
            });
        }
        let mut guard = finished.0.lock().unwrap_or_else(|e| e.into_inner());
        while remaining.load(Ordering::Acquire) > 0 {
            guard = match finished.1.wait_timeout(guard, POLL) {
                Ok((guard, _)) => guard,
                Err(poisoned) => poisoned.into_inner().0,
            };
            if !stop.load(Ordering::Relaxed) && interrupted() {
                stop.store(true, Ordering::Relaxed);
            }
        }
    });
    if stop.load(Ordering::Relaxed) {
        return Err(Error::Interrupted);
    }
    Ok(())
}

/// Counts a block as done and wakes the waiting caller, however the block ends.
struct Done<'a>(&'a AtomicUsize, &'a (Mutex<()>, Condvar));

impl Drop for Done<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
        let _lock = self.1 .0.lock();
        self.1 .1.notify_all();
    }
}

/// `out` cut into blocks of `grain` rows, with the index of each block's first row.
fn split_into_blocks<O: SplitRows>(mut out: O, grain: usize) -> Vec<(usize, O)> {
    let mut blocks = Vec::with_capacity(out.rows().div_ceil(grain));
    let mut first = 0;
    while out.rows() > grain {
        let (head, tail) = out.split(grain);
        blocks.push((first, head));
        first += grain;
        out = tail;
    }
    blocks.push((first, out));
    blocks
}

/// The pools of this process: the default one and a few of other sizes, rebuilt after a fork.
struct Pools {
    pid: u32,
    default: Option<Arc<ThreadPool>>,
    /// Pools of other sizes, most recently used last.
    sized: Vec<(usize, Arc<ThreadPool>)>,
}

/// How many pools of sizes other than the default one are kept.
const KEPT_POOLS: usize = 2;

/// The pool for `threads`, built on first use and kept; never cached when it cannot start.
fn pool(threads: Option<usize>) -> Result<Arc<ThreadPool>> {
    static POOLS: Mutex<Option<Pools>> = Mutex::new(None);
    let mut pools = POOLS.lock().unwrap_or_else(|e| e.into_inner());
    let pid = std::process::id();
    if pools.as_ref().is_some_and(|p| p.pid != pid) {
        // A forked child: the parent's workers do not exist here. Leak the pools (dropping one
        // would signal threads that are not there) and build new ones.
        if let Some(stale) = pools.take() {
            std::mem::forget(stale);
        }
    }
    let pools = pools.get_or_insert_with(|| Pools {
        pid,
        default: None,
        sized: Vec::new(),
    });
    let default_size = default_threads();
    let size = threads.map_or(default_size, |k| k.min(cores()));
    if size == default_size {
        if let Some(pool) = &pools.default {
            return Ok(Arc::clone(pool));
        }
        let built = build(size)?;
        pools.default = Some(Arc::clone(&built));
        return Ok(built);
    }
    if let Some(at) = pools.sized.iter().position(|(k, _)| *k == size) {
        let entry = pools.sized.remove(at);
        pools.sized.push(entry);
    } else {
        if pools.sized.len() >= KEPT_POOLS {
            pools.sized.remove(0);
        }
        pools.sized.push((size, build(size)?));
    }
    Ok(Arc::clone(&pools.sized[pools.sized.len() - 1].1))
}

/// A pool of `size` threads, refused cleanly when the process runs out of room for them.
///
/// The threads start one at a time: each is spawned only once the one before is running, past
/// the allocations a new worker makes (its thread-local data, rayon's queues). So when the
/// address space runs out, it is a thread's stack that cannot be mapped, which is an error here,
/// and not a running thread's allocation, which aborts the process. rayon then stops the
/// threads that did start; they are joined before the error returns, so their stacks are given
/// back (but for the few the C library keeps for later threads).
fn build(size: usize) -> Result<Arc<ThreadPool>> {
    let running = Arc::new((Mutex::new(0usize), Condvar::new()));
    let count = Arc::clone(&running);
    let mut started = Vec::new();
    let built = ThreadPoolBuilder::new()
        .num_threads(size)
        .thread_name(|i| format!("planarik-{i}"))
        // Called by each worker once it is set up, before it looks for work.
        .start_handler(move |_| {
            let (workers, changed) = &*count;
            *workers.lock().unwrap_or_else(|e| e.into_inner()) += 1;
            changed.notify_all();
        })
        .spawn_handler(|thread| {
            let mut builder = std::thread::Builder::new();
            if let Some(name) = thread.name() {
                builder = builder.name(name.to_owned());
            }
            if let Some(bytes) = thread.stack_size() {
                builder = builder.stack_size(bytes);
            }
            started.push(builder.spawn(|| thread.run())?);
            let (workers, changed) = &*running;
            let mut workers = workers.lock().unwrap_or_else(|e| e.into_inner());
            while *workers < started.len() {
                workers = changed.wait(workers).unwrap_or_else(|e| e.into_inner());
            }
            Ok(())
        })
        .build();
    match built {
        // The threads live as long as the pool, detached, as rayon's own would be.
        Ok(pool) => Ok(Arc::new(pool)),
        Err(e) => {
            for thread in started {
                // A worker that panicked has nothing to report: the pool is refused either way.
                let _ = thread.join();
            }
            Err(Error::ThreadPool(format!("{size} threads: {e}")))
        }
    }
}

/// The number of cores this process may run on.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The default pool's size: `RAYON_NUM_THREADS` if it is a positive integer, else the cores.
fn default_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&k| k > 0)
        .unwrap_or_else(cores)
}
