//! `compute ID all pe [pair] [bond] [angle] [dihedral] [improper] [kspace] [fix]`: global
//! potential energy (extensive). With no keywords everything is included.
use super::api::Compute;
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct Pe {
    pub base: Base,
    pub pair: bool,
    pub bond: bool,
    pub fix: bool,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let base = Base::new(sim, id, "pe", group)?;
    if base.groupbit != 1 {
        return Err(CmdError::at("Compute pe must use group all", group));
    }
    let (mut pair, mut bond, mut fix) = (args.is_empty(), args.is_empty(), args.is_empty());
    for a in args {
        match a.as_str() {
            "pair" => pair = true,
            "bond" => bond = true,
            "fix" => fix = true,
            "angle" | "dihedral" | "improper" | "kspace" => {}
            _ => {
                return Err(CmdError::at(
                    format!("Illegal compute pe command: unknown keyword {a}"),
                    a,
                ))
            }
        }
    }
    Ok(Box::new(Pe {
        base,
        pair,
        bond,
        fix,
    }))
}

/// Energy of fixes contributing with `fix_modify energy yes`.
pub fn fix_energy(sim: &mut Sim) -> f64 {
    let mut e = 0.0;
    for k in 0..sim.fixes.len() {
        if let Some(v) = sim.with_fix(k, |f, s| f.energy(s)) {
            e += v;
        }
    }
    e
}

impl Compute for Pe {
    super::base_methods!(base, extensive scalar);
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        let mut e = 0.0;
        if self.pair {
            e += sim.eng_vdwl;
        }
        if self.bond {
            e += sim.eng_bond;
        }
        if self.fix {
            e += fix_energy(sim);
        }
        Ok(e)
    }
}
