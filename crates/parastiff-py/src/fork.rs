//! Batches in a process forked from one that had run a batch.
//!
//! rayon starts its global pool once per process. `fork()` copies the pool's bookkeeping into
//! the child but not its threads, so the child's first parallel batch queued work for workers
//! that do not exist and waited forever, deaf to Ctrl-C (`multiprocessing` with `fork`, the
//! default on Linux before Python 3.14). The bindings remember the process that imported
//! them; in any other one (a forked child) every batch runs in a pool of its own, started
//! for it and stopped after it. The rows' results do not depend on the pool (each row is
//! computed alone), so they are the same bits.
//!
//! In such a child the batch runs on the pool's threads, where Python sees no signal: Ctrl-C
//! is raised when the batch ends, not within its ~50 ms groups.

use std::sync::OnceLock;

/// The id of the process that imported the module.
static IMPORTED_IN: OnceLock<u32> = OnceLock::new();

/// Records this process as the one that imported the module (at import).
pub fn remember_process() {
    let _ = IMPORTED_IN.set(std::process::id());
}

/// Whether this process is not the one that imported the module: a forked child.
fn forked() -> bool {
    IMPORTED_IN
        .get()
        .is_some_and(|&pid| pid != std::process::id())
}

/// `f()` in rayon's global pool, or in a forked child in a pool started for it (an error if
/// its threads cannot be started).
pub fn in_a_live_pool<R: Send>(
    f: impl FnOnce() -> R + Send,
) -> Result<R, rayon::ThreadPoolBuildError> {
    if !forked() {
        return Ok(f());
    }
    let pool = rayon::ThreadPoolBuilder::new().build()?;
    Ok(pool.install(f))
}
