//! Thermo output (placeholder; owned by the output work).
use super::{CmdEntry, Sim};
use crate::api::CmdResult;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LostPolicy {
    Error,
    Warn,
    Ignore,
}

#[derive(Debug, Clone, Default)]
pub struct Thermo {
    pub every: u64,
    /// `thermo_modify norm` (the unit style's default until set).
    pub norm: bool,
}

/// Value of a thermo keyword for formulas; None if `name` is not a keyword.
pub fn keyword_value(_sim: &mut Sim, _name: &str) -> Option<CmdResult<f64>> {
    None
}

/// Run setup: print the header and the first line.
pub fn setup(_sim: &mut Sim) -> CmdResult {
    Ok(())
}

/// After step `sim.ntimestep`: print a line if due (every N, and the last step of the run).
pub fn step(_sim: &mut Sim) -> CmdResult {
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[];
