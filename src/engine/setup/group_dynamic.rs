//! Dynamic groups (`group ID dynamic parent [region R] [var v] [every N]`): LAMMPS keeps them
//! as an internal fix (FixGroup, id `GROUP_<name>`) that recomputes membership at run setup and
//! in post_integrate every N steps.

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::styles::fix::api::{hook, Fix};
use crate::engine::Sim;
use crate::input::variables::VarStyle;

pub struct FixGroupDynamic {
    pub id: String,
    /// Name and bit of the dynamic group itself.
    pub name: String,
    pub gbit: u32,
    /// The parent group (the fix's own group).
    pub parentbit: u32,
    pub region: Option<String>,
    pub var: Option<String>,
    pub every: u64,
}

impl FixGroupDynamic {
    /// Recompute membership: parent ∩ region ∩ (var ≠ 0).
    pub fn set_group(&self, sim: &mut Sim) -> CmdResult {
        let n = sim.atoms.nlocal;
        let reg = match &self.region {
            Some(r) => Some(sim.find_region(r).ok_or_else(|| {
                CmdError::at(
                    format!("Region {r} for dynamic group {} does not exist", self.name),
                    r,
                )
            })?),
            None => None,
        };
        let vals = match &self.var {
            Some(v) => {
                if sim.var_style(v) != Some(VarStyle::Atom) {
                    return Err(CmdError::at(
                        format!(
                            "Variable '{v}' for dynamic group {} is invalid style",
                            self.name
                        ),
                        v,
                    ));
                }
                Some(sim.eval_atom_group(v, self.parentbit)?)
            }
            None => None,
        };
        // LAMMPS FixGroup::set_group: the variable first, then the region's prematch
        if let Some(k) = reg {
            sim.region_prematch(k)?;
        }
        for i in 0..n {
            let mut inside = sim.atoms.mask[i] & self.parentbit != 0;
            if inside {
                if let Some(k) = reg {
                    inside = crate::engine::system::region::inside(
                        &sim.regions,
                        &sim.regions[k],
                        sim.atoms.x[i],
                    );
                }
            }
            if inside {
                if let Some(v) = &vals {
                    inside = v[i] != 0.0;
                }
            }
            if inside {
                sim.atoms.mask[i] |= self.gbit;
            } else {
                sim.atoms.mask[i] &= !self.gbit;
            }
        }
        crate::engine::system::comm::forward_type_mask(&mut sim.atoms);
        Ok(())
    }
}

impl Fix for FixGroupDynamic {
    fn evaluates_variables(&self) -> bool {
        true
    }
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "GROUP"
    }
    fn groupbit(&self) -> u32 {
        self.parentbit
    }
    fn hooks(&self) -> u32 {
        hook::SETUP | hook::POST_INTEGRATE | hook::POST_NEIGHBOR
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        if let Some(r) = &self.region {
            if sim.find_region(r).is_none() {
                return Err(CmdError::at(
                    format!("Region {r} for dynamic group {} does not exist", self.name),
                    r,
                ));
            }
        }
        if let Some(v) = &self.var {
            if sim.var_style(v).is_none() {
                return Err(CmdError::at(
                    format!(
                        "Variable '{v}' for dynamic group {} does not exist",
                        self.name
                    ),
                    v,
                ));
            }
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        self.set_group(sim)
    }
    /// Observed in LAMMPS 22 Jul 2025: on a reneighboring step the membership is what the
    /// wrapped (post-pbc) positions give, so evaluate again after the rebuild.
    fn post_neighbor(&mut self, sim: &mut Sim) -> CmdResult {
        if sim.ntimestep.is_multiple_of(self.every) {
            self.set_group(sim)?;
        }
        Ok(())
    }
    fn post_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        if sim.ntimestep.is_multiple_of(self.every) {
            self.set_group(sim)?;
        }
        Ok(())
    }
}
