//! `pair_style sph/taitwater` — Tait EOS pressure with Monaghan artificial viscosity.
//! `pair_coeff I J rho0 c0 alpha h` (spec §5.3–5.4). Velocities are `vest`.

use super::accum::{at, pair_loop_rows};
use super::api::PairTally;
use super::fuse_heat::FusedHeat;
use super::gather;
use super::real::{f64x4, Real};
use super::sph_coeffs::{shared_by_types, PairTable, SphRow, TaitTypes};
use super::sym::{OptLoop, SymOut};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{NeighList, NEIGHMASK};

/// The state of the two Tait-EOS styles: `MORRIS` false, `sph/taitwater` (Monaghan
/// viscosity); true, `sph/taitwater/morris` (Morris viscosity, its own file).
#[derive(Default)]
pub struct Tait<const MORRIS: bool> {
    pub t: PairTable,
    pub tait: TaitTypes,
    /// P/ρ² per atom (owned and ghosts), refreshed each compute
    pub p: Vec<f64>,
    /// `-sf opt`: the gather loop
    pub opt: bool,
    pub(super) optl: OptLoop,
    /// `-sf opt` under hybrid/overlay: the heat terms this walk adds (`fuse_heat.rs`)
    pub(super) fused: Option<FusedHeat>,
}

pub type SphTaitwater = Tait<false>;

/// One pair of the Monaghan-viscosity SPH styles (LAMMPS PairSPHTaitwater::compute and
/// PairSPHIdealGas::compute, their operations in their order): d = x_i − x_j,
/// dv = vest_i − vest_j, p = the per-atom pressure term, c = sound speeds, h = the pair's
/// cutoff, alpha its viscosity. Returns fpair (the force on i is d·fpair) and dv·d; i's density
/// change is m_j (dv·d) wfd and both atoms' energy change is −½ fpair (dv·d).
///
/// `OPT`: the opt loops' form, the viscous term with one division instead of two (the same
/// quantity, −α(cᵢ+cⱼ)·h(dv·d) / ((r² + 0.01h²)(ρᵢ+ρⱼ)), rounded differently).
#[inline(always)]
pub fn monaghan_pair<const OPT: bool, T: Real>(
    d: [T; 3],
    dv: [T; 3],
    (rsq, wfd, h, alpha): (T, T, T, T),
    (rhoi, rhoj): (T, T),
    (pi, pj): (T, T),
    (ci, cj): (T, T),
    (imass, jmass): (T, T),
) -> (T, T) {
    let dvdr = d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2];
    let fvisc = dvdr.if_neg(
        || {
            if OPT {
                -alpha * (ci + cj) * (h * dvdr) / ((rsq + T::splat(0.01) * h * h) * (rhoi + rhoj))
            } else {
                let mu = h * dvdr / (rsq + T::splat(0.01) * h * h);
                -alpha * (ci + cj) * mu / (rhoi + rhoj)
            }
        },
        T::splat(0.0),
    );
    let fpair = -imass * jmass * (pi + pj + fvisc) * wfd;
    (fpair, dvdr)
}

/// The `PairStyle` of a Tait style (`$ty`: `Tait<MORRIS>`, named `$name`): the two differ in
/// their loops (`forces`, `gather`) only. P/ρ² per atom first, then the opt or exact loop.
macro_rules! tait_style {
    ($ty:ty, $name:literal, $visc:expr) => {
        impl $crate::engine::styles::pair::api::PairStyle for $ty {
            $crate::engine::styles::pair::sph_coeffs::sph_table_methods!(tait $name);
            fn scratch_bytes(&self) -> usize {
                self.p.capacity() * 8
                    + self.optl.bytes()
                    + self.fused.as_ref().map_or(0, |h| h.bytes())
            }
            $crate::engine::styles::pair::gather::opt_methods!();
            fn as_any(&self) -> Option<&dyn std::any::Any> {
                Some(self)
            }
            fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
                Some(self)
            }
            // stress/atom hook (pair/virial_atom.rs): the viscous part's pair function, if tallied
            $crate::engine::styles::pair::virial_atom::hook!(tait $visc);
            fn compute(
                &mut self,
                atoms: &mut $crate::engine::system::atoms::Atoms,
                lists: &$crate::engine::system::neighbor::Lists,
                env: &$crate::engine::styles::pair::api::PairEnv,
            ) -> PairTally {
                let list = lists.get(self.full_list());
                // the opt loop computes P/ρ² as it packs (no per-atom copy kept)
                if self.opt {
                    self.p = Vec::new();
                    if let Some(h) = self.fused.as_mut() {
                        h.refresh(atoms);
                    }
                } else {
                    self.tait.fill_p_over_rho2(atoms, &mut self.p, env.nthreads);
                }
                $crate::engine::styles::pair::gather::run_loops!(
                    self,
                    atoms,
                    list,
                    env,
                    lists,
                    forces
                )
            }
        }
    };
}
pub(super) use tait_style;

tait_style!(
    SphTaitwater,
    "sph/taitwater",
    Some(monaghan_pair::<false, f64>)
);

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
                let dv = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
                let jmass = at(r.mass, q.jt);
                let (fpair, dvdr) = monaghan_pair::<false, _>(
                    d,
                    dv,
                    (q.rsq, wfd, h, q.pp.coef),
                    (rhoi, at(r.rho, j)),
                    (pi, at(p, j)),
                    (ci, at(&tait.soundspeed, q.jt)),
                    (imass, jmass),
                );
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

/// One quad of Monaghan-viscosity pairs (sph/taitwater and sph/idealgas, which differ only
/// in where the sound speeds come from): what they add to i and to j.
#[inline(always)]
pub fn monaghan_quad(r: &gather::RowI, q: &gather::Quad, c: (f64x4, f64x4)) -> SymOut {
    monaghan_quad_p(r, q, (r.term, q.term), c)
}

/// `monaghan_quad` with the pressure terms (P/ρ² of i and of j, by lane) given (sph/lj adds
/// its long-range correction to them).
#[inline(always)]
pub fn monaghan_quad_p(
    r: &gather::RowI,
    q: &gather::Quad,
    (pi, pj): (f64x4, f64x4),
    (ci, cj): (f64x4, f64x4),
) -> SymOut {
    let dv = [r.v[0] - q.v[0], r.v[1] - q.v[1], r.v[2] - q.v[2]];
    let (fpair, dvdr) = monaghan_pair::<true, _>(
        q.d,
        dv,
        (q.rsq, q.wfd, q.cut, q.coef),
        (r.rho, q.rho),
        (pi, pj),
        (ci, cj),
        (r.mass, q.mass),
    );
    let de = f64x4::splat(-0.5) * fpair * dvdr;
    SymOut {
        f: [q.d[0] * fpair, q.d[1] * fpair, q.d[2] * fpair],
        drho_i: q.mass * dvdr * q.wfd,
        drho_j: r.mass * dvdr * q.wfd,
        desph_i: de,
        desph_j: de,
    }
}

impl SphTaitwater {
    /// The opt loop: every pair once, four neighbours of a row at a time.
    fn gather<const D3: bool, const V: bool>(&mut self, call: gather::OptCall) -> PairTally {
        let (c, tait) = (&self.tait.soundspeed, &self.tait);
        let p = TaitTerm(tait);
        let (optl, t) = (&mut self.optl, &self.t);
        // one sound speed for every type (one type, or equal c0): splats, no lookups by type
        if let Some(cu) = shared_by_types(c, |x| x.to_bits()) {
            let cu = f64x4::splat(cu);
            return with_heat::<D3, V, _>(optl, call, t, p, self.fused.as_ref(), |r, q| {
                monaghan_quad(r, q, (cu, cu))
            });
        }
        with_heat::<D3, V, _>(optl, call, t, p, self.fused.as_ref(), |r, q| {
            monaghan_quad(r, q, (f64x4::splat(c[r.it]), gather::of4(c, &q.jt)))
        })
    }
}

/// The Tait styles' pack term P/ρ² (`TaitTypes::p_over_rho2`), four atoms as lanes of the
/// same operations (IEEE division and products lane by lane: the same bits).
pub(super) struct TaitTerm<'a>(pub &'a TaitTypes);

impl gather::PackTerm for TaitTerm<'_> {
    #[inline(always)]
    fn one(&self, a: &Atoms, k: usize) -> f64 {
        self.0.p_over_rho2(a.typ[k], a.rho[k])
    }
    #[inline(always)]
    fn four(&self, a: &Atoms, k: usize) -> [f64; 4] {
        self.0.p_over_rho2_4(&a.typ[k..k + 4], &a.rho[k..k + 4])
    }
}

/// Run a Tait style's opt walk with `kernel`, and with the fused heat terms added when
/// `heat` is given (`fuse_heat.rs`): i's esph change dh, j's −dh. A fused walk leaves no
/// still-still pair out (heat conducts between still atoms).
pub(super) fn with_heat<const D3: bool, const V: bool, K>(
    optl: &mut OptLoop,
    call: gather::OptCall,
    t: &PairTable,
    term: impl gather::PackTerm,
    heat: Option<&FusedHeat>,
    kernel: K,
) -> PairTally
where
    K: Fn(&gather::RowI, &gather::Quad) -> SymOut + Sync,
{
    let Some(h) = heat else {
        return optl.run::<D3, V, true, _>(call, t, term, kernel);
    };
    let call = gather::OptCall {
        still: None,
        moving: None,
        ..call
    };
    // inlined into the row walk, as a plain kernel is (a call per quad would spill the quad)
    #[inline(always)]
    fn fused<K: Fn(&gather::RowI, &gather::Quad) -> SymOut, const D3: bool>(
        kernel: &K,
        h: &FusedHeat,
        r: &gather::RowI,
        q: &gather::Quad,
    ) -> SymOut {
        let mut o = kernel(r, q);
        let dh = h.quad(r, q, D3);
        o.desph_i += dh;
        o.desph_j -= dh;
        o
    }
    optl.run::<D3, V, true, _>(
        call,
        t,
        term,
        #[inline(always)]
        |r, q| fused::<K, D3>(&kernel, h, r, q),
    )
}
