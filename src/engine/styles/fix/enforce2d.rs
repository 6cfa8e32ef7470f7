//! `fix ID group enforce2d`: v_z = f_z = 0 for group atoms, in post_force and once at setup.
//! Acts where it stands in the fix order (spec §8: defined before addforce, f_z survives).
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{base, base_methods, force_hooks, no_args};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct FixEnforce2d {
    b: FixBase,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    no_args("enforce2d", args)?;
    Ok(Box::new(FixEnforce2d {
        b: base(sim, id, group, "enforce2d")?,
    }))
}

impl Fix for FixEnforce2d {
    base_methods!();
    force_hooks!();
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        if sim.domain.dimension == 3 {
            return Err(CmdError::new("Cannot use fix enforce2d with 3d simulation"));
        }
        Ok(())
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit != 0 {
                a.v[i][2] = 0.0;
                a.f[i][2] = 0.0;
            }
        }
        Ok(())
    }
}
