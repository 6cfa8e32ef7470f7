//! Coefficient tables shared by the SPH pair styles: per-type-pair cutoff, viscosity (or
//! diffusion), set flags; and the Tait per-type rho0 / c0 / B with LAMMPS's quirk that a
//! `pair_coeff I J` sets them for every type in the I range (spec §5.3).

use super::api::TypePairs;
use super::real::{f64x4, lanes};
use crate::api::{CmdError, CmdResult};

#[derive(Debug, Clone, Default)]
pub struct PairTable {
    pub n: usize,
    pub cut: Vec<Vec<f64>>,
    pub cutsq: Vec<Vec<f64>>,
    /// viscosity (taitwater, morris, idealgas, lj) or diffusion coefficient (heatconduction)
    pub coef: Vec<Vec<f64>>,
    pub set: Vec<Vec<bool>>,
    /// 1/h by type pair, set at init: the same division LAMMPS does per pair, done once.
    pub ih: Vec<Vec<f64>>,
    /// The same per-pair values, flat (index it·(n+1)+jt) and together in one cache line:
    /// what the pair loop reads, refreshed by `init_one`.
    pub pp: Vec<PairParam>,
}

/// Per-type-pair values a Lucy-kernel pair loop needs, read with a single lookup.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairParam {
    pub cutsq: f64,
    pub cut: f64,
    pub ih: f64,
    pub coef: f64,
}

impl PairTable {
    pub fn new(n: usize) -> Self {
        PairTable {
            n,
            cut: vec![vec![0.0; n + 1]; n + 1],
            cutsq: vec![vec![0.0; n + 1]; n + 1],
            coef: vec![vec![0.0; n + 1]; n + 1],
            set: vec![vec![false; n + 1]; n + 1],
            ih: vec![vec![0.0; n + 1]; n + 1],
            pp: vec![PairParam::default(); (n + 1) * (n + 1)],
        }
    }
    /// The flat entry of a type pair.
    #[inline(always)]
    pub fn param(&self, it: usize, jt: usize) -> &PairParam {
        &self.pp[it * (self.n + 1) + jt]
    }
    /// The flat entries of every (it, jt), jt = 0..=n.
    #[inline(always)]
    pub fn row(&self, it: usize) -> &[PairParam] {
        &self.pp[it * (self.n + 1)..(it + 1) * (self.n + 1)]
    }
    /// The invariant the row kernels' unchecked per-type reads rely on: one mass per type
    /// 0..=n, as the table has.
    pub fn check_types(&self, atoms: &crate::engine::system::atoms::Atoms) {
        assert_eq!(
            atoms.mass.len(),
            self.n + 1,
            "per-type masses and pair table disagree"
        );
    }
    /// Copy the 2-D tables' (a, b) and (b, a) entries into the flat table.
    fn refresh(&mut self, a: usize, b: usize) {
        for (x, y) in [(a, b), (b, a)] {
            self.pp[x * (self.n + 1) + y] = PairParam {
                cutsq: self.cutsq[x][y],
                cut: self.cut[x][y],
                ih: self.ih[x][y],
                coef: self.coef[x][y],
            };
        }
    }
    /// Every type pair of `ij` in LAMMPS's loop order gets (coef, cut); error if none did.
    pub fn assign(&mut self, ij: TypePairs, coef: f64, cut: f64) -> CmdResult {
        let mut count = 0;
        for (i, j) in ij.iter() {
            self.coef[i][j] = coef;
            self.cut[i][j] = cut;
            self.set[i][j] = true;
            count += 1;
        }
        if count == 0 {
            return Err(CmdError::new("Incorrect args for pair coefficients"));
        }
        Ok(())
    }
    /// `pair_coeff I J ... coef h` of an SPH style: exactly `n` numbers, the last the cutoff h
    /// and the one before it the coefficient (with `n` = 1, sph/rhosum's h alone: coefficient
    /// 0), assigned to `ij`. Returns the numbers.
    pub fn coeff(
        &mut self,
        style: &str,
        ij: TypePairs,
        args: &[String],
        n: usize,
    ) -> CmdResult<Vec<f64>> {
        let v = args_exact(style, args, n)?;
        let coef = if n >= 2 { v[n - 2] } else { 0.0 };
        self.assign(ij, coef, v[n - 1])?;
        Ok(v)
    }
    /// init_one: mirror cut (and coef when `mirror_coef`) to [j][i]; cutsq both ways.
    pub fn init_one(
        &mut self,
        i: usize,
        j: usize,
        style: &str,
        mirror_coef: bool,
    ) -> CmdResult<f64> {
        let (a, b) = (i.min(j), i.max(j));
        if !self.set[a][b] {
            return Err(CmdError::new(format!(
                "All pair {style} coeffs are not set"
            )));
        }
        self.cut[b][a] = self.cut[a][b];
        if mirror_coef {
            self.coef[b][a] = self.coef[a][b];
        }
        let c = self.cut[a][b];
        self.cutsq[a][b] = c * c;
        self.cutsq[b][a] = c * c;
        self.ih[a][b] = 1.0 / c;
        self.ih[b][a] = 1.0 / c;
        self.refresh(a, b);
        Ok(c)
    }
    pub fn is_set(&self, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        a >= 1 && b <= self.n && self.set[a][b]
    }
}

/// Per-type Tait parameters.
#[derive(Debug, Clone, Default)]
pub struct TaitTypes {
    pub rho0: Vec<f64>,
    pub soundspeed: Vec<f64>,
    pub b: Vec<f64>,
}

impl TaitTypes {
    pub fn new(n: usize) -> Self {
        TaitTypes {
            rho0: vec![0.0; n + 1],
            soundspeed: vec![0.0; n + 1],
            b: vec![0.0; n + 1],
        }
    }
    /// The quirk: every i in the I range gets rho0, c0, B (not the J range).
    pub fn assign(&mut self, ij: TypePairs, rho0: f64, c0: f64) {
        for i in ij.is() {
            self.rho0[i] = rho0;
            self.soundspeed[i] = c0;
            self.b[i] = c0 * c0 * rho0 / 7.0;
        }
    }
    /// P/ρ² of every atom, ghosts included (the per-atom half of LAMMPS's per-pair Tait
    /// pressure, done once per atom instead of once per pair; same operations, same bits).
    pub fn fill_p_over_rho2(
        &self,
        atoms: &crate::engine::system::atoms::Atoms,
        p: &mut Vec<f64>,
        nthreads: usize,
    ) {
        use rayon::prelude::*;
        let n = atoms.nall();
        p.clear();
        p.resize(n, 0.0);
        let (typ, rho) = (&atoms.typ[..n], &atoms.rho[..n]);
        let fill = |k: usize, out: &mut [f64], c: usize| {
            let base = k * c;
            let mut quads = out.chunks_exact_mut(4);
            let mut i = base;
            for q in &mut quads {
                q.copy_from_slice(&self.p_over_rho2_4(&typ[i..i + 4], &rho[i..i + 4]));
                i += 4;
            }
            for o in quads.into_remainder() {
                *o = self.p_over_rho2(typ[i], rho[i]);
                i += 1;
            }
        };
        if nthreads <= 1 || n < crate::engine::system::PAR_ATOMS {
            fill(0, p, n.max(1));
        } else {
            let c = n.div_ceil(nthreads);
            p.par_chunks_mut(c)
                .enumerate()
                .for_each(|(k, out)| fill(k, out, c));
        }
    }
    /// `p_over_rho2` of four particles (types `t`, densities `rho`), as lanes of the same
    /// operations (IEEE division and products lane by lane: the same bits).
    #[inline(always)]
    pub fn p_over_rho2_4(&self, t: &[usize], rho: &[f64]) -> [f64; 4] {
        let rho = f64x4::from([rho[0], rho[1], rho[2], rho[3]]);
        let (r0, b) = (&self.rho0, &self.b);
        let (rho0, b) = if t[0] == t[1] && t[1] == t[2] && t[2] == t[3] {
            (f64x4::splat(r0[t[0]]), f64x4::splat(b[t[0]]))
        } else {
            (
                lanes(r0[t[0]], r0[t[1]], r0[t[2]], r0[t[3]]),
                lanes(b[t[0]], b[t[1]], b[t[2]], b[t[3]]),
            )
        };
        let tmp = rho / rho0;
        let f = tmp * tmp * tmp;
        (b * (f * f * tmp - f64x4::splat(1.0)) / (rho * rho)).to_array()
    }
    /// P/ρ² for one particle, computed as LAMMPS does: t = ρ/ρ0; B (t⁷ − 1)/ρ².
    #[inline(always)]
    pub fn p_over_rho2(&self, typ: usize, rho: f64) -> f64 {
        let tmp = rho / self.rho0[typ];
        let mut f = tmp * tmp * tmp;
        f = self.b[typ] * (f * f * tmp - 1.0) / (rho * rho);
        f
    }
}

/// `pair_style NAME` with no settings: any argument is LAMMPS's error.
pub fn no_args(style: &str, args: &[String]) -> CmdResult {
    if args.is_empty() {
        Ok(())
    } else {
        Err(CmdError::new(format!(
            "Illegal number of arguments for pair_style {style}"
        )))
    }
}

/// Parse the numeric arguments of a pair_coeff line, requiring exactly `n` of them.
pub fn args_exact(style: &str, args: &[String], n: usize) -> CmdResult<Vec<f64>> {
    if args.len() != n {
        return Err(CmdError::new(format!(
            "Incorrect args for pair coefficients: pair {style} takes {n} values after I J, got {}",
            args.len()
        )));
    }
    args.iter().map(|a| crate::engine::parse_f64(a)).collect()
}

/// The `PairStyle` methods the SPH styles (a `PairTable` `t`) write alike: `name`, `is_set`,
/// and by how the style reads its lines:
/// - `tait NAME`: `pair_style NAME` (no settings), `pair_coeff I J rho0 c0 coef h` (a
///   `TaitTypes` `tait` beside `t`, LAMMPS's per-type quirk), `init_one` mirroring coef;
/// - `plain NAME`: `pair_style NAME`, `pair_coeff I J coef h`, `init_one` mirroring coef;
/// - `coeff NAME, N`: `pair_coeff I J` with N numbers (`PairTable::coeff`); the style writes
///   its own `settings` and `init_one`.
macro_rules! sph_table_methods {
    (@name $style:literal) => {
        fn name(&self) -> &str {
            $style
        }
        fn is_set(&self, i: usize, j: usize) -> bool {
            self.t.is_set(i, j)
        }
    };
    (@init $style:literal) => {
        fn init_one(&mut self, i: usize, j: usize) -> $crate::api::CmdResult<f64> {
            self.t.init_one(i, j, $style, true)
        }
    };
    (tait $style:literal) => {
        $crate::engine::styles::pair::sph_coeffs::sph_table_methods!(@name $style);
        $crate::engine::styles::pair::sph_coeffs::sph_table_methods!(@init $style);
        fn settings(&mut self, args: &[String], ntypes: usize) -> $crate::api::CmdResult {
            use $crate::engine::styles::pair::sph_coeffs as c;
            c::no_args($style, args)?;
            self.t = c::PairTable::new(ntypes);
            self.tait = c::TaitTypes::new(ntypes);
            Ok(())
        }
        fn coeff(
            &mut self,
            ij: $crate::engine::styles::pair::api::TypePairs,
            args: &[String],
        ) -> $crate::api::CmdResult {
            let v = $crate::engine::styles::pair::sph_coeffs::args_exact($style, args, 4)?;
            self.tait.assign(ij, v[0], v[1]);
            self.t.assign(ij, v[2], v[3])
        }
    };
    (plain $style:literal) => {
        $crate::engine::styles::pair::sph_coeffs::sph_table_methods!(coeff $style, 2);
        $crate::engine::styles::pair::sph_coeffs::sph_table_methods!(@init $style);
        fn settings(&mut self, args: &[String], ntypes: usize) -> $crate::api::CmdResult {
            $crate::engine::styles::pair::sph_coeffs::no_args($style, args)?;
            self.t = $crate::engine::styles::pair::sph_coeffs::PairTable::new(ntypes);
            Ok(())
        }
    };
    (coeff $style:literal, $n:literal) => {
        $crate::engine::styles::pair::sph_coeffs::sph_table_methods!(@name $style);
        fn coeff(
            &mut self,
            ij: $crate::engine::styles::pair::api::TypePairs,
            args: &[String],
        ) -> $crate::api::CmdResult {
            self.t.coeff($style, ij, args, $n).map(|_| ())
        }
    };
}
pub(crate) use sph_table_methods;

/// What a row kernel (one i, all its neighbors) knows about i once: its position, type and
/// the type-pair parameters of its row. `pair` does for each j what `SphPair::new` does,
/// with the same operations in the same order.
pub struct SphRow<'a> {
    pub xi: [f64; 3],
    pub it: usize,
    row: &'a [PairParam],
}

/// One pair of a row inside its cutoff.
pub struct RowPair {
    pub d: [f64; 3],
    pub rsq: f64,
    pub jt: usize,
    pub pp: PairParam,
    pub wfd: f64,
}

impl<'a> SphRow<'a> {
    #[inline(always)]
    pub fn new(i: usize, r: &super::accum::Read, t: &'a PairTable) -> Self {
        use super::accum::at;
        let it = at(r.typ, i);
        SphRow {
            xi: at(r.x, i),
            it,
            row: t.row(it),
        }
    }
    /// `None` when r² ≥ h² (no interaction).
    #[inline(always)]
    pub fn pair<const D3: bool>(&self, j: usize, r: &super::accum::Read) -> Option<RowPair> {
        use super::accum::at;
        let (xi, xj) = (self.xi, at(r.x, j));
        let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let jt = at(r.typ, j);
        let pp = at(self.row, jt);
        if rsq >= pp.cutsq {
            return None;
        }
        Some(RowPair {
            d,
            rsq,
            jt,
            pp,
            wfd: super::kernel::lucy_wfd_ih(pp.cut, pp.ih, rsq, D3),
        })
    }
}

/// One SPH pair inside its cutoff: separation, types, support, Lucy kernel gradient, masses.
/// Every Lucy-kernel style starts its pair work from this, in LAMMPS's operation order.
pub struct SphPair {
    pub del: [f64; 3],
    pub rsq: f64,
    pub it: usize,
    pub jt: usize,
    pub h: f64,
    /// the type pair's viscosity (or diffusion coefficient), as `PairTable::coef[it][jt]`
    pub coef: f64,
    pub wfd: f64,
    pub imass: f64,
    pub jmass: f64,
}

impl SphPair {
    /// `None` when r² ≥ h² (no interaction).
    #[inline(always)]
    pub fn new(
        i: usize,
        j: usize,
        r: &super::accum::Read,
        t: &PairTable,
        dim3: bool,
    ) -> Option<SphPair> {
        use super::accum::at;
        let (xi, xj) = (at(r.x, i), at(r.x, j));
        let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let (it, jt) = (at(r.typ, i), at(r.typ, j));
        let pp = t.param(it, jt);
        if rsq >= pp.cutsq {
            return None;
        }
        let h = pp.cut;
        Some(SphPair {
            del,
            rsq,
            it,
            jt,
            h,
            coef: pp.coef,
            wfd: super::kernel::lucy_wfd_ih(h, pp.ih, rsq, dim3),
            imass: r.mass[it],
            jmass: r.mass[jt],
        })
    }
    /// vest_i − vest_j and its projection on the separation.
    #[inline(always)]
    pub fn vel(&self, i: usize, j: usize, r: &super::accum::Read) -> ([f64; 3], f64) {
        let (vi, vj) = (super::accum::at(r.vest, i), super::accum::at(r.vest, j));
        let vel = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
        let d = &self.del;
        (vel, d[0] * vel[0] + d[1] * vel[1] + d[2] * vel[2])
    }
}

/// The entry every type 1..=n shares (`by_type[0]` is the unused type 0), compared through
/// `key` (bit patterns, so that a shared entry can be splat without changing any result).
pub fn shared_by_types<T: Copy, K: PartialEq>(by_type: &[T], key: impl Fn(&T) -> K) -> Option<T> {
    let first = *by_type.get(1)?;
    let k1 = key(&first);
    by_type[1..].iter().all(|e| key(e) == k1).then_some(first)
}
