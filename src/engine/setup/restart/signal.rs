//! SIGTERM/SIGINT during a run with `restart N` set: the handler only records the signal in a
//! static atomic (all a handler may safely do); the run loop polls it once per step and writes
//! the checkpoint. The guard restores the default action when the run ends, so outside runs a
//! signal stops dmp as usual.

use std::sync::atomic::{AtomicI32, Ordering};

static CAUGHT: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    CAUGHT.store(sig, Ordering::SeqCst);
}

fn set(sig: libc::c_int, handler: libc::sighandler_t) {
    // SAFETY: installing a handler that only stores to an atomic (async-signal-safe), or
    // restoring SIG_DFL; no other thread changes these dispositions.
    unsafe {
        libc::signal(sig, handler);
    }
}

/// Handlers installed while alive.
pub struct Guard;

impl Guard {
    pub fn install() -> Guard {
        CAUGHT.store(0, Ordering::SeqCst);
        let h = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        set(libc::SIGTERM, h);
        set(libc::SIGINT, h);
        Guard
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        set(libc::SIGTERM, libc::SIG_DFL);
        set(libc::SIGINT, libc::SIG_DFL);
    }
}

/// The signal caught since the guard was installed, by name (cleared by the read).
pub fn caught() -> Option<&'static str> {
    match CAUGHT.swap(0, Ordering::SeqCst) {
        0 => None,
        s if s == libc::SIGTERM => Some("SIGTERM"),
        s if s == libc::SIGINT => Some("SIGINT"),
        _ => Some("a signal"),
    }
}
