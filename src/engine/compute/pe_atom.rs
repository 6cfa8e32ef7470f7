//! `compute ID group pe/atom [pair] [bond] ...`: per-atom potential energy. The pair styles of
//! this engine do not tally per-atom energies; SPH pair styles have none (LAMMPS prints 0 too).
use super::api::Compute;
use super::Base;
use crate::api::CmdResult;
use crate::engine::Sim;

pub struct PeAtom {
    pub base: Base,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    _args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    Ok(Box::new(PeAtom {
        base: Base::new(sim, id, "pe/atom", group)?,
    }))
}

impl Compute for PeAtom {
    fn id(&self) -> &str {
        &self.base.id
    }
    fn style(&self) -> &str {
        &self.base.style
    }
    fn groupbit(&self) -> u32 {
        self.base.groupbit
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn peratom(&mut self, sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        Ok(vec![0.0; sim.atoms.nlocal])
    }
}
