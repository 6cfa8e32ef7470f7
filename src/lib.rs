//! dmp: runs LAMMPS input decks for Discrete Multiphysics (SPH fluids + Lattice Spring Model
//! solids) on a native particle engine, and checks itself against the real LAMMPS.
//!
//! Layers, data flowing one way: `input` (the LAMMPS input language: tokenizer, substitution,
//! variables, formulas, flow control) → `engine` (atoms, box, neighbor lists, styles, the
//! Verlet loop, thermo and dumps) → outputs that `compare` reads back beside LAMMPS's own.
//! `api` is the boundary between the input layer and the engine.

pub mod analyze;
pub mod api;
pub mod cli;
pub mod compare;
pub mod embed;
pub mod engine;
pub mod format;
pub mod input;
pub mod output;
