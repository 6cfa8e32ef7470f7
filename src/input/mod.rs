//! The LAMMPS input language (owned by the input layer).
pub mod variables;
