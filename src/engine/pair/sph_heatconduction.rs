//! `pair_style sph/heatconduction` — diffusion of esph (heat, or a concentration in DMP).
//! `pair_coeff I J D h` (spec §5.7). No forces; Σ esph is conserved.

use super::accum::{at, pair_loop};
use super::api::{PairEnv, PairStyle, PairTally};
use super::sph_coeffs::{args_exact, PairTable, SphPair};
use crate::api::CmdResult;
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::{Lists, NEIGHMASK};

#[derive(Default)]
pub struct SphHeatConduction {
    pub t: PairTable,
}

impl PairStyle for SphHeatConduction {
    fn name(&self) -> &str {
        "sph/heatconduction"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if !args.is_empty() {
            return Err("Illegal number of arguments for pair_style sph/heatconduction".into());
        }
        self.t = PairTable::new(ntypes);
        Ok(())
    }
    fn coeff(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        args: &[String],
    ) -> CmdResult {
        let v = args_exact("sph/heatconduction", args, 2)?;
        self.t.assign(ilo, ihi, jlo, jhi, v[0], v[1])
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/heatconduction", true)
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        self.t.is_set(i, j)
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = if self.full_list() {
            lists.full.as_ref().unwrap_or(&lists.half)
        } else {
            &lists.half
        };
        let dim3 = env.dimension == 3;
        let t = &self.t;
        pair_loop(atoms, list, env.nthreads, |i, jw, r, acc| {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = SphPair::new(i, j, r, t, dim3) else {
                return;
            };
            let mut de = 2.0 * q.imass * q.jmass / (q.imass + q.jmass);
            de *= (at(r.rho, i) + at(r.rho, j)) / (at(r.rho, i) * at(r.rho, j));
            de *= q.coef * (at(r.esph, i) - at(r.esph, j)) * q.wfd;
            acc.ai.desph += de;
            acc.desph[j] -= de;
        });
        PairTally::default()
    }
}
