//! `pair_style sph/taitwater` — Tait EOS pressure with Monaghan artificial viscosity.
//! `pair_coeff I J rho0 c0 alpha h` (spec §5.3–5.4). Velocities are `vest`.

use super::accum::{at, pair_loop};
use super::api::{PairEnv, PairStyle, PairTally};
use super::sph_coeffs::{args_exact, PairTable, SphPair, TaitTypes};
use crate::api::CmdResult;
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::{Lists, NeighList, NEIGHMASK};

#[derive(Default)]
pub struct SphTaitwater {
    pub t: PairTable,
    pub tait: TaitTypes,
    pub p: Vec<f64>,
}

impl PairStyle for SphTaitwater {
    fn name(&self) -> &str {
        "sph/taitwater"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if !args.is_empty() {
            return Err("Illegal number of arguments for pair_style sph/taitwater".into());
        }
        self.t = PairTable::new(ntypes);
        self.tait = TaitTypes::new(ntypes);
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
        let v = args_exact("sph/taitwater", args, 4)?;
        self.tait.assign(ilo, ihi, v[0], v[1]);
        self.t.assign(ilo, ihi, jlo, jhi, v[2], v[3])
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/taitwater", true)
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
        self.tait.fill_p_over_rho2(atoms, &mut self.p, env.nthreads);
        // the dimension as a constant: the kernel is compiled once for 2-D and once for 3-D
        if env.dimension == 3 {
            self.forces::<true>(atoms, list, env.nthreads);
        } else {
            self.forces::<false>(atoms, list, env.nthreads);
        }
        PairTally::default()
    }
}

impl SphTaitwater {
    fn forces<const D3: bool>(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize) {
        let tait = &self.tait;
        let (p, t) = (&self.p, &self.t);
        pair_loop(atoms, list, nthreads, |i, jw, r, acc| {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = SphPair::new(i, j, r, t, D3) else {
                return;
            };
            let (_, dvdr) = q.vel(i, j, r);
            let fvisc = if dvdr < 0.0 {
                let mu = q.h * dvdr / (q.rsq + 0.01 * q.h * q.h);
                -q.coef * (tait.soundspeed[q.it] + tait.soundspeed[q.jt]) * mu
                    / (at(r.rho, i) + at(r.rho, j))
            } else {
                0.0
            };
            let fpair = -q.imass * q.jmass * (at(p, i) + at(p, j) + fvisc) * q.wfd;
            acc.central(j, &q.del, fpair);
            acc.continuity(j, q.imass, q.jmass, dvdr, q.wfd, -0.5 * fpair * dvdr);
        });
    }
}
