//! `pair_style sph/taitwater/morris` — Tait EOS pressure with Morris (1997) laminar viscosity.
//! `pair_coeff I J rho0 c0 mu h`, mu the dynamic viscosity (spec §5.5). Velocities are `vest`.

use super::accum::{at, pair_loop};
use super::api::{PairEnv, PairStyle, PairTally};
use super::sph_coeffs::{args_exact, PairTable, SphPair, TaitTypes};
use crate::api::CmdResult;
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::{Lists, NeighList, NEIGHMASK};

#[derive(Default)]
pub struct SphTaitwaterMorris {
    pub t: PairTable,
    pub tait: TaitTypes,
    pub p: Vec<f64>,
}

impl PairStyle for SphTaitwaterMorris {
    fn name(&self) -> &str {
        "sph/taitwater/morris"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if !args.is_empty() {
            return Err("Illegal number of arguments for pair_style sph/taitwater/morris".into());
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
        let v = args_exact("sph/taitwater/morris", args, 4)?;
        self.tait.assign(ilo, ihi, v[0], v[1]);
        self.t.assign(ilo, ihi, jlo, jhi, v[2], v[3])
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/taitwater/morris", true)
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

impl SphTaitwaterMorris {
    fn forces<const D3: bool>(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize) {
        let (p, t) = (&self.p, &self.t);
        pair_loop(atoms, list, nthreads, |i, jw, r, acc| {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = SphPair::new(i, j, r, t, D3) else {
                return;
            };
            let (vel, dvdr) = q.vel(i, j, r);
            let mut fvisc = 2.0 * q.coef / (at(r.rho, i) * at(r.rho, j));
            fvisc *= q.imass * q.jmass * q.wfd;
            let fpair = -q.imass * q.jmass * (at(p, i) + at(p, j)) * q.wfd;
            let de = -0.5
                * (fpair * dvdr + fvisc * (vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]));
            let d = &q.del;
            let fv = [
                d[0] * fpair + vel[0] * fvisc,
                d[1] * fpair + vel[1] * fvisc,
                d[2] * fpair + vel[2] * fvisc,
            ];
            acc.force(j, &fv);
            acc.continuity(j, q.imass, q.jmass, dvdr, q.wfd, de);
        });
    }
}
