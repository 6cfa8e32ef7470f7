//! Regions (placeholder; owned by the geometry work).
use super::atoms::V3;
use super::CmdEntry;

#[derive(Debug, Clone)]
pub struct Region {
    pub id: String,
}

/// Whether point x is inside region `r` (sub-regions of union/intersect looked up in `all`).
pub fn inside(_all: &[Region], _r: &Region, _x: V3) -> bool {
    false
}

pub static STYLES: &[(&str, &str)] = &[];
pub static COMMANDS: &[CmdEntry] = &[];
