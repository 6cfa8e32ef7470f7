//! Dumps (placeholder; owned by the output work).
use super::{CmdEntry, Sim};
use crate::api::CmdResult;

pub struct Dump {
    pub id: String,
}

impl Dump {
    pub fn flush(&mut self) {}
    /// `reset_timestep`: the next-write step must be recomputed.
    pub fn reset_timestep(&mut self) {}
}

/// Run setup: write dumps due at the current step.
pub fn setup(_sim: &mut Sim) -> CmdResult {
    Ok(())
}

/// After a step: write dumps due at this step.
pub fn step(_sim: &mut Sim) -> CmdResult {
    Ok(())
}

pub static STYLES: &[(&str, &str)] = &[];
pub static COMMANDS: &[CmdEntry] = &[];
