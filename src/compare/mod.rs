//! Reading LAMMPS-format logs and dumps, and comparing two runs (`dmp compare`), upgrading
//! pre-2020 USER-SPH decks (`dmp upgrade`), and running a deck on the reference LAMMPS
//! (`dmp run --engine lammps`).

/// `dmp compare ...` (args after the subcommand name). Returns the process exit code.
pub fn compare_main(args: &[String]) -> i32 {
    let _ = args;
    eprintln!("dmp compare: not built yet");
    2
}

/// `dmp upgrade deck.in [-o out.in]`.
pub fn upgrade_main(args: &[String]) -> i32 {
    let _ = args;
    eprintln!("dmp upgrade: not built yet");
    2
}

/// `dmp run --engine lammps [--np N] [--launcher '...'] deck.in [-var ...]` (all args after `run`).
pub fn run_lammps_main(args: &[String]) -> i32 {
    let _ = args;
    eprintln!("dmp run --engine lammps: not built yet");
    2
}
