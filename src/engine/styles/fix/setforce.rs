//! `fix ID group setforce fx fy fz [region R]` (spec §8): each component a constant, an
//! equal- or atom-style `v_name`, or `NULL` (left unchanged). The vector f_ID[1..3] is the
//! total group force before it was overwritten.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::Fix;
use super::common::{base_methods, xyz_force_methods, XyzFix};
use crate::api::CmdResult;
use crate::engine::Sim;

/// `fix setforce`: `common::XyzFix`.
pub type FixSetForce = XyzFix<false>;

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    super::common::create_xyz::<false>(sim, id, group, args)
}

impl Fix for FixSetForce {
    base_methods!();
    xyz_force_methods!();
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.x.init(sim, "setforce", true)
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let (ev, sel) = self.x.eval(sim, self.b.groupbit)?;
        let a = &mut sim.atoms;
        self.foriginal = [0.0; 3];
        for i in 0..a.nlocal {
            if !sel[i] {
                continue;
            }
            for d in 0..3 {
                self.foriginal[d] += a.f[i][d];
                if let Some(v) = ev[d].get(i) {
                    a.f[i][d] = v;
                }
            }
        }
        Ok(())
    }
}
