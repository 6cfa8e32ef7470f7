//! `compute ID group sph/rho/atom`, `sph/e/atom`, `sph/t/atom` (old names meso/...): per-atom
//! SPH density, internal energy, and temperature esph/cv. Exactly 3 arguments; atoms outside
//! the group get 0; an in-group atom with cv ≤ 0 keeps its previous sph/t value.
use super::api::Compute;
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

#[derive(Clone, Copy, PartialEq)]
enum What {
    Rho,
    E,
    T,
}

pub struct SphAtom {
    pub base: Base,
    what: What,
    last: Vec<f64>,
}

fn make(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
    what: What,
    style: &str,
) -> CmdResult<Box<dyn Compute>> {
    if !args.is_empty() {
        return Err(CmdError::new(format!(
            "Illegal compute {style} command: expected exactly 3 arguments"
        )));
    }
    if !sim.atoms.style.sph {
        return Err(CmdError::new(format!(
            "Compute {style} requires atom style sph"
        )));
    }
    Ok(Box::new(SphAtom {
        base: Base::new(sim, id, style, group)?,
        what,
        last: Vec::new(),
    }))
}

pub fn create_rho(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    make(sim, id, group, args, What::Rho, "sph/rho/atom")
}
pub fn create_e(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    make(sim, id, group, args, What::E, "sph/e/atom")
}
pub fn create_t(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    make(sim, id, group, args, What::T, "sph/t/atom")
}

impl Compute for SphAtom {
    super::base_methods!(base);
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn peratom(&mut self, sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        let a = &sim.atoms;
        let n = a.nlocal;
        self.last.resize(n, 0.0);
        for i in 0..n {
            if a.mask[i] & self.base.groupbit == 0 {
                self.last[i] = 0.0;
                continue;
            }
            match self.what {
                What::Rho => self.last[i] = a.rho[i],
                What::E => self.last[i] = a.esph[i],
                What::T => {
                    if a.cv[i] > 0.0 {
                        self.last[i] = a.esph[i] / a.cv[i];
                    }
                }
            }
        }
        Ok(self.last.clone())
    }
    fn modify_param(&mut self, _args: &[String]) -> CmdResult<bool> {
        Ok(false)
    }
}
