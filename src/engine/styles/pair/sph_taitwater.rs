//! `pair_style sph/taitwater` — Tait EOS pressure with Monaghan artificial viscosity.
//! `pair_coeff I J rho0 c0 alpha h` (spec §5.3–5.4). Velocities are `vest`.

use super::accum::{at, pair_loop_rows};
use super::api::{PairEnv, PairStyle, PairTally};
use super::sph_coeffs::{args_exact, no_args, PairTable, SphRow, TaitTypes};
use crate::api::CmdResult;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList, NEIGHMASK};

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
        no_args("sph/taitwater", args)?;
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

impl SphTaitwater {
    /// One row (i and its neighbors) at a time, as sph/taitwater/morris: i's values read
    /// once, i's sums in registers, LAMMPS's operations in LAMMPS's order (same bits).
    fn forces<const D3: bool>(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize) {
        let (p, t, tait) = (&self.p, &self.t, &self.tait);
        t.check_types(atoms);
        assert_eq!(
            tait.soundspeed.len(),
            t.n + 1,
            "per-type sound speeds and pair table disagree"
        );
        pair_loop_rows(atoms, list, nthreads, |i, js, r, acc| {
            let row = SphRow::new(i, r, t);
            let vi = at(r.vest, i);
            let (rhoi, pi) = (at(r.rho, i), at(p, i));
            let (imass, ci) = (at(r.mass, row.it), at(&tait.soundspeed, row.it));
            let mut ai = acc.ai;
            for &jw in js {
                let j = (jw & NEIGHMASK) as usize;
                let Some(q) = row.pair::<D3>(j, r) else {
                    continue;
                };
                let (d, wfd, h) = (q.d, q.wfd, q.pp.cut);
                let vj = at(r.vest, j);
                let (v0, v1, v2) = (vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]);
                let dvdr = d[0] * v0 + d[1] * v1 + d[2] * v2;
                let jmass = at(r.mass, q.jt);
                let fvisc = if dvdr < 0.0 {
                    let mu = h * dvdr / (q.rsq + 0.01 * h * h);
                    -q.pp.coef * (ci + at(&tait.soundspeed, q.jt)) * mu / (rhoi + at(r.rho, j))
                } else {
                    0.0
                };
                let fpair = -imass * jmass * (pi + at(p, j) + fvisc) * wfd;
                let f = [d[0] * fpair, d[1] * fpair, d[2] * fpair];
                for k in 0..3 {
                    ai.f[k] += f[k];
                }
                let de = -0.5 * fpair * dvdr;
                ai.drho += jmass * dvdr * wfd;
                ai.desph += de;
                acc.pair_j(j, &f, imass * dvdr * wfd, de);
            }
            acc.ai = ai;
        });
    }
}
