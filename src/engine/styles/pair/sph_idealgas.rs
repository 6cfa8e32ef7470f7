//! `pair_style sph/idealgas` — ideal-gas pressure P = (γ−1) ρ u with γ = 1.4 and Monaghan
//! artificial viscosity; `pair_coeff I J alpha h` (spec §5.8).
//!
//! LAMMPS 22 Jul 2025 leaves viscosity[i][j] unset for i > j (init_one mirrors only the
//! cutoff), so a pair visited with itype > jtype has no artificial viscosity. dmp matches that
//! by default; `pair_modify`-free option `dmp_symmetric` (after the style name) mirrors it.

use super::accum::{at, pair_loop};
use super::api::{PairEnv, PairStyle, PairTally};
use super::gather;
use super::real::f64x4;
use super::sph_coeffs::{sph_table_methods, PairTable, SphPair};
use super::sph_taitwater::{monaghan_pair, monaghan_quad};
use super::sym::OptLoop;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList, NEIGHMASK};

#[derive(Default)]
pub struct SphIdealGas {
    pub t: PairTable,
    pub symmetric: bool,
    p: Vec<f64>,
    c: Vec<f64>,
    /// `-sf opt`: the gather loop (when the viscosity table is symmetric; see `compute`)
    pub opt: bool,
    optl: OptLoop,
}

impl PairStyle for SphIdealGas {
    sph_table_methods!(coeff "sph/idealgas", 2);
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
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/idealgas", self.symmetric)
    }
    fn scratch_bytes(&self) -> usize {
        (self.p.capacity() + self.c.capacity()) * 8 + self.optl.bytes()
    }
    /// LAMMPS's viscosity[i][j] is set for i <= j only (spec §5.8): who owns a pair matters
    fn owner_sensitive(&self) -> bool {
        !self.symmetric
    }
    gather::opt_methods!();
    super::virial_atom::hook!(idealgas monaghan_pair::<false, f64>); // stress/atom hook (pair/virial_atom.rs)
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = &lists.half;
        let dim3 = env.dimension == 3;
        let n = atoms.nall();
        self.p.clear();
        self.c.clear();
        for i in 0..n {
            let m = atoms.mass[atoms.typ[i]];
            self.p.push(0.4 * atoms.esph[i] / m / atoms.rho[i]);
            self.c.push((0.4 * atoms.esph[i] / m).sqrt());
        }
        if self.opt {
            // the half list owns each pair as LAMMPS's does: one-sided viscosities
            // (viscosity[i][j] != viscosity[j][i]) come out as in the exact loop
            return gather::gather_dispatch!(self, atoms, list, env, lists);
        }
        self.exact(atoms, list, env.nthreads, dim3);
        PairTally::default()
    }
}

impl SphIdealGas {
    /// The exact loop over the half list, LAMMPS's order.
    fn exact(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize, dim3: bool) {
        let (p, c, t) = (&self.p, &self.c, &self.t);
        pair_loop(atoms, list, nthreads, |i, jw, r, acc| {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = SphPair::new(i, j, r, t, dim3) else {
                return;
            };
            let (dv, _) = q.vel(i, j, r);
            let (fpair, dvdr) = monaghan_pair::<false, _>(
                q.del,
                dv,
                (q.rsq, q.wfd, q.h, q.coef),
                (at(r.rho, i), at(r.rho, j)),
                (at(p, i), at(p, j)),
                (at(c, i), at(c, j)),
                (q.imass, q.jmass),
            );
            acc.central(j, &q.del, fpair);
            acc.continuity(j, q.imass, q.jmass, dvdr, q.wfd, -0.5 * fpair * dvdr);
        });
    }
    /// The opt loop: every pair once, four neighbours of a row at a time.
    fn gather<const D3: bool, const V: bool>(&mut self, call: gather::OptCall) -> PairTally {
        let c = &self.c;
        let p = &self.p;
        self.optl.run::<D3, V, true, _>(
            call,
            &self.t,
            gather::PerAtom(|_: &Atoms, k: usize| p[k]),
            |r, q| monaghan_quad(r, q, (f64x4::splat(c[r.i]), gather::of4(c, &q.j))),
        )
    }
}
