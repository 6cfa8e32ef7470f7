//! `pair_style soft` (placeholder; owned by the bonds work).
use super::api::{PairEnv, PairStyle, PairTally};
use crate::api::CmdResult;
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::Lists;

#[derive(Default)]
pub struct Soft {}

impl PairStyle for Soft {
    fn name(&self) -> &str {
        "soft"
    }
    fn settings(&mut self, _args: &[String], _ntypes: usize) -> CmdResult {
        Err("pair_style soft is not built yet".into())
    }
    fn coeff(&mut self, _: usize, _: usize, _: usize, _: usize, _: &[String]) -> CmdResult {
        Ok(())
    }
    fn init_one(&mut self, _i: usize, _j: usize) -> CmdResult<f64> {
        Ok(0.0)
    }
    fn is_set(&self, _i: usize, _j: usize) -> bool {
        false
    }
    fn compute(&mut self, _atoms: &mut Atoms, _lists: &Lists, _env: &PairEnv) -> PairTally {
        PairTally::default()
    }
}
