//! `fix ID group enforce2d`: v_z = f_z = 0 for group atoms, in post_force and once at setup.
//! Acts where it stands in the fix order (spec §8: defined before addforce, f_z survives).
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{base, base_methods, force_hooks, no_args};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::PAR_ATOMS;
use crate::engine::Sim;
use rayon::prelude::*;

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
        let (a, bit) = (&mut sim.atoms, self.b.groupbit);
        let n = a.nlocal;
        let body = |mask: &[u32], v: &mut [V3], f: &mut [V3]| {
            for i in 0..v.len() {
                if mask[i] & bit != 0 {
                    v[i][2] = 0.0;
                    f[i][2] = 0.0;
                }
            }
        };
        let (mask, v, f) = (&a.mask[..n], &mut a.v[..n], &mut a.f[..n]);
        if sim.nthreads > 1 && n >= PAR_ATOMS {
            // per atom, no reduction: any split gives the same bits
            const C: usize = 4096;
            (mask.par_chunks(C), v.par_chunks_mut(C), f.par_chunks_mut(C))
                .into_par_iter()
                .for_each(|(m, v, f)| body(m, v, f));
        } else {
            body(mask, v, f);
        }
        Ok(())
    }
}
