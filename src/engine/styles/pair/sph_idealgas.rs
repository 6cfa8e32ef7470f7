//! `pair_style sph/idealgas` — ideal-gas pressure P = (γ−1) ρ u with γ = 1.4 and Monaghan
//! artificial viscosity; `pair_coeff I J alpha h` (spec §5.8).
//!
//! LAMMPS 22 Jul 2025 leaves viscosity[i][j] unset for i > j (init_one mirrors only the
//! cutoff), so a pair visited with itype > jtype has no artificial viscosity. dmp matches that
//! by default; `pair_modify`-free option `dmp_symmetric` (after the style name) mirrors it.

use super::accum::{at, pair_loop};
use super::api::{PairEnv, PairStyle, PairTally};
use super::sph_coeffs::{args_exact, PairTable, SphPair};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NEIGHMASK};

#[derive(Default)]
pub struct SphIdealGas {
    pub t: PairTable,
    pub symmetric: bool,
    p: Vec<f64>,
    c: Vec<f64>,
}

impl PairStyle for SphIdealGas {
    fn name(&self) -> &str {
        "sph/idealgas"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        self.symmetric = false;
        for a in args {
            if a == "dmp_symmetric" {
                self.symmetric = true;
            } else {
                return Err(CmdError::at(
                    "Illegal number of arguments for pair_style sph/idealgas",
                    a.as_str(),
                )
                .hint("sph/idealgas takes no arguments (dmp adds the option 'dmp_symmetric')"));
            }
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
        let v = args_exact("sph/idealgas", args, 2)?;
        self.t.assign(ilo, ihi, jlo, jhi, v[0], v[1])
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/idealgas", self.symmetric)
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        self.t.is_set(i, j)
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = lists.get(self.full_list());
        let dim3 = env.dimension == 3;
        let n = atoms.nall();
        self.p.clear();
        self.c.clear();
        for i in 0..n {
            let m = atoms.mass[atoms.typ[i]];
            self.p.push(0.4 * atoms.esph[i] / m / atoms.rho[i]);
            self.c.push((0.4 * atoms.esph[i] / m).sqrt());
        }
        let (p, c, t) = (&self.p, &self.c, &self.t);
        pair_loop(atoms, list, env.nthreads, |i, jw, r, acc| {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = SphPair::new(i, j, r, t, dim3) else {
                return;
            };
            let (_, dvdr) = q.vel(i, j, r);
            let fvisc = if dvdr < 0.0 {
                let mu = q.h * dvdr / (q.rsq + 0.01 * q.h * q.h);
                -q.coef * (at(c, i) + at(c, j)) * mu / (at(r.rho, i) + at(r.rho, j))
            } else {
                0.0
            };
            let fpair = -q.imass * q.jmass * (at(p, i) + at(p, j) + fvisc) * q.wfd;
            acc.central(j, &q.del, fpair);
            acc.continuity(j, q.imass, q.jmass, dvdr, q.wfd, -0.5 * fpair * dvdr);
        });
        PairTally::default()
    }
}
