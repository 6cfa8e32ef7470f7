//! The style families, each a trait (`api.rs`), a registry (`mod.rs`) and one file per LAMMPS
//! style named after it: `pair/`, `bond/`, `fix/`, `compute/`.

pub mod bond;
pub mod compute;
pub mod expand;
pub mod fix;
pub mod pair;

/// The warning an old USER-SPH name gets (`what`: `fix meso`), naming the current one.
pub fn legacy_warning(what: &str, new: &str) -> String {
    format!("WARNING: '{what}' is the pre-2020 USER-SPH name of '{new}' (LAMMPS 22 Jul 2025 rejects it; dmp upgrade rewrites the deck)\n")
}
