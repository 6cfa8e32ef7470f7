//! `pair_style sph/lj` — SPH with the Lennard-Jones equation of state of Ree (1980) and
//! Monaghan artificial viscosity; `pair_coeff I J alpha h` (spec §5.9). T = esph/cv.
//!
//! LAMMPS adds the long-range correction `lrc` to i's pressure term inside the neighbor loop,
//! so it accumulates over i's neighbors in list order (and is added once to each j). dmp's
//! half list has LAMMPS's pair ownership and order, and keeps that running sum per i. So
//! does the opt loop: it walks each row in list order (an opt run of this style neither
//! partitions the rows nor leaves out a scheduled build, which would reorder them against
//! LAMMPS's) and carries the sum along the row lane by lane (`lj_quad`), the same additions
//! in the same order as the exact loop.

use super::accum::{at, pair_loop};
use super::api::{PairEnv, PairStyle, PairTally};
use super::gather::{self, Quad, RowI};
use super::real::f64x4;
use super::sph_coeffs::{sph_table_methods, PairTable, SphPair};
use super::sph_taitwater::monaghan_quad_p;
use super::sym::{OptLoop, SymOut};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList, NEIGHMASK};

#[derive(Default)]
pub struct SphLj {
    pub t: PairTable,
    /// P/ρ² and sound speed per atom (LJEOS2 of rho, esph, cv)
    p: Vec<f64>,
    c: Vec<f64>,
    /// `-sf opt`: the opt loop
    pub opt: bool,
    optl: OptLoop,
}

/// The long-range correction LAMMPS adds per pair, −11.1701 (h⁻⁹ − 1.5 h⁻³), for a pair of
/// cutoff `h`; generic over the lane type (the same bits per lane).
#[inline(always)]
fn lrc<T: super::real::Real>(h: T) -> T {
    let ih = T::splat(1.0) / h;
    let ihsq = ih * ih;
    let ihcub = ihsq * ih;
    T::splat(-11.1701) * (ihcub * ihcub * ihcub - T::splat(1.5) * ihcub)
}

/// One quad of sph/lj pairs. i's pressure term runs along the row as LAMMPS's does: each
/// lane inside its cutoff adds its correction to the running value (`RowI::run`) before the
/// lane reads it, in list order (lanes outside add +0.0); j's term gets its pair's
/// correction once.
#[inline(always)]
fn lj_quad(r: &RowI, q: &Quad, c: &[f64]) -> SymOut {
    let l = lrc(q.cut);
    let add = (l * q.live).to_array();
    let mut cur = r.run.get();
    let mut fi = [0.0; 4];
    for k in 0..4 {
        cur += add[k];
        fi[k] = cur;
    }
    r.run.set(cur);
    monaghan_quad_p(
        r,
        q,
        (f64x4::from(fi), q.term + l),
        (f64x4::splat(c[r.i]), gather::of4(c, &q.j)),
    )
}

/// Ree's LJ equation of state: pressure and sound speed (0 when c² ≤ 0), as LJEOS2.
pub fn lj_eos(rho: f64, e: f64, cv: f64) -> (f64, f64) {
    let t = e / cv;
    let beta = 1.0 / t;
    let beta_sqrt = beta.sqrt();
    let x = rho * beta_sqrt.sqrt();
    let xsq = x * x;
    let xpow3 = xsq * x;
    let xpow4 = xsq * xsq;
    let diff_a_nkt = 3.629 + 7.264 * x
        - beta * (3.492 - 18.698 * x + 35.505 * xsq - 31.816 * xpow3 + 11.195 * xpow4)
        - beta_sqrt * (5.369 + 13.16 * x + 18.525 * xsq - 17.076 * xpow3 + 9.32 * xpow4)
        + 10.4925 * xsq
        + 11.46 * xpow3
        + 2.176 * xpow4 * xpow4 * x;
    let d2a_dx2 = 7.264 + 20.985 * x + beta * (18.698 - 71.01 * x + 95.448 * xsq - 44.78 * xpow3)
        - beta_sqrt * (13.16 + 37.05 * x - 51.228 * xsq + 37.28 * xpow3)
        + 34.38 * xsq
        + 19.584 * xpow4 * xpow4;
    let p = rho * t * (1.0 + diff_a_nkt * x);
    let csq = t * (1.0 + 2.0 * diff_a_nkt * x + d2a_dx2 * x * x);
    (p, if csq > 0.0 { csq.sqrt() } else { 0.0 })
}

impl PairStyle for SphLj {
    sph_table_methods!(plain "sph/lj");
    fn scratch_bytes(&self) -> usize {
        (self.p.capacity() + self.c.capacity()) * 8 + self.optl.bytes()
    }
    gather::opt_methods!();
    /// which atom of a pair owns it decides whose running term the pair reads
    fn owner_sensitive(&self) -> bool {
        true
    }
    /// the running term depends on where a pair stands in its row
    fn row_order_sensitive(&self) -> bool {
        true
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = &lists.half;
        let dim3 = env.dimension == 3;
        self.p.clear();
        self.c.clear();
        for i in 0..atoms.nall() {
            let (p, c) = lj_eos(atoms.rho[i], atoms.esph[i], atoms.cv[i]);
            self.p.push(p / (atoms.rho[i] * atoms.rho[i]));
            self.c.push(c);
        }
        if self.opt {
            return gather::gather_dispatch!(self, atoms, list, env, lists);
        }
        self.exact(atoms, list, env.nthreads, dim3);
        PairTally::default()
    }
}

impl SphLj {
    /// The opt loop: every pair once, four neighbours of a row at a time, in list order.
    /// Every step walks every pair: a pair of two still atoms still adds its correction to
    /// the running term of the pairs after it.
    fn gather<const D3: bool, const V: bool>(&mut self, call: gather::OptCall) -> PairTally {
        let (p, c) = (&self.p, &self.c);
        let call = gather::OptCall {
            still: None,
            moving: None,
            ..call
        };
        self.optl.run::<D3, V, true, _>(
            call,
            &self.t,
            gather::PerAtom(|_: &Atoms, k: usize| p[k]),
            |r, q| lj_quad(r, q, c),
        )
    }

    /// The exact loop over the half list, LAMMPS's order.
    fn exact(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize, dim3: bool) {
        let (p, c, t) = (&self.p, &self.c, &self.t);
        pair_loop(atoms, list, nthreads, |i, jw, r, acc| {
            let j = (jw & NEIGHMASK) as usize;
            if acc.cur_i != i {
                acc.cur_i = i;
                acc.cur[0] = at(p, i);
            }
            let Some(q) = SphPair::new(i, j, r, t, dim3) else {
                return;
            };
            let lrc = lrc(q.h);
            acc.cur[0] += lrc;
            let fi = acc.cur[0];
            let fj = at(p, j) + lrc;
            let (_, dvdr) = q.vel(i, j, r);
            let fvisc = if dvdr < 0.0 {
                let mu = q.h * dvdr / (q.rsq + 0.01 * q.h * q.h);
                -q.coef * (at(c, i) + at(c, j)) * mu / (at(r.rho, i) + at(r.rho, j))
            } else {
                0.0
            };
            let fpair = -q.imass * q.jmass * (fi + fj + fvisc) * q.wfd;
            acc.central(j, &q.del, fpair);
            acc.continuity(j, q.imass, q.jmass, dvdr, q.wfd, -0.5 * fpair * dvdr);
        });
    }
}
