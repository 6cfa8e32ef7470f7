//! `compute ID group ke/atom`: per-atom kinetic energy ½ m v²·mvv2e (0 outside the group).
use super::api::Compute;
use super::mass;
use crate::api::CmdResult;
use crate::engine::Sim;

super::plain_compute!(KeAtom, "ke/atom");

impl Compute for KeAtom {
    super::base_methods!(base);
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn peratom(&mut self, sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        let a = &sim.atoms;
        Ok((0..a.nlocal)
            .map(|i| {
                if a.mask[i] & self.base.groupbit != 0 {
                    let v = a.v[i];
                    0.5 * sim.units.mvv2e * mass(sim, i) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                } else {
                    0.0
                }
            })
            .collect())
    }
}
