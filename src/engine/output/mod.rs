//! What a run writes while it runs: thermo lines in the log (`thermo`, `thermo_style`,
//! `thermo_modify`) and dump files (`dump`, `dump_modify`, `write_dump`).

pub mod dump;
pub mod progress;
pub mod run_summary;
pub mod thermo;
