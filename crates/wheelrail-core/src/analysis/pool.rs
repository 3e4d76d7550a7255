//! The worker pool that sweeps, maps, basin grids and the paper study run their points on,
//! with its one rule for the thread count (the CLI's `--threads` and Python's `threads=`).

use crate::error::ParamError;

/// The most worker threads (each has its own stack).
pub const MAX_THREADS: usize = 1024;

/// Each worker's stack (bytes). The solver keeps its Runge-Kutta stages on the stack, and a
/// tangent run of n components carries n(n + 2) doubles per stage: a 40-component user
/// system's orbit or spectrum needs about 2 MiB (BENCHMARKS.md, "User systems through the
/// analyses"), rayon's default. Only the pages a worker touches are committed.
pub const WORKER_STACK_BYTES: usize = 16 << 20;

/// Why a worker pool could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PoolError {
    /// The thread count breaks its rule.
    #[error(transparent)]
    Threads(#[from] ParamError),
    /// The operating system refused the threads.
    #[error("cannot start {threads} worker threads: {reason}")]
    Start {
        /// The threads asked for.
        threads: usize,
        /// The system's reason.
        reason: String,
    },
}

/// A rayon pool of `threads` workers (all cores when `None`) and its size; `threads` must
/// be in 1 ..= [`MAX_THREADS`]. Signed, so that a front end passes a user's negative value on
/// and the error names it.
///
/// ```
/// use wheelrail_core::analysis::pool::worker_pool;
/// let (pool, n) = worker_pool(Some(2)).unwrap();
/// assert_eq!((pool.current_num_threads(), n), (2, 2));
/// let err = worker_pool(Some(-1)).unwrap_err().to_string();
/// assert_eq!(err, "invalid value -1 for `threads`: must be >= 1");
/// ```
pub fn worker_pool(threads: Option<i64>) -> Result<(rayon::ThreadPool, usize), PoolError> {
    let threads = match threads {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(n) if n < 1 => {
            return Err(ParamError::new("threads", n as f64, "must be >= 1").into());
        }
        Some(n) if n as u64 > MAX_THREADS as u64 => {
            return Err(ParamError::new(
                "threads",
                n as f64,
                format!("must be at most {MAX_THREADS}"),
            )
            .into());
        }
        Some(n) => n as usize,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(WORKER_STACK_BYTES)
        .build()
        .map_err(|e| PoolError::Start {
            threads,
            reason: e.to_string(),
        })?;
    Ok((pool, threads))
}
