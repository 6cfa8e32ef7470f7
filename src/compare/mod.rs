//! Reading LAMMPS-format logs and dumps, and comparing two runs (`dmp compare`), upgrading
//! pre-2020 USER-SPH decks (`dmp upgrade`), and running a deck on the reference LAMMPS
//! (`dmp run --engine lammps`).
//!
//! - [`logread`]: thermo blocks of every run of a log (one/custom, multi, yaml), loop times.
//! - [`dumpread`]: text dumps (atom, custom; gzip; `*` patterns; triclinic boxes).
//! - [`diff`]: column-by-column comparison and the report.
//! - [`windows`]: `--window-steps`/`--window-time`: runs joined, compared window by window.
//! - [`refdir`]: a run folder against a committed reference folder (every file it holds).
//! - [`upgrade`]: the meso → sph renaming table and the deck rewrite.
//! - [`cli`]: `dmp compare`; [`run_lammps`]: `dmp run --engine lammps`.
//! - [`lmp`]: finding the reference binary, its styles (`lmp -h`), the static deck scan.

pub mod cli;
pub mod diff;
pub mod dumpread;
pub mod lmp;
pub mod logread;
pub mod refdir;
pub mod run_lammps;
pub mod sha256;
pub mod upgrade;
pub mod window_report;
pub mod windows;

pub use cli::compare_with;
pub use dumpread::{read_dump, read_dump_pattern, DumpBox, Snapshot};
pub use logread::{parse_log, read_log, Log, LoopTime, ReadError, ThermoRun};

/// `dmp compare ...` (args after the subcommand name). Returns the process exit code.
pub fn compare_main(args: &[String]) -> i32 {
    cli::compare_main(args)
}

/// `dmp upgrade deck.in [-o out.in]`.
pub fn upgrade_main(args: &[String]) -> i32 {
    upgrade::upgrade_main(args)
}

/// `dmp run --engine lammps [--np N] [--launcher '...'] deck.in [-var ...]` (all args after `run`).
pub fn run_lammps_main(args: &[String]) -> i32 {
    run_lammps::run_lammps_main(args)
}
