//! Stopping a run between steps from outside it: a host (the Python module's Ctrl-C check)
//! sets a per-thread flag or registers a poll, and the run loop asks after each step. An
//! error from `poll_interrupt` ends the run there through its normal error path, so every
//! output of the steps done is written and the session stays usable.

use crate::api::{CmdError, CmdResult};
use std::cell::Cell;
use std::sync::OnceLock;

/// The message of the error a run stopped by an interrupt raises.
pub const INTERRUPTED: &str = "run interrupted (keyboard interrupt between steps)";

thread_local! {
    /// Set to stop the current run on this thread after its step (per thread, so that
    /// sessions on other threads, and tests, do not see it).
    static INTERRUPT: Cell<bool> = const { Cell::new(false) };
}
/// The host's own check for a pending interrupt (Python: `PyErr_CheckSignals`), polled
/// with the flag. Registered once by the host.
static POLL: OnceLock<fn() -> bool> = OnceLock::new();

/// Ask the run on this thread to stop after its current step.
pub fn interrupt() {
    INTERRUPT.with(|f| f.set(true));
}

/// Register the host's interrupt check (the first registration wins).
pub fn set_interrupt_poll(f: fn() -> bool) {
    let _ = POLL.set(f);
}

/// Called by the run loop after each step: an error ends the run there, with every output of
/// the steps done written (the run's own error path), and the session stays usable.
pub fn poll_interrupt() -> CmdResult {
    if POLL.get().is_some_and(|f| f()) || INTERRUPT.with(|f| f.replace(false)) {
        return Err(CmdError::new(INTERRUPTED));
    }
    Ok(())
}
