//! How many threads the engine uses: every core unless told otherwise, by `OMP_NUM_THREADS` (as
//! LAMMPS's OPENMP users set it), by `-pk omp N` on the command line or by `package omp N` in the
//! deck (LAMMPS doc `package.rst`). Results never depend on the number: every parallel loop
//! writes per-atom or per-pair slots and sums them in a fixed order (`engine::force`).
//!
//! The threads are a rayon pool of sable's own, built once, at the first `run`; the run executes
//! inside it, so its parallel loops start from a pool worker. Outside a run (and with one
//! thread) every loop runs on the calling thread.

use std::sync::OnceLock;

static POOL: OnceLock<Option<rayon::ThreadPool>> = OnceLock::new();

/// The number asked for by the environment: `OMP_NUM_THREADS` when it is a positive integer
/// (LAMMPS reads the first entry of a comma list), else every core.
pub fn from_environment() -> usize {
    std::env::var("OMP_NUM_THREADS")
        .ok()
        .and_then(|v| v.split(',').next()?.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(cores)
}

/// The cores of this machine (1 when it cannot tell).
pub fn cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Builds the pool with `n` threads if it does not exist yet (none for one thread); returns the
/// number of threads runs use (the first run's: a later change is reported by the caller).
pub fn ensure(n: usize) -> usize {
    let pool = POOL.get_or_init(|| {
        if n <= 1 {
            return None;
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|k| format!("sable-{k}"))
            .build()
            .ok()
    });
    pool.as_ref().map_or(1, |p| p.current_num_threads())
}

/// Whether a loop over `n` items is worth splitting: on a pool worker with more than one
/// thread, and more than one chunk of work.
#[inline]
pub fn split(n: usize, chunk: usize) -> bool {
    n > chunk && rayon::current_thread_index().is_some() && rayon::current_num_threads() > 1
}

/// The length of the chunks `n` items are split into by the parallel loops: one contiguous
/// share per thread (at least `min`), so that in every pass of every step each thread works on
/// the same atoms and the same part of the list (rayon's first half stays with the thread that
/// splits, the other is taken by the other thread), which then stay in its own core's caches:
/// 4-6 % faster with 2 threads than 8 shares per thread (measured on the vibrated pile).
/// Results never depend on the split.
pub fn chunk_len(n: usize, min: usize) -> usize {
    n.div_ceil(rayon::current_num_threads().max(1)).max(min)
}

/// Runs `f` on a worker of the pool (or here, without a pool).
pub fn run_in_pool<R>(f: impl FnOnce() -> R) -> R {
    match POOL.get().and_then(|p| p.as_ref()) {
        None => f(),
        Some(pool) => {
            // The caller blocks until `f` returns, so what `f` borrows is used by one thread at
            // a time, as if the caller ran it: the state of a run (output handles included)
            // moves to the worker and back, and is never shared.
            struct AssertSend<T>(T);
            unsafe impl<T> Send for AssertSend<T> {}
            let job = AssertSend(f);
            let out = pool.install(move || {
                let job = job;
                AssertSend((job.0)())
            });
            out.0
        }
    }
}
