//! Lattices (placeholder; owned by the geometry work).
use super::CmdEntry;

#[derive(Debug, Clone)]
pub struct Lattice {}

pub static COMMANDS: &[CmdEntry] = &[];
