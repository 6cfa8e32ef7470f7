//! Compute styles: registry and the `compute`, `uncompute`, `compute_modify` commands.

pub mod api;
pub mod group_fn;

use super::{CmdEntry, Sim};
use crate::api::CmdResult;
use api::Compute;

pub struct ComputeEntry {
    pub name: &'static str,
    pub doc: &'static str,
    pub create: fn(&mut Sim, &str, &str, &[String]) -> CmdResult<Box<dyn Compute>>,
}

pub fn registry() -> &'static [ComputeEntry] {
    &[]
}

pub static COMMANDS: &[CmdEntry] = &[];
