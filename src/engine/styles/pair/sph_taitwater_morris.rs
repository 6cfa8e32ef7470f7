//! `pair_style sph/taitwater/morris` — Tait EOS pressure with Morris (1997) laminar viscosity.
//! `pair_coeff I J rho0 c0 mu h`, mu the dynamic viscosity (spec §5.5). Velocities are `vest`.

use super::accum::{at, pair_loop_rows};
use super::api::{PairEnv, PairStyle, PairTally};
use super::sph_coeffs::{args_exact, no_args, PairTable, SphRow, TaitTypes};
use crate::api::CmdResult;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList, NEIGHMASK};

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
        no_args("sph/taitwater/morris", args)?;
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
    fn scratch_bytes(&self) -> usize {
        self.p.capacity() * 8
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        self.t.is_set(i, j)
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = lists.get(self.full_list());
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
    /// The pair loop, one row (i and its neighbors) at a time so that everything about i is
    /// read once; each pair does LAMMPS's operations in LAMMPS's order (bit-identical to a
    /// pair-by-pair loop), i's sums stay in registers until its row ends.
    fn forces<const D3: bool>(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize) {
        let (p, t) = (&self.p, &self.t);
        t.check_types(atoms);
        pair_loop_rows(atoms, list, nthreads, |i, js, r, acc| {
            let row = SphRow::new(i, r, t);
            let vi = at(r.vest, i);
            let (rhoi, pi, imass) = (at(r.rho, i), at(p, i), at(r.mass, row.it));
            let mut ai = acc.ai;
            for &jw in js {
                let j = (jw & NEIGHMASK) as usize;
                let Some(q) = row.pair::<D3>(j, r) else {
                    continue;
                };
                let (d, wfd) = (q.d, q.wfd);
                let vj = at(r.vest, j);
                let (v0, v1, v2) = (vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]);
                let dvdr = d[0] * v0 + d[1] * v1 + d[2] * v2;
                let jmass = at(r.mass, q.jt);
                let mut fvisc = 2.0 * q.pp.coef / (rhoi * at(r.rho, j));
                fvisc *= imass * jmass * wfd;
                let fpair = -imass * jmass * (pi + at(p, j)) * wfd;
                let de = -0.5 * (fpair * dvdr + fvisc * (v0 * v0 + v1 * v1 + v2 * v2));
                let f = [
                    d[0] * fpair + v0 * fvisc,
                    d[1] * fpair + v1 * fvisc,
                    d[2] * fpair + v2 * fvisc,
                ];
                for k in 0..3 {
                    ai.f[k] += f[k];
                }
                ai.drho += jmass * dvdr * wfd;
                ai.desph += de;
                acc.pair_j(j, &f, imass * dvdr * wfd, de);
            }
            acc.ai = ai;
        });
    }
}
