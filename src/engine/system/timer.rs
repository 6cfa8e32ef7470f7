//! Per-stage wall-clock timers, the sections LAMMPS prints after a run.

use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Pair = 0,
    Bond = 1,
    Neigh = 2,
    Comm = 3,
    Output = 4,
    Modify = 5,
}

pub const STAGE_NAMES: [&str; 6] = ["Pair", "Bond", "Neigh", "Comm", "Output", "Modify"];

#[derive(Debug, Clone, Default)]
pub struct Timer {
    pub t: [f64; 6],
    start: Option<Instant>,
}

impl Timer {
    pub fn reset(&mut self) {
        self.t = [0.0; 6];
    }
    /// Start timing a stage; `stamp` adds the elapsed time to it.
    pub fn start(&mut self) {
        self.start = Some(Instant::now());
    }
    pub fn stamp(&mut self, s: Stage) {
        let now = Instant::now();
        if let Some(t0) = self.start {
            self.t[s as usize] += (now - t0).as_secs_f64();
        }
        self.start = Some(now);
    }
}
