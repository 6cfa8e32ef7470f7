//! Keeping rayon's other workers awake through a run's timesteps.
//!
//! A step is a chain of short parallel regions (the pair loops, the packs, the integrators,
//! the ghost copies) with serial code between them. Between two regions rayon's idle workers
//! go to sleep after a few dozen yields, and a push wakes them through the OS; on a virtual
//! machine whose idle vCPU halts, that wake-up took longer than a whole pair loop of a
//! 10,000-atom deck (measured: the second worker ran 4 % of the heat-conduction chunks, and
//! the 2-thread pair time equalled the 1-thread one). OpenMP runtimes and MPI progress loops
//! spin for the same reason.
//!
//! `keep_awake()`, called once per step, makes sure every other worker is running a
//! spinner: a job that takes pending rayon work (`rayon::yield_now`, which runs a unit of
//! work from the pool's queues, stolen parallel splits included) and otherwise yields the
//! core to the OS (another process that wants it gets it). A spinner that has found no work
//! for `IDLE_LIMIT` returns, and its worker sleeps as usual: between runs, during output or
//! setup, nothing spins. Results are unaffected: which thread runs a unit of work never
//! changes the bits (the loops' sums are fixed by chunk, not by thread).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How long a spinner waits without work before its worker goes back to sleep.
const IDLE_LIMIT: Duration = Duration::from_millis(5);

/// Workers running a spinner now.
static SPINNING: AtomicUsize = AtomicUsize::new(0);

/// Start spinners on the workers that have none (one per worker beyond the calling thread).
pub fn keep_awake() {
    let n = rayon::current_num_threads();
    if n <= 1 || rayon::current_thread_index() != Some(0) {
        return;
    }
    let want = n - 1;
    let mut have = SPINNING.load(Ordering::Acquire);
    while have < want {
        match SPINNING.compare_exchange(have, have + 1, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => {
                rayon::spawn(spin);
                have += 1;
            }
            Err(now) => have = now,
        }
    }
}

/// One spinner: take pending work until none has come for `IDLE_LIMIT`. On the calling
/// worker (index 0: the main thread, which pushed it) it returns at once, so that the
/// serial code is never held up by it.
fn spin() {
    thread_local! {
        static IN_SPIN: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }
    // on the main thread, or taken up by a spinner's own `yield_now`: nothing to do
    if rayon::current_thread_index() == Some(0) || IN_SPIN.with(|s| s.replace(true)) {
        SPINNING.fetch_sub(1, Ordering::AcqRel);
        return;
    }
    let mut last = Instant::now();
    loop {
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => last = Instant::now(),
            _ => {
                if last.elapsed() > IDLE_LIMIT {
                    break;
                }
                std::thread::yield_now();
            }
        }
    }
    IN_SPIN.with(|s| s.set(false));
    SPINNING.fetch_sub(1, Ordering::AcqRel);
}
