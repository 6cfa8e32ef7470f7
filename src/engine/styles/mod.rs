//! The style families, each a trait (`api.rs`), a registry (`mod.rs`) and one file per LAMMPS
//! style named after it: `pair/`, `bond/`, `fix/`, `compute/`.

pub mod bond;
pub mod compute;
pub mod fix;
pub mod pair;
