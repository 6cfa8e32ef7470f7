//! `pair_style sph/heatconduction` — diffusion of esph (heat, or a concentration in DMP).
//! `pair_coeff I J D h` (spec §5.7). No forces; Σ esph is conserved.

use super::accum::{at, pair_loop_rows};
use super::api::{PairEnv, PairStyle, PairTally};
use super::gather;
use super::real::f64x4;
use super::real::Real;
use super::sph_coeffs::{sph_table_methods, PairTable, SphRow};
use super::sym::{OptLoop, SymOut};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList, NEIGHMASK};

#[derive(Default)]
pub struct SphHeatConduction {
    pub t: PairTable,
    /// 2 mi mj / (mi + mj) by type pair (flat, as `PairTable::pp`), refreshed per compute
    mfac: Vec<f64>,
    /// `-sf opt`: the gather loop
    pub opt: bool,
    optl: OptLoop,
}

/// One pair (LAMMPS PairSPHHeatConduction::compute, its operations in its order): i's esph
/// change; j's is its negative. `mfac` = 2 m_i m_j / (m_i + m_j), `kappa` the diffusivity.
#[inline(always)]
pub fn heat_pair<T: Real>(mfac: T, (rhoi, rhoj): (T, T), kappa: T, (ei, ej): (T, T), wfd: T) -> T {
    let mut de = mfac;
    de = de * ((rhoi + rhoj) / (rhoi * rhoj));
    de * (kappa * (ei - ej) * wfd)
}

impl SphHeatConduction {
    /// One row (i and its neighbors) at a time: i's values are read once and its sum stays in
    /// a register; each pair does LAMMPS's operations in LAMMPS's order (same bits).
    fn rows<const D3: bool>(&self, atoms: &mut Atoms, list: &NeighList, nthreads: usize) {
        let (t, mfac) = (&self.t, &self.mfac);
        let stride = t.n + 1;
        pair_loop_rows(atoms, list, nthreads, |i, js, r, acc| {
            let row = SphRow::new(i, r, t);
            let (rhoi, ei) = (at(r.rho, i), at(r.esph, i));
            let mrow = &mfac[row.it * stride..(row.it + 1) * stride];
            let mut dei = acc.ai.desph;
            for &jw in js {
                let j = (jw & NEIGHMASK) as usize;
                let Some(q) = row.pair::<D3>(j, r) else {
                    continue;
                };
                let de = heat_pair(
                    at(mrow, q.jt),
                    (rhoi, at(r.rho, j)),
                    q.pp.coef,
                    (ei, at(r.esph, j)),
                    q.wfd,
                );
                dei += de;
                acc.sub_desph(j, de);
            }
            acc.ai.desph = dei;
        });
    }
}

impl PairStyle for SphHeatConduction {
    sph_table_methods!(plain "sph/heatconduction");
    fn scratch_bytes(&self) -> usize {
        self.mfac.capacity() * 8 + self.optl.bytes()
    }
    gather::opt_methods!();
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = lists.get(self.full_list());
        // 2 mi mj / (mi + mj) by type pair: the first factor LAMMPS computes per pair, with
        // the same operations, so it is the same number
        let stride = self.t.n + 1;
        assert_eq!(
            atoms.mass.len(),
            stride,
            "per-type masses and pair table disagree"
        );
        self.mfac.clear();
        self.mfac.resize(stride * stride, 0.0);
        for it in 1..stride {
            for jt in 1..stride {
                let (mi, mj) = (atoms.mass[it], atoms.mass[jt]);
                self.mfac[it * stride + jt] = 2.0 * mi * mj / (mi + mj);
            }
        }
        gather::run_loops!(self, atoms, list, env, lists, rows)
    }
}

impl SphHeatConduction {
    /// The opt loop: every pair once, four neighbours of a row at a time (no forces, so no
    /// virial: `V` is unused).
    fn gather<const D3: bool, const V: bool>(&mut self, call: gather::OptCall) -> PairTally {
        let (mfac, stride) = (&self.mfac, self.t.n + 1);
        // one mass factor for every type pair (one type, or equal masses): a splat, not a
        // lookup by j's type per lane
        let m1 = mfac.get(stride + 1).copied().unwrap_or(0.0);
        let same = (1..stride).all(|a| (1..stride).all(|b| mfac[a * stride + b] == m1));
        let z = f64x4::splat(0.0);
        // still-still pairs conduct heat: never left out
        self.optl.run::<D3, V, false, _>(
            gather::OptCall {
                still: None,
                moving: None,
                ..call
            },
            &self.t,
            gather::PerAtom(|a: &Atoms, k: usize| a.esph[k]),
            |r, q| {
                let m = if same {
                    f64x4::splat(m1)
                } else {
                    gather::of4(&mfac[r.it * stride..(r.it + 1) * stride], &q.jt)
                };
                let de = heat_pair(m, (r.rho, q.rho), q.coef, (r.term, q.term), q.wfd);
                SymOut {
                    f: [z; 3],
                    drho_i: z,
                    drho_j: z,
                    desph_i: de,
                    desph_j: -de,
                }
            },
        )
    }
}
