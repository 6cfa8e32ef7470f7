//! `compute ID group count/type atom|bond`: number of atoms (or bonds) of each type (vector);
//! with `bond` also the number of broken bonds (type 0, any group) as a scalar. Bonds turned
//! off (negative type) count as their positive type. Scalar and vector are intensive (lmp 22
//! Jul 2025 prints them unnormalised under `thermo_modify norm yes`).
use super::api::Compute;
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct CountType {
    pub base: Base,
    pub bonds: bool,
    pub n: usize,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let bonds = match args.first().map(|s| s.as_str()) {
        Some("atom") if args.len() == 1 => false,
        Some("bond") if args.len() == 1 => true,
        Some(o @ ("angle" | "dihedral" | "improper")) => {
            return Err(CmdError::at(
                format!("compute count/type {o} is not supported by dmp"),
                o,
            ))
        }
        _ => {
            return Err(CmdError::new(
                "Illegal compute count/type command: expected atom or bond",
            ))
        }
    };
    if bonds && !sim.atoms.style.bonds {
        return Err(CmdError::new(
            "Compute count/type bond command requires atom style with bonds",
        ));
    }
    let n = if bonds {
        sim.atoms.nbondtypes
    } else {
        sim.atoms.ntypes
    };
    Ok(Box::new(CountType {
        base: Base::new(sim, id, "count/type", group)?,
        bonds,
        n,
    }))
}

impl Compute for CountType {
    super::base_methods!(base);
    fn has_scalar(&self) -> bool {
        self.bonds
    }
    /// Broken bonds (type 0) of the owned atoms, whatever their group (LAMMPS
    /// ComputeCountType::compute_scalar).
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        if !self.bonds {
            return Err(CmdError::new(format!(
                "Compute {} does not calculate a scalar",
                self.base.id
            )));
        }
        let a = &sim.atoms;
        let broken = (0..a.nlocal)
            .flat_map(|k| a.bonds.get(k).into_iter().flatten())
            .filter(|b| b.btype == 0)
            .count();
        Ok(broken as f64)
    }
    fn vector_len(&self) -> usize {
        self.n
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        let n = if self.bonds {
            sim.atoms.nbondtypes
        } else {
            sim.atoms.ntypes
        };
        if i == 0 || i > n {
            return Err(CmdError::new(format!(
                "Compute {} vector is accessed out-of-range",
                self.base.id
            )));
        }
        let a = &sim.atoms;
        let bit = self.base.groupbit;
        let mut c = 0usize;
        let ingroup: std::collections::HashSet<i64> = (0..a.nlocal)
            .filter(|&k| a.mask[k] & bit != 0)
            .map(|k| a.tag[k])
            .collect();
        for k in 0..a.nlocal {
            if a.mask[k] & bit == 0 {
                continue;
            }
            if self.bonds {
                for b in a.bonds.get(k).into_iter().flatten() {
                    let both = ingroup.contains(&b.partner);
                    if b.btype.unsigned_abs() as usize == i && both {
                        c += 1;
                    }
                }
            } else if a.typ[k] == i {
                c += 1;
            }
        }
        Ok(c as f64)
    }
}
