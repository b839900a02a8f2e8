//! Stopping long calls: a process-wide cancel request that the stride loop
//! polls at every integrator step. The Python bindings set it when a signal
//! handler raises (Ctrl-C), wait for the engine to stop, and clear it; every
//! running stride then ends with [`crate::CoreError::Cancelled`].

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Ask every running stride to stop.
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Withdraw the request (after the cancelled work has stopped).
pub fn clear() {
    REQUESTED.store(false, Ordering::Relaxed);
}

/// Whether a stop was asked for.
#[inline(always)]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
