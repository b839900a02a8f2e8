//! The engine's thread pool, one per process.
//!
//! rayon's global pool is built once and its threads are not copied into a
//! child made by `fork()` (Python's `ProcessPoolExecutor` and
//! `multiprocessing` on Linux by default): a child that inherited a built
//! pool would wait forever for workers that do not exist. The engine
//! therefore never uses the global pool: [`install`] runs parallel work in a
//! pool owned by the current process id, and a process that finds a pool
//! built by another process id (its parent) builds its own.

use std::sync::{Arc, Mutex};

use rayon::ThreadPool;

static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// Number of threads available to this process (at least 1).
pub fn available_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Most threads a caller may ask for (`threads=` of a batch): a few per core.
pub fn max_threads() -> usize {
    (4 * available_threads()).max(16)
}

/// This process's pool, built on first use (and again in a forked child).
fn pool() -> Result<Arc<ThreadPool>, String> {
    let pid = std::process::id();
    // a poisoned lock only means a panic elsewhere while it was held; the
    // pool itself is still sound
    let mut slot = POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((owner, p)) = slot.as_ref()
        && *owner == pid
    {
        return Ok(p.clone());
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(available_threads())
            .build()
            .map_err(|e| format!("could not start the engine's threads: {e}"))?,
    );
    // a pool inherited through fork has no threads in this process: never
    // drop it (dropping would signal workers that are not there)
    if let Some(old) = slot.replace((pid, p.clone())) {
        std::mem::forget(old);
    }
    Ok(p)
}

/// Run `f` (parallel work) in this process's pool; directly when already on
/// a pool's worker thread (a caller's own pool, `threads=`).
pub fn install<R: Send>(f: impl FnOnce() -> R + Send) -> Result<R, String> {
    if rayon::current_thread_index().is_some() {
        return Ok(f());
    }
    Ok(pool()?.install(f))
}

/// A pool of exactly `threads` threads (checked against [`max_threads`]).
pub fn sized(threads: usize) -> Result<ThreadPool, crate::CoreError> {
    let most = max_threads();
    if threads == 0 || threads > most {
        return Err(crate::CoreError::invalid(
            "threads",
            format!(
                "must be between 1 and {most} (4 per available core, at least 16), got {threads}"
            ),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| crate::CoreError::Numerical(format!("could not start {threads} threads: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pool_is_reused_within_a_process() {
        let a = pool().unwrap();
        let b = pool().unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(install(|| 1 + 1).unwrap(), 2);
    }

    #[test]
    fn too_many_threads_are_refused() {
        assert!(sized(0).is_err());
        assert!(sized(max_threads() + 1).is_err());
        assert_eq!(sized(2).unwrap().current_num_threads(), 2);
    }
}
