//! `-sf opt` under `pair_style hybrid/overlay`: `sph/heatconduction` fused into the walk of
//! a Tait style (`sph/taitwater`, `sph/taitwater/morris`) on the type pairs both styles
//! cover. A DMP deck overlays the two on the same fluid pairs (the study deck: momentum and
//! drug diffusion between fluid particles), so two walks visit the same neighbours, each
//! with its own indices, gathers, cutoff test and square root. Fused, the Tait walk adds the
//! heat term of each of its pairs as well (the same `heat_pair` formula), and heat's own walk
//! keeps only the type pairs that are not fused.
//!
//! A type pair is fused when both styles are set for it and heat's cutoff is not larger
//! than the Tait style's (the Tait walk's quads are tested against its own cutoff, so a
//! heat pair outside it would be skipped). The sums come in another order than the two
//! separate walks' (each pair's Tait and heat terms together), so the bits differ from the
//! unfused opt run by rounding, as any opt change of order does; the bits do not depend on
//! the thread count (the Tait walk's own guarantee).

use super::gather::{of4, Quad, RowI};
use super::kernel::lucy_wfd_opt;
use super::real::f64x4;
use super::sph_coeffs::PairTable;
use super::sph_heatconduction::heat_pair;

/// Heat's parameters for one type pair of the fused walk.
#[derive(Clone, Copy, Debug, Default)]
pub struct HeatLane {
    /// heat's cutoff squared, −1 when the pair is not fused (no lane is inside)
    pub cutsq: f64,
    pub cut: f64,
    pub ih: f64,
    /// the diffusivity D
    pub coef: f64,
    /// 2 mᵢ mⱼ / (mᵢ + mⱼ)
    pub mfac: f64,
    /// heat's cutoff is the Tait style's (the same bits): its kernel gradient is the walk's
    pub same_cut: bool,
}

/// The fused heat terms a Tait walk adds, by type pair (flat, stride n + 1).
#[derive(Clone, Debug, Default)]
pub struct FusedHeat {
    pub n: usize,
    pub lanes: Vec<HeatLane>,
    /// each atom's esph (owned and ghosts) as of this compute: what the heat terms read
    pub esph: Vec<f64>,
}

impl FusedHeat {
    /// The fused type pairs of `heat` into a walk of `tait` (`fused(i, j)` says which);
    /// `refresh` fills in the masses' factors and esph before each walk.
    pub fn plan(heat: &PairTable, tait: &PairTable, fused: impl Fn(usize, usize) -> bool) -> Self {
        let n = heat.n;
        let mut lanes = vec![
            HeatLane {
                cutsq: -1.0,
                ..HeatLane::default()
            };
            (n + 1) * (n + 1)
        ];
        for i in 1..=n {
            for j in 1..=n {
                if !fused(i, j) {
                    continue;
                }
                lanes[i * (n + 1) + j] = HeatLane {
                    cutsq: heat.cutsq[i][j],
                    cut: heat.cut[i][j],
                    ih: heat.ih[i][j],
                    coef: heat.coef[i][j],
                    mfac: 0.0,
                    same_cut: heat.cut[i][j].to_bits() == tait.cut[i][j].to_bits(),
                };
            }
        }
        FusedHeat {
            n,
            lanes,
            esph: Vec::new(),
        }
    }

    /// Before a walk: the mass factors from the per-type masses (1-based, as LAMMPS forms
    /// them per pair: the same numbers) and each atom's esph.
    pub fn refresh(&mut self, atoms: &crate::engine::system::atoms::Atoms) {
        let n = self.n;
        let mass = &atoms.mass;
        assert_eq!(mass.len(), n + 1, "per-type masses and pair table disagree");
        for i in 1..=n {
            for j in 1..=n {
                let (mi, mj) = (mass[i], mass[j]);
                self.lanes[i * (n + 1) + j].mfac = 2.0 * mi * mj / (mi + mj);
            }
        }
        self.esph.clear();
        self.esph.extend_from_slice(&atoms.esph[..atoms.nall()]);
    }

    pub fn bytes(&self) -> usize {
        self.lanes.capacity() * std::mem::size_of::<HeatLane>() + self.esph.capacity() * 8
    }

    /// Whether heat's pair (i, j) may be fused into the Tait walk: both set, heat's cutoff
    /// within the Tait style's.
    pub fn fusable(heat: &PairTable, tait: &PairTable, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        heat.set[a][b] && tait.set[a][b] && heat.cut[a][b] <= tait.cut[a][b] && heat.cut[a][b] > 0.0
    }

    /// The heat change of i for four pairs of the Tait walk (zero in lanes that are not
    /// fused, outside heat's cutoff, or padding); j's is its negative.
    #[inline(always)]
    pub fn quad(&self, r: &RowI, q: &Quad, d3: bool) -> f64x4 {
        let s = f64x4::splat;
        let row = &self.lanes[r.it * (self.n + 1)..(r.it + 1) * (self.n + 1)];
        let jt = q.jt;
        // i's and the four j's esph, read only where a lane is fused
        let e = || (s(self.esph[r.i]), of4(&self.esph, &q.j));
        if jt[0] == jt[1] && jt[1] == jt[2] && jt[2] == jt[3] {
            let p = row[jt[0]];
            if p.cutsq < 0.0 {
                return s(0.0);
            }
            if p.same_cut {
                // the walk's gradient: zero outside the (common) cutoff and in padding
                return heat_pair(s(p.mfac), (r.rho, q.rho), s(p.coef), e(), q.wfd);
            }
        }
        let l = |m: usize| row[jt[m]];
        let (l0, l1, l2, l3) = (l(0), l(1), l(2), l(3));
        let v = |f: fn(&HeatLane) -> f64| f64x4::from([f(&l0), f(&l1), f(&l2), f(&l3)]);
        let (cutsq, cut, ih) = (v(|p| p.cutsq), v(|p| p.cut), v(|p| p.ih));
        let inside = q.rsq.simd_lt(cutsq) & q.live.simd_gt(s(0.5));
        let wfd = inside.select(lucy_wfd_opt(cut, ih, q.rsq, d3), s(0.0));
        heat_pair(v(|p| p.mfac), (r.rho, q.rho), v(|p| p.coef), e(), wfd)
    }
}
