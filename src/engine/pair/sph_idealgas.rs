//! `pair_style sph/idealgas` — ideal-gas pressure P = (γ−1) ρ u with γ = 1.4 and Monaghan
//! artificial viscosity; `pair_coeff I J alpha h` (spec §5.8).
//!
//! LAMMPS 22 Jul 2025 leaves viscosity[i][j] unset for i > j (init_one mirrors only the
//! cutoff), so a pair visited with itype > jtype has no artificial viscosity. dmp matches that
//! by default; `pair_modify`-free option `dmp_symmetric` (after the style name) mirrors it.

use super::accum::pair_loop;
use super::api::{PairEnv, PairStyle, PairTally};
use super::kernel::lucy_wfd;
use super::sph_coeffs::{args_exact, PairTable};
use crate::api::{CmdError, CmdResult};
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::{Lists, NEIGHMASK};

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
        let list = if self.full_list() {
            lists.full.as_ref().unwrap_or(&lists.half)
        } else {
            &lists.half
        };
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
            let (xi, xj) = (r.x[i], r.x[j]);
            let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
            let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
            let (it, jt) = (r.typ[i], r.typ[j]);
            if rsq >= t.cutsq[it][jt] {
                return;
            }
            let h = t.cut[it][jt];
            let wfd = lucy_wfd(h, rsq, dim3);
            let (imass, jmass) = (r.mass[it], r.mass[jt]);
            let (vi, vj) = (r.vest[i], r.vest[j]);
            let vel = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
            let dvdr = del[0] * vel[0] + del[1] * vel[1] + del[2] * vel[2];
            let fvisc = if dvdr < 0.0 {
                let mu = h * dvdr / (rsq + 0.01 * h * h);
                -t.coef[it][jt] * (c[i] + c[j]) * mu / (r.rho[i] + r.rho[j])
            } else {
                0.0
            };
            let fpair = -imass * jmass * (p[i] + p[j] + fvisc) * wfd;
            let de = -0.5 * fpair * dvdr;
            for d in 0..3 {
                acc.f[i][d] += del[d] * fpair;
                acc.f[j][d] -= del[d] * fpair;
            }
            acc.drho[i] += jmass * dvdr * wfd;
            acc.drho[j] += imass * dvdr * wfd;
            acc.desph[i] += de;
            acc.desph[j] += de;
        });
        PairTally::default()
    }
}
