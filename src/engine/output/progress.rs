//! Progress of long runs, for a person waiting on them: on a terminal an indicatif bar, when
//! stderr is not a terminal (nohup, CI, a redirect) one line every few seconds, in the spirit
//! of DualSPHysics's run log:
//!
//! ```text
//! dmp progress: step 1200 of 5000 (24.0 %), 1.23e6 atom-steps/s, elapsed 0:00:10, ETA 0:00:31
//! ```
//!
//! Both go to stderr, so the screen output (stdout) and the log stay exactly lmp's. The first
//! line comes after one interval, so short runs print nothing. `DMP_PROGRESS=SECONDS` sets the
//! interval (default 10), `DMP_PROGRESS=off` (or 0) turns progress off. Only a command-line run
//! ([`enable`]) reports: the Python module and the library stay silent.
//!
//! [`Meter`] is the reporter; `dmp run` drives one per `run` command through [`step`] (one
//! call per step from the run loop), `dmp study` drives one over the whole job.

use crate::engine::Sim;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::cell::RefCell;
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

static ENABLED: AtomicBool = AtomicBool::new(false);
/// The screen output (stdout) goes to the terminal the bar would be drawn on.
static SCREEN_ON_TTY: AtomicBool = AtomicBool::new(true);

/// Report the progress of this process's runs (the command line calls it; `screen_on_tty`:
/// the screen output is the terminal, so the thermo lines already show progress there and
/// no bar is drawn over them).
pub fn enable(screen_on_tty: bool) {
    ENABLED.store(true, Ordering::Relaxed);
    SCREEN_ON_TTY.store(screen_on_tty, Ordering::Relaxed);
}

/// The interval from `DMP_PROGRESS` (None: off).
pub fn interval() -> Option<Duration> {
    match std::env::var("DMP_PROGRESS") {
        Err(_) => Some(Duration::from_secs(10)),
        Ok(v) => match v.trim() {
            "" => Some(Duration::from_secs(10)),
            "off" | "no" | "none" => None,
            s => s
                .parse::<f64>()
                .ok()
                .filter(|x| *x > 0.0 && x.is_finite())
                .map(Duration::from_secs_f64),
        },
    }
}

/// `H:MM:SS`.
pub fn hms(secs: f64) -> String {
    let s = if secs.is_finite() && secs > 0.0 {
        secs.round() as u64
    } else {
        0
    };
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// How a meter shows itself.
enum Show {
    Bar(ProgressBar),
    Lines,
    Off,
}

/// A progress reporter over `total` units of work (steps).
pub struct Meter {
    show: Show,
    total: u64,
    t0: Instant,
    next: Instant,
    every: Duration,
    /// Added to every line (`run 3`, `spin-up`).
    pub phase: String,
}

impl Meter {
    /// `bar_ok`: a bar may be drawn when stderr is a terminal.
    pub fn new(total: u64, bar_ok: bool) -> Meter {
        let every = interval();
        let t0 = Instant::now();
        let show = match every {
            None => Show::Off,
            Some(_) if bar_ok && std::io::stderr().is_terminal() => {
                let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
                if let Ok(st) = ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} steps, ETA {eta_precise} {msg}",
                ) {
                    bar.set_style(st.progress_chars("=> "));
                }
                Show::Bar(bar)
            }
            Some(_) if std::io::stderr().is_terminal() => Show::Off,
            Some(_) => Show::Lines,
        };
        let every = every.unwrap_or(Duration::MAX);
        Meter {
            show,
            total,
            t0,
            next: t0.checked_add(every).unwrap_or(t0),
            every,
            phase: String::new(),
        }
    }

    /// `done` of `total` units; `step` the step to name, `natoms` the atoms (for atom-steps/s).
    pub fn update(&mut self, done: u64, step: u64, natoms: u64) {
        match &self.show {
            Show::Off => {}
            Show::Bar(b) => {
                b.set_position(done.min(self.total));
                if b.message() != self.phase {
                    b.set_message(self.phase.clone());
                }
            }
            Show::Lines => {
                let now = Instant::now();
                if now < self.next {
                    return;
                }
                self.next = now + self.every;
                let line = self.line(done, step, natoms, (now - self.t0).as_secs_f64());
                let _ = writeln!(std::io::stderr(), "{line}");
            }
        }
    }

    /// The progress line at `done` after `elapsed` seconds.
    pub fn line(&self, done: u64, step: u64, natoms: u64, elapsed: f64) -> String {
        let pct = if self.total > 0 {
            100.0 * done as f64 / self.total as f64
        } else {
            100.0
        };
        let rate = if elapsed > 0.0 {
            natoms as f64 * done as f64 / elapsed
        } else {
            0.0
        };
        let eta = if done > 0 {
            hms(elapsed * (self.total.saturating_sub(done)) as f64 / done as f64)
        } else {
            "?".to_string()
        };
        let phase = if self.phase.is_empty() {
            String::new()
        } else {
            format!(" [{}]", self.phase)
        };
        format!(
            "dmp progress: step {step} ({done}/{} steps, {pct:.1} %){phase}, {rate:.3e} atom-steps/s, elapsed {}, ETA {eta}",
            self.total,
            hms(elapsed)
        )
    }

    /// Remove the bar (lines stay as printed).
    pub fn finish(&mut self) {
        if let Show::Bar(b) = &self.show {
            b.finish_and_clear();
        }
    }
}

/// The meter of the current `run` command: its (first, last) step and the meter.
struct RunMeter {
    first: u64,
    last: u64,
    meter: Meter,
}

thread_local! {
    static CURRENT: RefCell<Option<RunMeter>> = const { RefCell::new(None) };
}

/// The run loop's hook, once per step: starts a meter when a new `run` begins, updates it,
/// and removes it on the run's last step.
pub fn step(sim: &Sim) {
    if !ENABLED.load(Ordering::Relaxed) {
        return;
    }
    CURRENT.with(|c| {
        let mut c = c.borrow_mut();
        let fresh = !matches!(&*c, Some(r) if r.first == sim.firststep && r.last == sim.laststep);
        if fresh {
            let total = sim.laststep.saturating_sub(sim.firststep);
            let bar_ok = !SCREEN_ON_TTY.load(Ordering::Relaxed);
            *c = Some(RunMeter {
                first: sim.firststep,
                last: sim.laststep,
                meter: Meter::new(total, bar_ok),
            });
        }
        if let Some(r) = c.as_mut() {
            let done = sim.ntimestep.saturating_sub(r.first);
            r.meter.update(done, sim.ntimestep, sim.natoms as u64);
            if sim.ntimestep >= r.last {
                r.meter.finish();
                *c = None;
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn line_format() {
        let m = Meter {
            show: Show::Off,
            total: 5000,
            t0: Instant::now(),
            next: Instant::now(),
            every: Duration::from_secs(10),
            phase: String::new(),
        };
        assert_eq!(
            m.line(1000, 1200, 2000, 10.0),
            "dmp progress: step 1200 (1000/5000 steps, 20.0 %), 2.000e5 atom-steps/s, elapsed 0:00:10, ETA 0:00:40"
        );
        assert_eq!(hms(3725.0), "1:02:05");
        assert!(m.line(0, 0, 10, 0.0).ends_with("ETA ?"));
    }
}
