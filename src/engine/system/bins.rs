//! Atoms binned for the neighbor build as LAMMPS's NBinStandard bins them (`neighbor::build`).

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::domain::Domain;
use crate::engine::system::memory::alloc_guard;
use rayon::prelude::*;
use wide::f64x4;

/// Atoms sorted by bin (a counting sort): bin b holds `order[start[b]..start[b + 1]]`, in
/// increasing atom index as LAMMPS's bin lists are; positions and types are copied into the
/// same order so a stencil sweep reads contiguous memory.
pub(super) struct Bins {
    pub(super) inv: V3,
    pub(super) n: [usize; 3],
    pub(super) start: Vec<u32>,
    pub(super) order: Vec<u32>,
    /// each atom's place in `order`
    pub(super) pos: Vec<u32>,
    /// the atoms' positions in bin order, by component (the candidate test reads four at a time)
    pub(super) sx: [Vec<f64>; 3],
    pub(super) ts: Vec<u32>,
    pub(super) cell: Vec<[usize; 3]>,
    /// per axis and bin index along it, the smallest and largest coordinate of the atoms
    /// binned there (+∞/−∞ for none): the bins' true extents, whatever clamping and
    /// rounding put an atom in its bin, from which a build leaves out stencil rows and bins
    /// out of reach of an atom (`build`)
    pub(super) slab: [Vec<(f64, f64)>; 3],
    /// every coordinate of every atom is finite (else no bin is left out: a NaN distance
    /// is kept in a list)
    pub(super) finite: bool,
}

/// Bins as LAMMPS's NBinStandard lays them out: `nbin = int(prd / binsize)` bins over the box,
/// each prd/nbin wide, extended by whole bins for ghosts (coord2bin), so that pair ownership in
/// the half list (same bin: the later owned atom or the ghost "above"; otherwise the upper half
/// of the stencil) is the same as in a 1-rank LAMMPS run.
pub(super) fn bin_atoms(
    atoms: &Atoms,
    domain: &Domain,
    binsize: f64,
    dim2: bool,
    extents: bool,
) -> CmdResult<Bins> {
    let nall = atoms.nall();
    let prd = domain.prd();
    let mut nb = [1i64; 3];
    let mut inv = [0.0; 3];
    for d in 0..3 {
        if dim2 && d == 2 {
            continue;
        }
        // LAMMPS: nbin = static_cast<int>(bbox * binsizeinv)
        nb[d] = ((prd[d] * (1.0 / binsize)) as i64).clamp(1, 1 << 20);
        inv[d] = 1.0 / (prd[d] / nb[d] as f64);
    }
    let (lo, hi) = (domain.boxlo, domain.boxhi);
    let coord = |x: &V3| -> [i64; 3] {
        let mut c = [0i64; 3];
        for d in 0..3 {
            if dim2 && d == 2 {
                continue;
            }
            // (saturating: an infinite coordinate casts to i64::MAX / MIN)
            c[d] = if x[d] >= hi[d] {
                (((x[d] - hi[d]) * inv[d]) as i64).saturating_add(nb[d])
            } else if x[d] >= lo[d] {
                (((x[d] - lo[d]) * inv[d]) as i64).min(nb[d] - 1)
            } else {
                (((x[d] - lo[d]) * inv[d]) as i64).saturating_sub(1)
            };
        }
        c
    };
    // the per-atom passes on threads for large systems (each atom's values alone, and
    // min/max: the same result on any split)
    let par = nall >= crate::engine::system::PAR_ATOMS && rayon::current_num_threads() > 1;
    let coords: Vec<[i64; 3]> = if par {
        atoms.x.par_iter().map(coord).collect()
    } else {
        atoms.x.iter().map(coord).collect()
    };
    let span = |(mut lo, mut hi): ([i64; 3], [i64; 3]), c: &[i64; 3]| {
        for d in 0..3 {
            lo[d] = lo[d].min(c[d]);
            hi[d] = hi[d].max(c[d]);
        }
        (lo, hi)
    };
    let (cmin, cmax) = if par {
        coords
            .par_chunks(4096)
            .map(|cs| cs.iter().fold(([0i64; 3], [0i64; 3]), span))
            .reduce(|| ([0i64; 3], [0i64; 3]), |a, b| span(span(a, &b.0), &b.1))
    } else {
        coords.iter().fold(([0i64; 3], [0i64; 3]), span)
    };
    let mut n = [1usize; 3];
    for d in 0..3 {
        n[d] = (cmax[d].saturating_sub(cmin[d]).saturating_add(1) as usize).min(1 << 12);
    }
    // LAMMPS NBinStandard: more than MAXSMALLINT bins is "Too many neighbor bins"
    if n.iter().map(|&k| k as u128).product::<u128>() > i32::MAX as u128 {
        return Err(CmdError::new(format!(
            "Too many neighbor bins ({} x {} x {} bins of size {binsize}: the atoms span too much space for the neighbor cutoff)",
            n[0], n[1], n[2]
        )));
    }
    let nbins = n[0] * n[1] * n[2];
    alloc_guard(nbins as u64 + 1, 4, "neighbor list build: bins")?;
    let cell_of = |q: &[i64; 3]| {
        let mut c = [0usize; 3];
        for d in 0..3 {
            c[d] = (q[d].saturating_sub(cmin[d]).max(0) as usize).min(n[d] - 1);
        }
        c
    };
    let cell: Vec<[usize; 3]> = if par {
        coords.par_iter().map(cell_of).collect()
    } else {
        coords.iter().map(cell_of).collect()
    };
    let bin_index = |c: &[usize; 3]| ((c[2] * n[1] + c[1]) * n[0] + c[0]) as u32;
    let bin_of: Vec<u32> = if par {
        cell.par_iter().map(bin_index).collect()
    } else {
        cell.iter().map(bin_index).collect()
    };
    let mut start = vec![0u32; nbins + 1];
    for &b in &bin_of {
        start[b as usize + 1] += 1;
    }
    for b in 0..nbins {
        start[b + 1] += start[b];
    }
    // stable placement in increasing index: each bin lists its atoms in index order
    let mut fill = start.clone();
    let mut order = vec![0u32; nall];
    let mut pos = vec![0u32; if extents { nall } else { 0 }];
    for (i, &b) in bin_of.iter().enumerate() {
        let k = &mut fill[b as usize];
        order[*k as usize] = i as u32;
        if extents {
            pos[i] = *k;
        }
        *k += 1;
    }
    // positions and types in bin order, with four padding entries past the end: a run's
    // last candidates are tested four at a time like the others, reading past the run
    // (the padding lanes masked out)
    let gather = |f: &(dyn Fn(usize) -> f64 + Sync)| -> Vec<f64> {
        let mut v: Vec<f64> = Vec::with_capacity(nall + 4);
        if par {
            v.par_extend(order.par_iter().map(|&i| f(i as usize)));
        } else {
            v.extend(order.iter().map(|&i| f(i as usize)));
        }
        v.extend([0.0; 4]);
        v
    };
    let sx = [0, 1, 2].map(|d| gather(&|i| atoms.x[i][d]));
    let mut ts: Vec<u32> = Vec::with_capacity(nall + 4);
    if par {
        ts.par_extend(order.par_iter().map(|&i| atoms.typ[i as usize] as u32));
    } else {
        ts.extend(order.iter().map(|&i| atoms.typ[i as usize] as u32));
    }
    ts.extend([0; 4]);
    let mut slab = n.map(|k| vec![(f64::INFINITY, f64::NEG_INFINITY); if extents { k } else { 0 }]);
    let mut finite = extents;
    for (x, c) in atoms
        .x
        .iter()
        .zip(&cell)
        .take(if extents { nall } else { 0 })
    {
        for d in 0..3 {
            let (v, e) = (x[d], &mut slab[d][c[d]]);
            finite &= v.is_finite();
            e.0 = if v < e.0 { v } else { e.0 };
            e.1 = if v > e.1 { v } else { e.1 };
        }
    }
    Ok(Bins {
        inv,
        n,
        start,
        order,
        pos,
        sx,
        ts,
        cell,
        slab,
        finite,
    })
}

impl Bins {
    /// The same bins holding only the atoms whose type `keep` marks, each bin's in the same
    /// order (a subsequence of this one's): a row that rejects every other type walks this
    /// view and meets only candidates it may take, in the order it would have taken them
    /// (the walls of a DMP deck, whose wall-wall pairs are excluded, are most of its atoms).
    /// `pos` holds `u32::MAX` for the atoms left out; the extents are the kept atoms' own
    /// (+∞/−∞ for a slab without any), so the pruned walk also leaves out the stencil rows
    /// and bins that hold none of them.
    pub(super) fn filtered(&self, keep: &[bool]) -> Bins {
        let nbins = self.start.len() - 1;
        let kept = |k: usize| keep.get(self.ts[k] as usize).copied().unwrap_or(false);
        let mut start = Vec::with_capacity(nbins + 1);
        let mut order = Vec::new();
        let mut ts = Vec::new();
        let mut sx: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        let mut pos = vec![u32::MAX; self.pos.len()];
        let mut slab = self
            .slab
            .clone()
            .map(|v| vec![(f64::INFINITY, f64::NEG_INFINITY); v.len()]);
        let extents = !slab[0].is_empty();
        start.push(0u32);
        for b in 0..nbins {
            for k in self.start[b] as usize..self.start[b + 1] as usize {
                if kept(k) {
                    let i = self.order[k];
                    if let Some(p) = pos.get_mut(i as usize) {
                        *p = order.len() as u32;
                    }
                    order.push(i);
                    ts.push(self.ts[k]);
                    for d in 0..3 {
                        let v = self.sx[d][k];
                        sx[d].push(v);
                        if extents {
                            let e = &mut slab[d][self.cell[i as usize][d]];
                            e.0 = if v < e.0 { v } else { e.0 };
                            e.1 = if v > e.1 { v } else { e.1 };
                        }
                    }
                }
            }
            start.push(order.len() as u32);
        }
        // the four padding entries a quad test reads past a run's end
        ts.extend([0; 4]);
        for s in &mut sx {
            s.extend([0.0; 4]);
        }
        Bins {
            inv: self.inv,
            n: self.n,
            start,
            order,
            pos,
            sx,
            ts,
            cell: Vec::new(),
            slab,
            finite: self.finite,
        }
    }
}

/// Per type, a view of the bins for its half-list rows and for its full-list rows
/// (`Bins::filtered`), where its row rejects (cutoff below zero: an excluded type pair, a
/// type pair the full list does not hold) the types of at least a quarter of the atoms: the
/// walls of a DMP deck, whose wall-wall pairs are excluded, are most of its atoms, and their
/// rows then visit only the fluid and tablet. The lists are the same, entry for entry and in
/// order. The candidate test keeps a NaN distance whatever the cutoff, and every candidate
/// of a NaN cutoff, so a type is left out only for a cutoff below zero, and no view is made
/// while a position is not finite.
pub(super) struct TypeViews {
    views: Vec<(Vec<bool>, Bins)>,
    /// by table (half, full) and type: the view's index
    at: [Vec<Option<usize>>; 2],
}

impl TypeViews {
    /// `tables`: the half and the full list's (cut + skin)² by type pair, flat (`nt` by `nt`).
    pub(super) fn new(bins: &Bins, atoms: &Atoms, nt: usize, tables: [&[f64]; 2]) -> TypeViews {
        let nall = atoms.nall();
        let mut count = vec![0usize; nt];
        for &t in &atoms.typ[..nall] {
            if t < nt {
                count[t] += 1;
            }
        }
        let finite = atoms.x[..nall]
            .iter()
            .all(|x| x.iter().all(|c| c.is_finite()));
        let mut views: Vec<(Vec<bool>, Bins)> = Vec::new();
        let at = tables.map(|table| {
            (0..nt)
                .map(|a| {
                    let row = &table[a * nt..(a + 1) * nt];
                    let keep: Vec<bool> =
                        (0..nt).map(|b| row[b] >= 0.0 || row[b].is_nan()).collect();
                    let left_out: usize = (0..nt).filter(|&b| !keep[b]).map(|b| count[b]).sum();
                    if !finite || count[a] == 0 || 4 * left_out < nall {
                        return None;
                    }
                    if let Some(k) = views.iter().position(|(kp, _)| *kp == keep) {
                        return Some(k);
                    }
                    let v = bins.filtered(&keep);
                    views.push((keep, v));
                    Some(views.len() - 1)
                })
                .collect()
        });
        TypeViews { views, at }
    }

    /// The bins a row of type `ti` walks: its view, or `all`.
    pub(super) fn get<'a>(&'a self, all: &'a Bins, ti: usize, full: bool) -> &'a Bins {
        match self.at[usize::from(full)].get(ti).copied().flatten() {
            Some(k) => &self.views[k].1,
            None => all,
        }
    }
}

/// The candidates of the sorted bins `s0..s1` in the quad at `k0` (relative to s0) within
/// their cutoffs (`row`, i's (cut + skin)² by j's type), as a 4-bit mask by lane: the same rsq,
/// lane by lane, as one at a time (((dx·dx + dy·dy) + dz·dz), compared as `rsq > cut`:
/// rejected, so a NaN distance is kept); the last quad reads into the bins' padding or the
/// next bins, its extra lanes masked out. An excluded type pair has cut −1: never accepted.
#[inline(always)]
pub(super) fn quad_take<'a>(
    bins: &'a Bins,
    xi: &V3,
    row: &'a [f64],
    s0: usize,
    s1: usize,
) -> impl Fn(usize) -> u32 + 'a {
    let (ts, [sx, sy, sz]) = (
        &bins.ts[s0..s1 + 4],
        [
            &bins.sx[0][s0..s1 + 4],
            &bins.sx[1][s0..s1 + 4],
            &bins.sx[2][s0..s1 + 4],
        ],
    );
    let xi4 = [0, 1, 2].map(|d| f64x4::splat(xi[d]));
    let n = s1 - s0;
    #[inline(always)]
    move |k0: usize| -> u32 {
        let at = |v: &[f64]| f64x4::from([v[k0], v[k0 + 1], v[k0 + 2], v[k0 + 3]]);
        let d = [xi4[0] - at(sx), xi4[1] - at(sy), xi4[2] - at(sz)];
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let cut_of = |k: usize| row[ts[k] as usize];
        let cut = f64x4::from([cut_of(k0), cut_of(k0 + 1), cut_of(k0 + 2), cut_of(k0 + 3)]);
        let m = !rsq.simd_gt(cut).to_bitmask() & 0xf;
        if n - k0 < 4 {
            m & ((1 << (n - k0)) - 1)
        } else {
            m
        }
    }
}
