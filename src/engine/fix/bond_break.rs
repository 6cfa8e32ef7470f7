//! `fix bond/break` (placeholder; owned by the bonds work).
use super::api::Fix;
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub fn create(_sim: &mut Sim, _id: &str, _group: &str, _args: &[String]) -> CmdResult<Box<dyn Fix>> {
    Err(CmdError::new("fix bond/break is not built yet"))
}
