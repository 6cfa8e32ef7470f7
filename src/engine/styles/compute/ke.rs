//! `compute ID group ke`: total kinetic energy ½·Σ m v²·mvv2e of the group (global scalar,
//! extensive, so thermo divides it by N with `thermo_modify norm yes`).
use super::api::Compute;
use super::mass;
use crate::api::CmdResult;
use crate::engine::Sim;

super::plain_compute!(Ke, "ke");

/// Σ m v² over owned atoms of `bit`, in atom order (no mvv2e).
pub fn sum_mv2(sim: &Sim, bit: u32) -> f64 {
    let a = &sim.atoms;
    let mut s = 0.0;
    for i in 0..a.nlocal {
        if a.mask[i] & bit != 0 {
            let v = a.v[i];
            s += mass(sim, i) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
    }
    s
}

/// ½ Σ m v² over owned atoms of `bit` (mvv2e applied).
pub fn kinetic(sim: &Sim, bit: u32) -> f64 {
    0.5 * sim.units.mvv2e * sum_mv2(sim, bit)
}

impl Compute for Ke {
    super::base_methods!(base, extensive scalar);
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        Ok(kinetic(sim, self.base.groupbit))
    }
}
