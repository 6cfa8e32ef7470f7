//! `compute ID group pe/atom [pair] [bond] [angle] [dihedral] [improper] [kspace] [fix]`:
//! per-atom potential energy (LAMMPS ComputePEAtom). With no keywords everything is included.
//!
//! The energies are evaluated when the compute is read, from the current positions and the
//! lists of the last neighbor build; at output time (thermo, dumps, end-of-step fixes) these
//! are the positions the step's forces were computed from, so the values are the ones LAMMPS
//! tallies during the force computation. Pair styles add half of each pair's energy to each
//! atom (soft, hybrid; the SPH styles and zero tally none), bond styles half of each bond's;
//! ghost entries are then added into their owners (reverse communication, newton on) and atoms
//! outside the group get 0. dmp has no angle, dihedral, improper or kspace styles, and none of
//! its fixes has per-atom energy (fix spring/self, gravity, addforce tally only a global one,
//! as in LAMMPS), so those keywords add nothing.
use super::api::Compute;
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::pair::api::PairEnv;
use crate::engine::Sim;

pub struct PeAtom {
    pub base: Base,
    pub pair: bool,
    pub bond: bool,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let base = Base::new(sim, id, "pe/atom", group)?;
    let (mut pair, mut bond) = (args.is_empty(), args.is_empty());
    for a in args {
        match a.as_str() {
            "pair" => pair = true,
            "bond" => bond = true,
            "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
            _ => {
                return Err(CmdError::at(
                    format!("Illegal compute pe/atom command: unknown keyword {a}"),
                    a,
                )
                .hint("keywords: pair bond angle dihedral improper kspace fix"))
            }
        }
    }
    Ok(Box::new(PeAtom { base, pair, bond }))
}

/// Per-atom energies of owned atoms (group filter not applied): pair and/or bond parts.
pub fn energies(sim: &mut Sim, pair: bool, bond: bool, who: &str) -> CmdResult<Vec<f64>> {
    let nlocal = sim.atoms.nlocal;
    let nall = sim.atoms.nall();
    let step = sim.ntimestep;
    let stale = || {
        CmdError::new(format!(
            "Per-atom energy was not tallied on needed timestep (compute {who} at step {step})"
        ))
        .hint("per-atom energies exist only after a run (`run 0` will do) and until atoms are added, deleted or the box changes")
    };
    if sim.first_run && !sim.in_run {
        return Err(stale());
    }
    let mut eatom = vec![0.0; nall];
    if pair && sim.pair.is_some() {
        let l = &sim.neighbor.lists;
        let current = l.build_id > 0
            && (l.half.nall == nall || l.full.as_ref().is_some_and(|f| f.nall == nall))
            && (l.half.inum() == nlocal || l.half.inum() == 0);
        if !current {
            return Err(stale());
        }
        let env = PairEnv {
            dimension: sim.domain.dimension,
            special_lj: sim.special_lj,
            ntimestep: sim.ntimestep,
            nthreads: sim.nthreads,
            virial: false,
            still: None,
            moving: None,
            cleared: false,
        };
        if let Some(mut p) = sim.pair.take() {
            p.energy_atom(&sim.atoms, &sim.neighbor.lists, &env, &mut eatom);
            sim.pair = Some(p);
        }
    }
    if bond && sim.bond.is_some() {
        if sim
            .neighbor
            .bondlist
            .iter()
            .any(|&(i, j, _)| i >= nall || j >= nall)
        {
            return Err(stale());
        }
        crate::engine::styles::bond::energy_atom(sim, &mut eatom);
    }
    // reverse communication: ghost energies into their owners
    let a = &sim.atoms;
    // (LAMMPS's order: last ghost first, each into the atom it was copied from)
    for (g, &s) in a.ghost_parent.iter().enumerate().rev() {
        eatom[s] += eatom[nlocal + g];
    }
    eatom.truncate(nlocal);
    Ok(eatom)
}

impl Compute for PeAtom {
    super::base_methods!(base);
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn peratom(&mut self, sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        let mut e = energies(sim, self.pair, self.bond, &self.base.id)?;
        for (i, v) in e.iter_mut().enumerate() {
            if sim.atoms.mask[i] & self.base.groupbit == 0 {
                *v = 0.0;
            }
        }
        Ok(e)
    }
}
