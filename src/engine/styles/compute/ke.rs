//! `compute ID group ke`: total kinetic energy ½·Σ m v²·mvv2e of the group (global scalar,
//! extensive, so thermo divides it by N with `thermo_modify norm yes`).
use super::api::Compute;
use super::{mass, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct Ke {
    pub base: Base,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    if !args.is_empty() {
        return Err(CmdError::new(
            "Illegal compute ke command: no arguments expected",
        ));
    }
    Ok(Box::new(Ke {
        base: Base::new(sim, id, "ke", group)?,
    }))
}

/// ½ Σ m v² over owned atoms of `bit` (mvv2e applied).
pub fn kinetic(sim: &Sim, bit: u32) -> f64 {
    let a = &sim.atoms;
    let mut s = 0.0;
    for i in 0..a.nlocal {
        if a.mask[i] & bit != 0 {
            let v = a.v[i];
            s += mass(sim, i) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
    }
    0.5 * sim.units.mvv2e * s
}

impl Compute for Ke {
    fn id(&self) -> &str {
        &self.base.id
    }
    fn style(&self) -> &str {
        &self.base.style
    }
    fn groupbit(&self) -> u32 {
        self.base.groupbit
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn extensive(&self) -> bool {
        true
    }
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        Ok(kinetic(sim, self.base.groupbit))
    }
}
