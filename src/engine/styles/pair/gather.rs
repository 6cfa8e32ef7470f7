//! Shared pieces of the opt loops (`-sf opt`): the packed per-atom data, the row walk four
//! neighbours at a time (`lucy_quads_in`, used by `sym.rs`), and a gather over a full neighbor list
//! (`rows`, used by `soft`). In the gather each owned atom sums its own neighbours'
//! contributions, in its list's order; nothing is scattered to j. So
//! - the result of an atom depends only on its own row: the same bits on any thread count
//!   (rows are cut into fixed chunks; energy and virial partial sums are added chunk by chunk
//!   in chunk order), and a GPU thread per atom computes the same sums;
//! - ghost atoms receive no pair force (their owner's row has the pair), so there is nothing
//!   to communicate back for pair terms; the virial is tallied per pair, ½ d⊗F from each side.
//!
//! The per-pair formulas are the styles' own (`sph_*::*_pair`), evaluated lane-wise.

use super::api::PairTally;
use super::real::{f64x4, lanes};
use super::sph_coeffs::{shared_by_types, PairParam, PairTable};
use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::neighbor::{NeighList, NEIGHMASK};
use rayon::prelude::*;

/// The `PairStyle` methods of a style with an `opt: bool` field and an opt loop (`full:`: a
/// gather loop over the full list).
macro_rules! opt_methods {
    () => {
        $crate::engine::styles::pair::gather::opt_methods!(
            "opt (newton half list, f64x4, coloured chunks)"
        );
    };
    (full: $label:literal) => {
        $crate::engine::styles::pair::gather::opt_methods!($label);
        fn full_list(&self) -> bool {
            self.opt
        }
    };
    ($label:literal) => {
        fn set_opt(&mut self, on: bool) -> bool {
            self.opt = on;
            on
        }
        fn runs_opt(&self) -> bool {
            self.opt
        }
        fn loops(&self) -> Vec<String> {
            vec![format!(
                "{}: {}",
                self.name(),
                if self.opt { $label } else { "exact" }
            )]
        }
    };
}
pub(crate) use opt_methods;

/// What a style's opt loop (`gather::<D3, V>`) is called with.
pub struct OptCall<'a> {
    pub atoms: &'a mut Atoms,
    pub list: &'a NeighList,
    /// the neighbor build the list comes from (`Lists::build_id`)
    pub build: u64,
    /// the order of its rows (`Lists::order_id`)
    pub order: u64,
    /// `PairEnv::still`
    pub still: Option<u32>,
    /// `PairEnv::moving`
    pub moving: Option<u32>,
    /// `PairEnv::cleared`
    pub cleared: bool,
}

/// Dispatch a style's opt loop on (dimension, virial) as const generics.
macro_rules! gather_dispatch {
    ($self:ident, $atoms:ident, $list:ident, $env:ident, $lists:expr) => {{
        let c = $crate::engine::styles::pair::gather::OptCall {
            atoms: $atoms,
            list: $list,
            build: $lists.build_id,
            order: $lists.order_id,
            still: $env.still,
            moving: $env.moving,
            cleared: $env.cleared,
        };
        match ($env.dimension == 3, $env.virial) {
            (true, true) => $self.gather::<true, true>(c),
            (true, false) => $self.gather::<true, false>(c),
            (false, true) => $self.gather::<false, true>(c),
            (false, false) => $self.gather::<false, false>(c),
        }
    }};
}
/// A style's loop: under `-sf opt` its opt loop (`gather_dispatch!`), otherwise its exact
/// loop `$exact::<D3>(atoms, list, nthreads)`, the dimension as a constant (the kernel is
/// compiled once for 2-D and once for 3-D).
macro_rules! run_loops {
    ($self:ident, $atoms:ident, $list:ident, $env:ident, $lists:expr, $exact:ident) => {{
        if $self.opt {
            return $crate::engine::styles::pair::gather::gather_dispatch!(
                $self, $atoms, $list, $env, $lists
            );
        }
        if $env.dimension == 3 {
            $self.$exact::<true>($atoms, $list, $env.nthreads);
        } else {
            $self.$exact::<false>($atoms, $list, $env.nthreads);
        }
        PairTally::default()
    }};
}
pub(crate) use gather_dispatch;
pub(crate) use run_loops;

/// Rows per work item: fixed, so partial sums never depend on the thread count.
const CHUNK: usize = 64;

/// What one atom's row adds to that atom.
#[derive(Default, Clone, Copy)]
pub struct RowOut {
    pub f: V3,
    pub drho: f64,
    pub desph: f64,
    /// The row's share of the energy (½ of each pair's).
    pub evdwl: f64,
    /// The row's share of the virial (½ d⊗F of each pair), when asked for.
    pub virial: [f64; 6],
}

impl RowOut {
    /// ½ d⊗F of one pair (each pair is visited from both of its atoms).
    #[inline(always)]
    pub fn virial_half(&mut self, d: &V3, f: &V3) {
        let w = &mut self.virial;
        w[0] += 0.5 * (d[0] * f[0]);
        w[1] += 0.5 * (d[1] * f[1]);
        w[2] += 0.5 * (d[2] * f[2]);
        // LAMMPS fdotr: xy = x·fy, xz = x·fz, yz = y·fz
        w[3] += 0.5 * (d[0] * f[1]);
        w[4] += 0.5 * (d[0] * f[2]);
        w[5] += 0.5 * (d[1] * f[2]);
    }
}

/// Per-atom values a Lucy-kernel row reads of a neighbour, packed in one cache line:
/// `a` = position and density, `b` = velocity estimate and the style's per-atom term
/// (P/ρ² for the Tait styles, esph for heat conduction).
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct Packed {
    pub a: [f64; 4],
    pub b: [f64; 4],
}

/// Packed neighbour data and per-atom mass, rebuilt each compute (owned + ghosts); the loops
/// read the types from the atoms (`Atoms::typ`).
#[derive(Default)]
pub struct Pack {
    pub pk: Vec<Packed>,
    /// per-atom masses, empty when they are uniform (`uniform_mass`)
    pub mass: Vec<f64>,
    /// The mass of every atom, when all types present have the same one.
    pub uniform_mass: Option<f64>,
}

/// A style's per-atom term of the pack (`Packed::b[3]`): P/ρ², esph, ...
pub trait PackTerm: Sync {
    /// atom k's
    fn one(&self, a: &Atoms, k: usize) -> f64;
    /// atoms k..k+4's, each lane with the bits of `one` (a style overrides it with lanes
    /// of the same operations)
    #[inline(always)]
    fn four(&self, a: &Atoms, k: usize) -> [f64; 4] {
        [0, 1, 2, 3].map(|m| self.one(a, k + m))
    }
}

/// A per-atom term given as a function of (atoms, k).
pub struct PerAtom<F>(pub F);

impl<F: Fn(&Atoms, usize) -> f64 + Sync> PackTerm for PerAtom<F> {
    #[inline(always)]
    fn one(&self, a: &Atoms, k: usize) -> f64 {
        (self.0)(a, k)
    }
}

impl Pack {
    /// Fill from the atoms with `term` as each atom's fourth `b` value (four atoms at a time).
    pub fn fill(&mut self, atoms: &Atoms, term: &impl PackTerm) {
        let n = atoms.nall();
        self.pk.resize(n, Packed::default());
        let (x, v, rho, typ, mass) = (&atoms.x, &atoms.vest, &atoms.rho, &atoms.typ, &atoms.mass);
        // per-type masses (atom_style sph): one value for all when every type's is the same
        // (then no per-atom copy: the loops splat it)
        self.uniform_mass = shared_by_types(mass, |m| m.to_bits());
        if self.uniform_mass.is_some() {
            self.mass = Vec::new();
        } else {
            self.mass.resize(n, 0.0);
        }
        let fill = |base: usize, pk: &mut [Packed]| {
            let put = |pk: &mut Packed, i: usize, t: f64| {
                let (xi, vi) = (x[i], v[i]);
                *pk = Packed {
                    a: [xi[0], xi[1], xi[2], rho[i]],
                    b: [vi[0], vi[1], vi[2], t],
                };
            };
            let mut quads = pk.chunks_exact_mut(4);
            let mut i = base;
            for q in &mut quads {
                let t = term.four(atoms, i);
                for m in 0..4 {
                    put(&mut q[m], i + m, t[m]);
                }
                i += 4;
            }
            for p in quads.into_remainder() {
                put(p, i, term.one(atoms, i));
                i += 1;
            }
        };
        let masses = |base: usize, m: &mut [f64]| {
            for (k, m) in m.iter_mut().enumerate() {
                *m = mass[typ[base + k]];
            }
        };
        // each worker fills the stretch of atoms whose rows it walks (`system::stretch`)
        use crate::engine::system::stretch::for_stretches;
        for_stretches(atoms.nlocal, &mut self.pk, 2 * 4096, fill);
        for_stretches(atoms.nlocal, &mut self.mass, 2 * 4096, masses);
    }
    /// Fill only what a density sum reads: positions (`a`); `b`, the masses and
    /// `uniform_mass` are left as they were.
    pub fn fill_positions(&mut self, atoms: &Atoms) {
        let n = atoms.nall();
        self.pk.resize(n, Packed::default());
        let (x, rho) = (&atoms.x, &atoms.rho);
        let fill = |base: usize, pk: &mut [Packed]| {
            for (l, p) in pk.iter_mut().enumerate() {
                let k = base + l;
                let xk = x[k];
                p.a = [xk[0], xk[1], xk[2], rho[k]];
            }
        };
        let min = crate::engine::system::PAR_ATOMS;
        crate::engine::system::stretch::for_stretches(atoms.nlocal, &mut self.pk, min, fill);
    }
    pub fn bytes(&self) -> usize {
        self.pk.capacity() * 64 + self.mass.capacity() * 8
    }
}

/// Four neighbours of one atom inside their cutoffs, as lanes.
pub struct Quad {
    pub j: [usize; 4],
    pub jt: [usize; 4],
    /// i − j
    pub d: [f64x4; 3],
    pub rsq: f64x4,
    /// The Lucy kernel gradient, 0 in padding lanes (which zeroes every SPH term of the lane).
    pub wfd: f64x4,
    pub cut: f64x4,
    pub coef: f64x4,
    /// neighbour density, velocity estimate, packed term and mass
    pub rho: f64x4,
    pub v: [f64x4; 3],
    pub term: f64x4,
    pub mass: f64x4,
    /// 1.0 in real lanes, 0.0 in padding lanes
    pub live: f64x4,
}

/// Per-type-pair parameters by lane, as (cutsq, [cut, ih, coef]): splats when the row's
/// parameters do not depend on j's type (`uniform`: a single type, or `pair_coeff * *`) or
/// when the four neighbours have one type (a row of a multi-type deck away from the other
/// types: one lookup); otherwise the four lanes' entries, loaded whole and transposed. The
/// same values lane by lane in every case.
#[inline(always)]
fn params(row: &[PairParam], uniform: Option<PairParam>, jt: [usize; 4]) -> (f64x4, [f64x4; 3]) {
    let splats = |p: PairParam| {
        (
            f64x4::splat(p.cutsq),
            [
                f64x4::splat(p.cut),
                f64x4::splat(p.ih),
                f64x4::splat(p.coef),
            ],
        )
    };
    if let Some(p) = uniform {
        return splats(p);
    }
    if jt[0] == jt[1] && jt[1] == jt[2] && jt[2] == jt[3] {
        return splats(row[jt[0]]);
    }
    let q = |m: usize| {
        let p = row[jt[m]];
        f64x4::from([p.cutsq, p.cut, p.ih, p.coef])
    };
    let [cutsq, cut, ih, coef] = f64x4::transpose([q(0), q(1), q(2), q(3)]);
    (cutsq, [cut, ih, coef])
}

/// A row's parameters are uniform when every type's entry is the same: `out[it]` for every
/// type it (refilled, its allocation kept).
pub fn uniform_rows_into(t: &PairTable, out: &mut Vec<Option<PairParam>>) {
    out.clear();
    out.extend((0..=t.n).map(|it| {
        shared_by_types(t.row(it), |p| {
            [p.cut, p.cutsq, p.ih, p.coef].map(f64::to_bits)
        })
    }));
}

/// Visit i's neighbours in list order, four list entries at a time: `visit(quad)`, skipping
/// a quad whose four entries all lie outside their cutoffs (the skin shell). Lanes
/// outside their pair's cutoff (the list's skin shell) or past the row's end have `wfd` = 0
/// and `live` = 0, which zeroes every SPH term of the lane; their other values are those of
/// a real neighbour, so every lane stays finite. The row's uniformity is a constant: `U`,
/// every j type has the pair parameters `up`; `M`, every atom has the mass `um` (the caller
/// picks the instantiation per row, so that each has its own copy of `visit` inlined).
#[inline(always)]
pub fn lucy_quads_in<const D3: bool, const U: bool, const M: bool>(
    i: usize,
    js: &[u32],
    (pack, typ): (&Pack, &[usize]),
    t: &PairTable,
    up: PairParam,
    um: f64,
    mut visit: impl FnMut(&Quad),
) {
    let pk = &pack.pk[..];
    let n_all = pk.len();
    let typ = &typ[..n_all];
    // per-atom masses only when they differ (`M` false)
    let pmass = if M { &[][..] } else { &pack.mass[..n_all] };
    let it = typ[i];
    let row = t.row(it);
    let xi = pk[i].a;
    let xi4 = [
        f64x4::splat(xi[0]),
        f64x4::splat(xi[1]),
        f64x4::splat(xi[2]),
    ];
    // every index of the list is below its `nall` (NeighList's invariant, checked entry by
    // entry when the chunks were coloured for this list: `Sym::build`), which the pack covers
    let all = f64x4::splat(1.0).simd_lt(f64x4::splat(2.0));
    // one quad of list entries from k on (past the row's end: padded with its last entry,
    // masked out)
    let quad_at = |k: usize| -> Option<Quad> {
        // SAFETY: k < js.len() (the walk below); every entry of js is below n_all (above)
        let (j, r) = unsafe { quad_js(js, k) };
        let inrow = if r == 4 {
            all
        } else {
            live_lanes(r).simd_gt(f64x4::splat(0.5))
        };
        // SAFETY: j < n_all = pk.len() = typ.len() (above)
        let (d, rsq, rho, jt) = unsafe { quad_pos(pk, typ, &xi4, &j) };
        let (cutsq, [cut, ih, coef]) = params(row, U.then_some(up), jt);
        let inside = rsq.simd_lt(cutsq) & inrow;
        // four entries of the skin shell: nothing to add (every term of a lane outside its
        // cutoff is zero), so the kernel is not run
        if inside.to_bitmask() == 0 {
            return None;
        }
        // SAFETY: j < n_all (above)
        let b = |m: usize| f64x4::from(unsafe { pk.get_unchecked(j[m]) }.b);
        let [v0, v1, v2, term] = f64x4::transpose([b(0), b(1), b(2), b(3)]);
        let zero = f64x4::splat(0.0);
        let live = inside.select(f64x4::splat(1.0), zero);
        let wfd = inside.select(super::kernel::lucy_wfd_opt(cut, ih, rsq, D3), zero);
        let mass = if M {
            f64x4::splat(um)
        } else {
            // SAFETY: j < n_all = pmass.len() (above)
            let m = |k: usize| unsafe { *pmass.get_unchecked(j[k]) };
            lanes(m(0), m(1), m(2), m(3))
        };
        Some(Quad {
            j,
            jt,
            d,
            rsq,
            wfd,
            cut,
            coef,
            rho,
            v: [v0, v1, v2],
            term,
            mass,
            live,
        })
    };
    let mut k = 0;
    while k < js.len() {
        if let Some(q) = quad_at(k) {
            visit(&q);
        }
        k += 4;
    }
}

/// The atoms of the four list entries of a row from `k` on (past the row's end, its last
/// entry again) and how many of them are real (1 to 4).
///
/// # Safety
/// `k < js.len()`.
#[inline(always)]
pub unsafe fn quad_js(js: &[u32], k: usize) -> ([usize; 4], usize) {
    debug_assert!(k < js.len());
    let idx = |jw: u32| (jw & NEIGHMASK) as usize;
    let r = (js.len() - k).min(4);
    // SAFETY: k + m < js.len() for every m read (m < r, or m = r - 1)
    let at = |m: usize| idx(unsafe { *js.get_unchecked(k + m) });
    if r == 4 {
        ([at(0), at(1), at(2), at(3)], 4)
    } else {
        let jj = |m: usize| at(m.min(r - 1));
        ([jj(0), jj(1), jj(2), jj(3)], r)
    }
}

/// 1.0 in the first `r` lanes, 0.0 in the padding lanes.
#[inline(always)]
pub fn live_lanes(r: usize) -> f64x4 {
    let on = |m: usize| if m < r { 1.0 } else { 0.0 };
    lanes(on(0), on(1), on(2), on(3))
}

/// i − j, its square and j's density and type, for four neighbours j of i (at `xi4`).
///
/// # Safety
/// Every `j` is below `pk.len()` and `typ.len()`.
#[inline(always)]
pub unsafe fn quad_pos(
    pk: &[Packed],
    typ: &[usize],
    xi4: &[f64x4; 3],
    j: &[usize; 4],
) -> ([f64x4; 3], f64x4, f64x4, [usize; 4]) {
    // SAFETY: the caller's
    let [a0, a1, a2, rho] = unsafe { quad_a(pk, j) };
    let d = [xi4[0] - a0, xi4[1] - a1, xi4[2] - a2];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    // SAFETY: the caller's
    let t = |m: usize| unsafe { *typ.get_unchecked(j[m]) };
    (d, rsq, rho, [t(0), t(1), t(2), t(3)])
}

/// The packed position and density (`Packed::a`) of four atoms, as lanes x, y, z, rho.
///
/// # Safety
/// Every `j` is below `pk.len()`.
#[inline(always)]
pub unsafe fn quad_a(pk: &[Packed], j: &[usize; 4]) -> [f64x4; 4] {
    debug_assert!(j.iter().all(|&k| k < pk.len()));
    // SAFETY: the caller's
    let a = |m: usize| f64x4::from(unsafe { pk.get_unchecked(j[m]) }.a);
    f64x4::transpose([a(0), a(1), a(2), a(3)])
}

/// `v[j]` of the quad's four neighbours, as lanes.
#[inline(always)]
pub fn of4(v: &[f64], j: &[usize; 4]) -> f64x4 {
    lanes(v[j[0]], v[j[1]], v[j[2]], v[j[3]])
}

/// `v[t]` of the quad's four neighbours' types, as lanes.
#[inline(always)]
pub fn of4_t(v: &[f64], t: &[usize; 4]) -> f64x4 {
    lanes(v[t[0]], v[t[1]], v[t[2]], v[t[3]])
}

/// What a Lucy-kernel row knows of its own atom, as splats.
pub struct RowI {
    pub i: usize,
    pub it: usize,
    pub rho: f64x4,
    /// the packed per-atom term (P/ρ², esph, ...)
    pub term: f64x4,
    pub mass: f64x4,
    pub v: [f64x4; 3],
    /// A value a kernel may carry along the row, from the atom's packed term on (sph/lj's
    /// pressure term with the long-range corrections of the row's pairs so far).
    pub run: std::cell::Cell<f64>,
}

/// Run `row(i, neighbours, scratch)` for every owned atom of `list` and add its result to
/// f[i], drho[i], desph[i]. Returns the energy and virial, summed chunk by chunk in order.
pub fn rows<K>(
    f: &mut [V3],
    drho: &mut [f64],
    desph: &mut [f64],
    list: &NeighList,
    row: K,
) -> PairTally
where
    K: Fn(usize, &[u32], &mut Vec<u32>) -> RowOut + Sync,
{
    let n = list.inum();
    assert!(f.len() >= n && drho.len() >= n && desph.len() >= n);
    let parts: Vec<(f64, [f64; 6])> = f[..n]
        .par_chunks_mut(CHUNK)
        .zip(drho[..n].par_chunks_mut(CHUNK))
        .zip(desph[..n].par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(c, ((f, dr), de))| {
            // the cutoff-pass scratch, one per worker thread, kept across steps
            thread_local! {
                static BUF: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
            }
            BUF.with_borrow_mut(|buf| {
            let mut e = 0.0;
            let mut w = [0.0; 6];
            for k in 0..f.len() {
                let i = c * CHUNK + k;
                let o = row(i, list.near_of(i), buf);
                for d in 0..3 {
                    f[k][d] += o.f[d];
                }
                dr[k] += o.drho;
                de[k] += o.desph;
                e += o.evdwl;
                for m in 0..6 {
                    w[m] += o.virial[m];
                }
            }
            (e, w)
            })
        })
        .collect();
    let mut t = PairTally::default();
    let mut w = [0.0; 6];
    for (e, pw) in parts {
        t.evdwl += e;
        for m in 0..6 {
            w[m] += pw[m];
        }
    }
    t.virial = Some(w);
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn transpose_is_a_transpose() {
        let m = [
            f64x4::from([0.0, 1.0, 2.0, 3.0]),
            f64x4::from([10.0, 11.0, 12.0, 13.0]),
            f64x4::from([20.0, 21.0, 22.0, 23.0]),
            f64x4::from([30.0, 31.0, 32.0, 33.0]),
        ];
        let t = f64x4::transpose(m);
        for r in 0..4 {
            for c in 0..4 {
                assert_eq!(t[r].to_array()[c], m[c].to_array()[r]);
            }
        }
    }
}
