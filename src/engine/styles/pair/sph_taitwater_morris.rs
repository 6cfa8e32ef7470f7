//! `pair_style sph/taitwater/morris` — Tait EOS pressure with Morris (1997) laminar viscosity.
//! `pair_coeff I J rho0 c0 mu h`, mu the dynamic viscosity (spec §5.5). Velocities are `vest`.

use super::accum::{at, pair_loop_rows};
use super::api::PairTally;
use super::gather;
use super::real::Real;
use super::sph_coeffs::SphRow;
use super::sym::SymOut;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{NeighList, NEIGHMASK};

/// `sph/taitwater/morris`: the Tait styles' state (`sph_taitwater::Tait`).
pub type SphTaitwaterMorris = super::sph_taitwater::Tait<true>;

/// One pair (LAMMPS PairSPHTaitwaterMorris::compute, its operations in its order), with
/// d = x_i − x_j, dv = vest_i − vest_j, p = P/ρ²: the force on i, dv·d, and the energy
/// change de (added to both atoms). i's density change is m_j (dv·d) wfd.
#[inline(always)]
pub fn morris_pair<T: Real>(
    d: [T; 3],
    dv: [T; 3],
    wfd: T,
    coef: T,
    (rhoi, rhoj): (T, T),
    (pi, pj): (T, T),
    (imass, jmass): (T, T),
) -> ([T; 3], T, T) {
    let dvdr = d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2];
    let mut fvisc = T::splat(2.0) * coef / (rhoi * rhoj);
    fvisc = fvisc * (imass * jmass * wfd);
    let fpair = -imass * jmass * (pi + pj) * wfd;
    let de =
        T::splat(-0.5) * (fpair * dvdr + fvisc * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]));
    let f = [
        d[0] * fpair + dv[0] * fvisc,
        d[1] * fpair + dv[1] * fvisc,
        d[2] * fpair + dv[2] * fvisc,
    ];
    (f, dvdr, de)
}

super::sph_taitwater::tait_style!(SphTaitwaterMorris, "sph/taitwater/morris", None);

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
                let dv = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
                let jmass = at(r.mass, q.jt);
                let (f, dvdr, de) = morris_pair(
                    d,
                    dv,
                    wfd,
                    q.pp.coef,
                    (rhoi, at(r.rho, j)),
                    (pi, at(p, j)),
                    (imass, jmass),
                );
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

impl SphTaitwaterMorris {
    /// The opt loop: every pair once, four neighbours of a row at a time.
    fn gather<const D3: bool, const V: bool>(&mut self, call: gather::OptCall) -> PairTally {
        let tait = &self.tait;
        super::sph_taitwater::with_heat::<D3, V, _>(
            &mut self.optl,
            call,
            &self.t,
            super::sph_taitwater::TaitTerm(tait),
            self.fused.as_ref(),
            |r, q| {
                let dv = [r.v[0] - q.v[0], r.v[1] - q.v[1], r.v[2] - q.v[2]];
                let (f, dvdr, de) = morris_pair(
                    q.d,
                    dv,
                    q.wfd,
                    q.coef,
                    (r.rho, q.rho),
                    (r.term, q.term),
                    (r.mass, q.mass),
                );
                SymOut {
                    f,
                    drho_i: q.mass * dvdr * q.wfd,
                    drho_j: r.mass * dvdr * q.wfd,
                    desph_i: de,
                    desph_j: de,
                }
            },
        )
    }
}
