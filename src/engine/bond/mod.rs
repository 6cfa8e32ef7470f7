//! Bond styles and bond topology commands (placeholder; owned by the bonds work).
pub mod api;

use super::{CmdEntry, Sim};
use crate::api::CmdResult;
use api::BondStyle;

pub struct BondEntry {
    pub name: &'static str,
    pub doc: &'static str,
    pub create: fn() -> Box<dyn BondStyle>,
}

pub fn registry() -> &'static [BondEntry] {
    &[]
}

pub static COMMANDS: &[CmdEntry] = &[];

/// Build the bond list (local/ghost index pairs, closest image) after a neighbor build.
pub fn build_list(sim: &mut Sim) -> CmdResult {
    sim.neighbor.bondlist.clear();
    Ok(())
}

/// Bond forces and energy (adds to f, sim.eng_bond and sim.virial).
pub fn compute(_sim: &mut Sim) -> CmdResult {
    Ok(())
}

/// Rebuild 1-2, 1-3, 1-4 special lists from the bond topology (after read_data, create_bonds,
/// delete_bonds, bond breaking, special_bonds).
pub fn rebuild_special(_sim: &mut Sim) -> CmdResult {
    Ok(())
}
