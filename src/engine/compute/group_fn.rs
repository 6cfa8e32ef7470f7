//! Group functions of formulas: count(g), mass(g), xcm(g,dim), ... (placeholder).
use crate::api::CmdResult;
use crate::engine::Sim;

pub fn group_function(_sim: &mut Sim, _func: &str, _args: &[String]) -> Option<CmdResult<f64>> {
    None
}
