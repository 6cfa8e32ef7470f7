//! Neighbor lists: cell binning with a skin, half lists (each pair once, newton on) and full
//! lists, per-type-pair cutoffs, special-bond exclusion, `neigh_modify exclude`, and the
//! rebuild decision of LAMMPS's `Neighbor::decide()` (every / delay / check / once).

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::domain::Domain;
use rayon::prelude::*;

use super::bins::{bin_atoms, quad_take, Bins, TypeViews};
pub use super::neighlist::{sbmask, NeighList, NEIGHMASK, SBBITS};

/// The lists a pair style may use, built together.
#[derive(Debug, Clone, Default)]
pub struct Lists {
    pub half: NeighList,
    pub full: Option<NeighList>,
    /// Incremented at every build (hybrid caches its sub-lists by it).
    pub build_id: u64,
    /// Incremented at every build and every re-partition of the rows (`-sf opt`,
    /// `NeighList::partition_inside`): what a cache of the rows' order is keyed by.
    pub order_id: u64,
    /// Hybrid sub-style lists LAMMPS builds with a cutoff of their own (`sublists.rs`): the
    /// cutoff (skin included) and the half list built with it, at each build.
    pub custom: Vec<(f64, NeighList)>,
}

impl Lists {
    /// The list a pair style works on: the full list when it asks for one (and one was
    /// built), the half list otherwise.
    pub fn get(&self, full: bool) -> &NeighList {
        if full {
            self.full.as_ref().unwrap_or(&self.half)
        } else {
            &self.half
        }
    }
}

/// State of the neighbor machinery across steps of a run.
#[derive(Debug, Clone, Default)]
pub struct Neighbor {
    /// Positions at the last build (owned atoms).
    pub xhold: Vec<V3>,
    pub ago: u64,
    pub nbuild_run: u64,
    pub ndanger_run: u64,
    /// `-sf opt`: scheduled (`check no`) builds of this run left out as needless (`run.rs`)
    pub nskip_run: u64,
    /// `-sf opt`: the margin beyond the force cutoffs of the lists' near parts
    /// (`NeighList::partition_inside`; 0: rows not partitioned), whether the lists' near parts
    /// hold (the rows were split at the last build, whose positions are `xhold`, and no atom
    /// has moved half the margin since), and how often this run dropped them before the next
    /// build
    pub part_margin: f64,
    pub near_live: bool,
    pub near_dropped_run: u64,
    /// (step, the largest squared displacement since the last build): the one scan of a
    /// step, which the `check yes` test, the opt engine's needless-build test and the near
    /// parts' expiry all read (`run_lists::moved_sq`); emptied at each build
    pub moved: Option<(u64, f64)>,
    pub last_build: u64,
    /// (cut_ij + skin)² by type pair, 1-based.
    pub cutneighsq: Vec<Vec<f64>>,
    pub cutneighmax: f64,
    pub cutghost: f64,
    pub want_full: bool,
    /// The half list takes LAMMPS's half-from-full pair ownership (`BuildParams::halffull`).
    pub halffull: bool,
    /// `BuildParams::full_pairs` of the run (`run.rs` init)
    pub full_pairs: Vec<Vec<bool>>,
    pub lists: Lists,
    /// Bond list from the last build: (i, j, type) with j the closest image.
    pub bondlist: Vec<(usize, usize, i32)>,
}

/// What decides which pairs enter the lists.
pub struct BuildParams<'a> {
    pub cutneighsq: &'a [Vec<f64>],
    pub cutneighmax: f64,
    pub want_full: bool,
    /// The half list has the pair ownership of one LAMMPS derives from a full list (owned
    /// j > i, or a ghost j "above" i), as in a run whose exact styles ask for a full list,
    /// whether or not a full list is kept (`PairStyle::full_in_exact`).
    pub halffull: bool,
    /// The type pairs some style reads from the full list, 1-based (`PairStyle::full_pair`;
    /// empty: all). A full list built beside the half one (`want_full` without `halffull`)
    /// holds only these pairs, and no row for an atom whose type has none.
    pub full_pairs: &'a [Vec<bool>],
    pub special_lj: [f64; 4],
    pub special_coul: [f64; 4],
    pub exclude_types: &'a [(usize, usize)],
    pub exclude_groups: &'a [(u32, u32)],
    pub exclude_mol_intra: &'a [u32],
    pub exclude_mol_inter: &'a [u32],
    pub binsize_user: f64,
}

/// For each 4-bit mask of a quad's accepted candidates, their lanes in increasing order,
/// padded with lane 0 (always a candidate of the run).
const LANES: [[u8; 4]; 16] = {
    let mut t = [[0u8; 4]; 16];
    let mut m = 0;
    while m < 16 {
        let (mut l, mut k) = (0, 0);
        while l < 4 {
            if m & (1 << l) != 0 {
                t[m][k] = l as u8;
                k += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
};

/// Which candidates of a run of bins need the self and same-bin tests (a full list's row
/// runs around i, `Own::No`).
#[derive(Clone, Copy)]
enum Own {
    No,
    Full,
    Half,
}

/// Build the half (and optionally full) list over owned atoms with ghosts present.
pub fn build(
    atoms: &Atoms,
    domain: &Domain,
    p: &BuildParams,
) -> CmdResult<(NeighList, Option<NeighList>)> {
    // pruning pays in 3-D (a 5×5×5 stencil of whole rows and corners out of reach); in 2-D
    // (a 5×5 stencil of a bin or two of atoms each) its bookkeeping cost more than it saved:
    // the water collapse's builds were 20 % slower with it
    build_lists(atoms, domain, p, domain.dimension != 2)
}

/// Bytes per atom (owned and ghosts) the binning of a build holds at its peak.
const BIN_BYTES: usize = 96;

/// `build`; `prune`: leave out, atom by atom, the stencil rows and the bins at the ends of a
/// row that no accepted candidate can lie in, and store a quad's accepted candidates without
/// a branch per lane (`per_atom_pruned`); otherwise the plain stencil walk
/// (`per_atom_plain`). The lists are the same either way: the tests build them both ways.
fn build_lists(
    atoms: &Atoms,
    domain: &Domain,
    p: &BuildParams,
    prune: bool,
) -> CmdResult<(NeighList, Option<NeighList>)> {
    let nlocal = atoms.nlocal;
    let dim2 = domain.dimension == 2;
    // the binning's per-atom arrays (bin coordinates, order, sorted positions and types)
    crate::engine::system::memory::alloc_guard(
        atoms.nall() as u64,
        BIN_BYTES,
        &format!(
            "neighbor build: binning {} atoms and {} ghosts",
            nlocal,
            atoms.nghost()
        ),
    )
    .map_err(|e| e.hint("a smaller pair cutoff or neighbor skin, or a larger periodic box"))?;
    let binsize = if p.binsize_user > 0.0 {
        p.binsize_user
    } else {
        (0.5 * p.cutneighmax).max(1e-300)
    };
    let bins = bin_atoms(atoms, domain, binsize, dim2, prune)?;
    let reach: [isize; 3] = [
        (p.cutneighmax * bins.inv[0]).ceil() as isize,
        (p.cutneighmax * bins.inv[1]).ceil() as isize,
        if dim2 {
            0
        } else {
            (p.cutneighmax * bins.inv[2]).ceil() as isize
        },
    ];
    let prd = domain.prd();
    let periodic = [domain.periodic(0), domain.periodic(1), domain.periodic(2)];
    let any_special = atoms.style.molecular;

    // (cut + skin)² by type pair, flat, with excluded type pairs as −1 (never accepted)
    let nt = p.cutneighsq.len();
    let mut cutsq_flat = vec![0.0; nt * nt];
    for a in 0..nt {
        for b in 0..nt {
            let excl = p
                .exclude_types
                .iter()
                .any(|&(u, v)| (a == u && b == v) || (a == v && b == u));
            cutsq_flat[a * nt + b] = if excl { -1.0 } else { p.cutneighsq[a][b] };
        }
    }
    // the full list beside a half one: only the type pairs its readers take (−1 elsewhere)
    let full_only = p.want_full && !p.halffull && !p.full_pairs.is_empty();
    let mut cutsq_full = cutsq_flat.clone();
    if full_only {
        for a in 0..nt {
            for b in 0..nt {
                let read = p
                    .full_pairs
                    .get(a)
                    .and_then(|r| r.get(b))
                    .copied()
                    .unwrap_or(false);
                if !read {
                    cutsq_full[a * nt + b] = -1.0;
                }
            }
        }
    }
    // a type none of whose pairs the full list holds has an empty row there (no stencil walk)
    let full_row_empty: Vec<bool> = (0..nt)
        .map(|a| full_only && cutsq_full[a * nt..(a + 1) * nt].iter().all(|&c| c < 0.0))
        .collect();
    // The pruning bound of an atom of each type: a candidate j of i in a bin whose
    // coordinates along the axes lie in the slabs [a, b] (`Bins::slab`) has, component by
    // component, |fl(xi − xj)| ≥ g = (a − xi, 0 or xi − b), IEEE rounding being monotone;
    // so its rsq as the candidate test computes it (((dx·dx + dy·dy) + dz·dz), no fused
    // operations) is at least ((gx·gx + gy·gy) + gz·gz), and a row or bin whose bound
    // exceeds the largest cutoff² of i's row holds only rejected candidates. The bound is
    // widened by a relative 1e-12 besides; no pruning (+∞) where a position is not finite
    // (a NaN distance is kept) or a cutoff is NaN.
    let reach_sq = |table: &[f64]| -> Vec<f64> {
        (0..nt)
            .map(|a| {
                let row = &table[a * nt..(a + 1) * nt];
                if !prune || !bins.finite || row.iter().any(|c| c.is_nan()) {
                    return f64::INFINITY;
                }
                let m = row.iter().fold(f64::NEG_INFINITY, |m, &c| m.max(c));
                if m > 0.0 {
                    m * (1.0 + 1e-12)
                } else {
                    m
                }
            })
            .collect()
    };
    let (lim_half, lim_full) = (reach_sq(&cutsq_flat), reach_sq(&cutsq_full));
    // per type, the bins its rows walk (`bins::TypeViews`: a view without the types a row
    // rejects, where they are at least a quarter of the atoms)
    let views = TypeViews::new(&bins, atoms, nt, [&cutsq_flat, &cutsq_full]);
    let view = |ti: usize, full: bool| views.get(&bins, ti, full);
    let has_excl = !p.exclude_groups.is_empty()
        || !p.exclude_mol_intra.is_empty()
        || !p.exclude_mol_inter.is_empty();

    // candidate test shared by half and full lists (i's position and cutoff row given);
    // returns the stored index or None
    let accept = |b: &Bins, i: usize, xi: &V3, row: &[f64], j: usize, k: usize| -> Option<u32> {
        // the type first: an excluded type pair (wall-wall) never needs j's position
        let cut = row[b.ts[k] as usize];
        if cut < 0.0 {
            return None;
        }
        let sx = &b.sx;
        let d = [xi[0] - sx[0][k], xi[1] - sx[1][k], xi[2] - sx[2][k]];
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if rsq > cut {
            return None;
        }
        if has_excl && excluded(atoms, p, i, j) {
            return None;
        }
        let mut level = 0u32;
        if any_special && !atoms.special[i].is_empty() {
            let tj_tag = atoms.tag[j];
            let ns = atoms.nspecial[i];
            if let Some(pos) = atoms.special[i].iter().position(|&t| t == tj_tag) {
                let lv = if pos < ns[0] {
                    1
                } else if pos < ns[1] {
                    2
                } else {
                    3
                };
                // a far periodic image is not the bonded partner
                let far = (0..3).any(|k| periodic[k] && d[k].abs() > 0.5 * prd[k]);
                if !far {
                    if p.special_lj[lv] == 0.0 && p.special_coul[lv] == 0.0 {
                        return None;
                    }
                    if !(p.special_lj[lv] == 1.0 && p.special_coul[lv] == 1.0) {
                        level = lv as u32;
                    }
                }
            }
        }
        Some(j as u32 | (level << SBBITS))
    };

    // LAMMPS half/bin/newton: in i's own bin, owned j after i or a ghost "above" i;
    // otherwise only bins in the upper half of the stencil
    let same_bin_keep = |i: usize, j: usize| -> bool {
        if j < nlocal {
            j > i
        } else {
            let (xi, xj) = (atoms.x[i], atoms.x[j]);
            xj[2] > xi[2]
                || (xj[2] == xi[2] && (xj[1] > xi[1] || (xj[1] == xi[1] && xj[0] > xi[0])))
        }
    };
    // the special-bond and group/molecule tests only where a deck has them
    let slow = has_excl || any_special;
    // i's candidates in the sorted bins `s0..s1` (one contiguous run of bins along x), in
    // order: `own`, the run holds i's own bin (skip i; in a half list, the same-bin rule)
    let run = |b: &Bins,
               i: usize,
               xi: &V3,
               row: &[f64],
               s0: usize,
               s1: usize,
               own: Own,
               out: &mut Vec<u32>| {
        let ord = &b.order[s0..s1];
        let n = ord.len();
        // the candidates four at a time (`quad_take`): the same pairs in the same order
        let take_at = quad_take(b, xi, row, s0, s1);
        // a run of other bins, in a list without special bonds or exclusions: every
        // candidate within its cutoff is taken, a quad's all at once, in lane order
        // (`LANES`: four written, as many kept; no branch per lane); otherwise lane by
        // lane. Either way a quad adds at most four entries, written straight into the
        // list's spare room.
        let fast = matches!(own, Own::No) && !slow;
        out.reserve(n + 4);
        let len0 = out.len();
        let spare = &mut out.spare_capacity_mut()[..n + 4];
        let mut w = 0;
        let mut k0 = 0;
        while k0 < n {
            // the candidates of the quad at k0 within their cutoffs, by lane
            let take = take_at(k0);
            let base = k0;
            k0 += 4;
            if fast {
                for (l, &q) in LANES[take as usize].iter().enumerate() {
                    spare[w + l].write(ord[base + q as usize]);
                }
                w += take.count_ones() as usize;
                continue;
            }
            let mut bits = take;
            while bits != 0 {
                let k = base + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let ju = ord[k] as usize;
                if let Own::Half = own {
                    if ju == i || !same_bin_keep(i, ju) {
                        continue;
                    }
                }
                let e = if !slow {
                    ju as u32
                } else if let Some(e) = accept(b, i, xi, row, ju, s0 + k) {
                    e
                } else {
                    continue;
                };
                spare[w].write(e);
                w += 1;
            }
        }
        // SAFETY: `spare[..w]` was written in full (each fast quad wrote four entries
        // from the last kept one on and kept at most four of them; the lane-by-lane path
        // wrote each entry it kept)
        unsafe { out.set_len(len0 + w) };
    };
    // the unpruned build: LAMMPS's stencil walk as it was, every candidate pushed
    let run_plain = |b: &Bins,
                     i: usize,
                     xi: &V3,
                     row: &[f64],
                     s0: usize,
                     s1: usize,
                     own: Own,
                     out: &mut Vec<u32>| {
        let ord = &b.order[s0..s1];
        let n = ord.len();
        // the candidates four at a time (`quad_take`): the same pairs in the same order
        let take_at = quad_take(b, xi, row, s0, s1);
        let mut k0 = 0;
        while k0 < n {
            let take = take_at(k0);
            let base = k0;
            k0 += 4;
            let mut bits = take;
            while bits != 0 {
                let k = base + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let ju = ord[k] as usize;
                match own {
                    Own::No => {}
                    Own::Full => {
                        if ju == i {
                            continue;
                        }
                    }
                    Own::Half => {
                        if ju == i || !same_bin_keep(i, ju) {
                            continue;
                        }
                    }
                }
                if !slow {
                    out.push(ju as u32);
                } else if let Some(e) = accept(b, i, xi, row, ju, s0 + k) {
                    out.push(e);
                }
            }
        }
    };
    // i's bin, position, type, cutoff row ((cut + skin)² by j's type) and the stencil's
    // columns along x; `None` for a type whose full row is empty
    let atom_row = |i: usize, full: bool| {
        let c = bins.cell[i];
        let ti = atoms.typ[i];
        if full && full_row_empty[ti] {
            return None;
        }
        let table = if full { &cutsq_full } else { &cutsq_flat };
        let nx = bins.n[0] as isize;
        let (x0, x1) = (
            (c[0] as isize - reach[0]).max(0) as usize,
            (c[0] as isize + reach[0]).min(nx - 1) as usize,
        );
        Some((c, atoms.x[i], ti, &table[ti * nt..(ti + 1) * nt], x0, x1))
    };
    let per_atom_plain = |i: usize, full: bool, out: &mut Vec<u32>| {
        let Some((c, xi, ti, row, x0, x1)) = atom_row(i, full) else {
            return;
        };
        let b = view(ti, full);
        for dz in -reach[2]..=reach[2] {
            let z = c[2] as isize + dz;
            if z < 0 || z >= bins.n[2] as isize {
                continue;
            }
            for dy in -reach[1]..=reach[1] {
                let y = c[1] as isize + dy;
                if y < 0 || y >= bins.n[1] as isize {
                    continue;
                }
                // the half list: only the upper half of the stencil (and i's own bin)
                if !full && (dz < 0 || (dz == 0 && dy < 0)) {
                    continue;
                }
                let base = ((z as usize) * bins.n[1] + y as usize) * bins.n[0];
                let span = |lo: usize, hi: usize| {
                    (b.start[base + lo] as usize, b.start[base + hi + 1] as usize)
                };
                if dz == 0 && dy == 0 {
                    if full {
                        let (s0, s1) = span(x0, x1);
                        run_plain(b, i, &xi, row, s0, s1, Own::Full, out);
                    } else {
                        let (s0, s1) = span(c[0], c[0]);
                        run_plain(b, i, &xi, row, s0, s1, Own::Half, out);
                        if c[0] < x1 {
                            let (s0, s1) = span(c[0] + 1, x1);
                            run_plain(b, i, &xi, row, s0, s1, Own::No, out);
                        }
                    }
                } else {
                    let (s0, s1) = span(x0, x1);
                    run_plain(b, i, &xi, row, s0, s1, Own::No, out);
                }
            }
        }
    };
    let per_atom_pruned = |i: usize, full: bool, out: &mut Vec<u32>| {
        let Some((c, xi, ti, row, x0, x1)) = atom_row(i, full) else {
            return;
        };
        let b = view(ti, full);
        // pruning (see `reach_sq`): i's distance along axis d to the slab of bin index k
        let lim = if full { lim_full[ti] } else { lim_half[ti] };
        // the squared gaps to the stencil's columns along x and y, once per atom (up to
        // `GAPS` each: no pruning with a finer user bin size)
        const GAPS: usize = 16;
        let (y0, y1) = (
            (c[1] as isize - reach[1]).max(0) as usize,
            (c[1] as isize + reach[1]).min(bins.n[1] as isize - 1) as usize,
        );
        let pruning = lim < f64::INFINITY && x1 - x0 < GAPS && y1 - y0 < GAPS;
        // (a − v when v < a, v − b when v > b, else 0; +∞ for an empty slab)
        #[inline(always)]
        fn gap2(slab: &[(f64, f64)], k: usize, v: f64) -> f64 {
            let (a, b) = slab[k];
            let g = (a - v).max(v - b).max(0.0);
            g * g
        }
        let xa = x0;
        let mut gx2 = [0.0f64; GAPS];
        let mut gy2 = [0.0f64; GAPS];
        if pruning {
            for k in x0..=x1 {
                gx2[k - x0] = gap2(&bins.slab[0], k, xi[0]);
            }
            for k in y0..=y1 {
                gy2[k - y0] = gap2(&bins.slab[1], k, xi[1]);
            }
        }
        for dz in -reach[2]..=reach[2] {
            let z = c[2] as isize + dz;
            if z < 0 || z >= bins.n[2] as isize {
                continue;
            }
            let gz2 = if pruning {
                gap2(&bins.slab[2], z as usize, xi[2])
            } else {
                0.0
            };
            for dy in -reach[1]..=reach[1] {
                let y = c[1] as isize + dy;
                if y < 0 || y >= bins.n[1] as isize {
                    continue;
                }
                // the half list: only the upper half of the stencil (and i's own bin)
                if !full && (dz < 0 || (dz == 0 && dy < 0)) {
                    continue;
                }
                // the row's bins within reach: the row left out, or trimmed at its ends
                let (mut x0, mut x1) = (x0, x1);
                if pruning {
                    let gy2 = gy2[y as usize - y0];
                    if gy2 + gz2 > lim {
                        continue;
                    }
                    // the bins out of reach at each end (i's own column is within reach: i
                    // lies in its slabs, a gap of 0), counted without branches
                    let out_of_reach = |k: usize| (gx2[k - xa] + gy2) + gz2 > lim;
                    let (a, b) = (x0, x1);
                    for k in a..c[0] {
                        x0 += (out_of_reach(k) & (x0 == k)) as usize;
                    }
                    for k in (c[0] + 1..=b).rev() {
                        x1 -= (out_of_reach(k) & (x1 == k)) as usize;
                    }
                }
                let base = ((z as usize) * bins.n[1] + y as usize) * bins.n[0];
                let span = |lo: usize, hi: usize| {
                    (b.start[base + lo] as usize, b.start[base + hi + 1] as usize)
                };
                if dz == 0 && dy == 0 {
                    if full {
                        // the row without i: the candidates before it and after it
                        let (s0, s1) = span(x0, x1);
                        // (i is not in a view that leaves its type out: the whole run)
                        match b.pos[i] {
                            u32::MAX => run(b, i, &xi, row, s0, s1, Own::No, out),
                            at => {
                                let at = at as usize;
                                run(b, i, &xi, row, s0, at, Own::No, out);
                                run(b, i, &xi, row, at + 1, s1, Own::No, out);
                            }
                        }
                    } else {
                        let (s0, s1) = span(c[0], c[0]);
                        run(b, i, &xi, row, s0, s1, Own::Half, out);
                        if c[0] < x1 {
                            let (s0, s1) = span(c[0] + 1, x1);
                            run(b, i, &xi, row, s0, s1, Own::No, out);
                        }
                    }
                } else {
                    let (s0, s1) = span(x0, x1);
                    run(b, i, &xi, row, s0, s1, Own::No, out);
                }
            }
        }
    };

    // the half-from-full ownership, asked of a candidate of i's full stencil: the same rule
    let halffull_keep = same_bin_keep;
    // `Half`: binned half list; `Full`; `HalfFull`: the half-from-full pairs, straight from
    // the full stencil (no full list kept)
    #[derive(Clone, Copy, PartialEq)]
    enum Kind {
        Half,
        Full,
        HalfFull,
    }
    let make = |kind: Kind| -> CmdResult<NeighList> {
        let chunk = 512;
        let full = kind != Kind::Half;
        let parts: Vec<(Vec<usize>, Vec<u32>)> = (0..nlocal.div_ceil(chunk))
            .into_par_iter()
            .map(|c| {
                let (a, b) = (c * chunk, ((c + 1) * chunk).min(nlocal));
                let mut counts = Vec::with_capacity(b - a);
                let mut v = Vec::new();
                for i in a..b {
                    let before = v.len();
                    if prune {
                        per_atom_pruned(i, full, &mut v);
                    } else {
                        per_atom_plain(i, full, &mut v);
                    }
                    if kind == Kind::HalfFull {
                        let mut w = before;
                        for r in before..v.len() {
                            let e = v[r];
                            v[w] = e;
                            w += halffull_keep(i, (e & NEIGHMASK) as usize) as usize;
                        }
                        v.truncate(w);
                    }
                    counts.push(v.len() - before);
                }
                (counts, v)
            })
            .collect();
        let mut list = NeighList {
            full: kind == Kind::Full,
            nall: atoms.nall(),
            skip_type: Vec::new(),
            offsets: Vec::with_capacity(nlocal + 1),
            neigh: Vec::new(),
            near: Vec::new(),
        };
        list.offsets.push(0);
        let total: usize = parts.iter().map(|p| p.1.len()).sum();
        if u32::try_from(total).is_err() {
            return Err(CmdError::new(format!(
                "neighbor list of {total} entries: more than the 2^32 one list can hold \
                 (fewer atoms per run, a smaller cutoff or skin)"
            )));
        }
        for (counts, _) in &parts {
            for &c in counts {
                let last = *list.offsets.last().unwrap_or(&0);
                list.offsets.push(last + c as u32);
            }
        }
        concat_into(&mut list.neigh, &parts, total);
        Ok(list)
    };

    match (p.want_full, p.halffull) {
        // LAMMPS builds the half list from the full one (halffull/newton) when a full list
        // exists: owned j with j > i, or a ghost j "above" i (z, then y, then x). Pair
        // ownership then differs from the binned half list, which matters for the setup vest.
        (true, true) => {
            let full = make(Kind::Full)?;
            let half = half_from_full(atoms, &full);
            Ok((half, Some(full)))
        }
        // a full list for an opt gather (soft) beside a binned half list
        (true, false) => Ok((make(Kind::Half)?, Some(make(Kind::Full)?))),
        (false, true) => Ok((make(Kind::HalfFull)?, None)),
        (false, false) => Ok((make(Kind::Half)?, None)),
    }
}

/// The half list LAMMPS derives from a full list (npair_halffull_newton), in the full list's order.
/// `neigh` = the parts' entries one after another (the parts copied on threads when large).
fn concat_into(neigh: &mut Vec<u32>, parts: &[(Vec<usize>, Vec<u32>)], total: usize) {
    neigh.clear();
    if total < (1 << 16) || rayon::current_num_threads() == 1 {
        neigh.reserve(total);
        for (_, v) in parts {
            neigh.extend_from_slice(v);
        }
        return;
    }
    neigh.reserve(total);
    let mut dst: Vec<&mut [std::mem::MaybeUninit<u32>]> = Vec::with_capacity(parts.len());
    let mut rest = &mut neigh.spare_capacity_mut()[..total];
    for (_, v) in parts {
        let (a, b) = rest.split_at_mut(v.len());
        dst.push(a);
        rest = b;
    }
    dst.into_par_iter()
        .zip(parts.par_iter())
        .for_each(|(d, (_, v))| {
            for (d, &s) in d.iter_mut().zip(v) {
                d.write(s);
            }
        });
    // SAFETY: the first `total` elements were all written above (the parts' lengths sum
    // to `total`, and each wrote its own slice in full)
    unsafe { neigh.set_len(total) };
}

fn half_from_full(atoms: &Atoms, full: &NeighList) -> NeighList {
    let nlocal = atoms.nlocal;
    let mut out = NeighList {
        full: false,
        nall: full.nall,
        skip_type: Vec::new(),
        offsets: Vec::with_capacity(full.offsets.len()),
        neigh: Vec::with_capacity(full.neigh.len() / 2 + 1),
        near: Vec::new(),
    };
    out.offsets.push(0);
    for i in 0..full.inum() {
        let xi = atoms.x[i];
        for &jw in full.of(i) {
            let j = (jw & NEIGHMASK) as usize;
            let keep = if j < nlocal {
                j > i
            } else {
                let xj = atoms.x[j];
                xj[2] > xi[2]
                    || (xj[2] == xi[2] && (xj[1] > xi[1] || (xj[1] == xi[1] && xj[0] > xi[0])))
            };
            if keep {
                out.neigh.push(jw);
            }
        }
        out.offsets.push(out.neigh.len() as u32);
    }
    out
}

/// Group and molecule exclusions (type exclusions are folded into the cutoff table).
fn excluded(atoms: &Atoms, p: &BuildParams, i: usize, j: usize) -> bool {
    let (mi, mj) = (atoms.mask[i], atoms.mask[j]);
    for &(a, b) in p.exclude_groups {
        if (mi & a != 0 && mj & b != 0) || (mi & b != 0 && mj & a != 0) {
            return true;
        }
    }
    for &g in p.exclude_mol_intra {
        if mi & g != 0 && mj & g != 0 && atoms.molecule[i] == atoms.molecule[j] {
            return true;
        }
    }
    for &g in p.exclude_mol_inter {
        if mi & g != 0 && mj & g != 0 && atoms.molecule[i] != atoms.molecule[j] {
            return true;
        }
    }
    false
}

/// Whether the largest squared displacement `moved_sq` is beyond half of `skin` (LAMMPS
/// Neighbor::check_distance's trigger).
pub fn moved_beyond(moved_sq: f64, skin: f64) -> bool {
    moved_sq > 0.25 * skin * skin
}

/// The largest squared displacement of an owned atom from `xhold` (infinite when the atoms
/// are not those of `xhold`). Each block's largest is a branch-free (vectorized) max; large
/// systems split over threads. A NaN displacement counts as none (the lost-atom and
/// non-finite checks catch it).
pub fn max_moved_sq(atoms: &Atoms, xhold: &[V3], nthreads: usize) -> f64 {
    if xhold.len() != atoms.nlocal {
        return f64::INFINITY;
    }
    let most = |x: &[V3], h: &[V3]| {
        let mut m = 0.0f64;
        for (x, h) in x.iter().zip(h) {
            let d = [x[0] - h[0], x[1] - h[1], x[2] - h[2]];
            let dsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            m = if dsq > m { dsq } else { m };
        }
        m
    };
    let x = &atoms.x[..atoms.nlocal];
    if nthreads <= 1 || x.len() < 65_536 {
        return most(x, xhold);
    }
    let c = x.len().div_ceil(nthreads);
    x.par_chunks(c)
        .zip(xhold.par_chunks(c))
        .map(|(xb, hb)| most(xb, hb))
        .reduce(|| 0.0, f64::max)
}

#[cfg(test)]
#[path = "neighbor_tests.rs"]
mod tests;
