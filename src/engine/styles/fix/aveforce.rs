//! `fix ID group aveforce fx fy fz [region R]`: every group atom gets the group-average
//! force plus the given value in each non-NULL component (constants or equal-style
//! variables). Vector f_ID[1..3] = total group force before averaging.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::Fix;
use super::common::{base_methods, xyz_force_methods, XyzFix};
use crate::api::CmdResult;
use crate::engine::Sim;

/// `fix aveforce`: `common::XyzFix`.
pub type FixAveForce = XyzFix<true>;

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    super::common::create_xyz::<true>(sim, id, group, args)
}

impl Fix for FixAveForce {
    base_methods!();
    xyz_force_methods!();
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.x.init(sim, "aveforce", false)
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let (ev, sel) = self.x.eval(sim, self.b.groupbit)?;
        let a = &mut sim.atoms;
        let mut sum = [0.0; 3];
        let mut n = 0usize;
        for i in 0..a.nlocal {
            if sel[i] {
                for d in 0..3 {
                    sum[d] += a.f[i][d];
                }
                n += 1;
            }
        }
        self.foriginal = sum;
        if n == 0 {
            return Ok(());
        }
        let mut fave = [None; 3];
        for d in 0..3 {
            fave[d] = ev[d].get(0).map(|v| sum[d] / n as f64 + v);
        }
        for i in 0..a.nlocal {
            if sel[i] {
                for d in 0..3 {
                    if let Some(v) = fave[d] {
                        a.f[i][d] = v;
                    }
                }
            }
        }
        Ok(())
    }
}
