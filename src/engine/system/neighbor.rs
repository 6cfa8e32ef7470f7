//! Neighbor lists: cell binning with a skin, half lists (each pair once, newton on) and full
//! lists, per-type-pair cutoffs, special-bond exclusion, `neigh_modify exclude`, and the
//! rebuild decision of LAMMPS's `Neighbor::decide()` (every / delay / check / once).

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::domain::Domain;
use crate::engine::system::memory::alloc_guard;
use rayon::prelude::*;
use wide::f64x4;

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

/// Atoms sorted by bin (a counting sort): bin b holds `order[start[b]..start[b + 1]]`, in
/// increasing atom index as LAMMPS's bin lists are; positions and types are copied into the
/// same order so a stencil sweep reads contiguous memory.
struct Bins {
    inv: V3,
    n: [usize; 3],
    start: Vec<u32>,
    order: Vec<u32>,
    /// the atoms' positions in bin order, by component (the candidate test reads four at a time)
    sx: [Vec<f64>; 3],
    ts: Vec<u32>,
    cell: Vec<[usize; 3]>,
}

/// Bins as LAMMPS's NBinStandard lays them out: `nbin = int(prd / binsize)` bins over the box,
/// each prd/nbin wide, extended by whole bins for ghosts (coord2bin), so that pair ownership in
/// the half list (same bin: the later owned atom or the ghost "above"; otherwise the upper half
/// of the stencil) is the same as in a 1-rank LAMMPS run.
fn bin_atoms(atoms: &Atoms, domain: &Domain, binsize: f64, dim2: bool) -> CmdResult<Bins> {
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
            c[d] = if x[d] >= hi[d] {
                ((x[d] - hi[d]) * inv[d]) as i64 + nb[d]
            } else if x[d] >= lo[d] {
                (((x[d] - lo[d]) * inv[d]) as i64).min(nb[d] - 1)
            } else {
                ((x[d] - lo[d]) * inv[d]) as i64 - 1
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
        n[d] = ((cmax[d] - cmin[d] + 1) as usize).min(1 << 12);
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
            c[d] = ((q[d] - cmin[d]).max(0) as usize).min(n[d] - 1);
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
    for (i, &b) in bin_of.iter().enumerate() {
        let k = &mut fill[b as usize];
        order[*k as usize] = i as u32;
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
    Ok(Bins {
        inv,
        n,
        start,
        order,
        sx,
        ts,
        cell,
    })
}

/// Which candidates of a run of bins need the self and same-bin tests.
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
    let nlocal = atoms.nlocal;
    let dim2 = domain.dimension == 2;
    let binsize = if p.binsize_user > 0.0 {
        p.binsize_user
    } else {
        (0.5 * p.cutneighmax).max(1e-300)
    };
    let bins = bin_atoms(atoms, domain, binsize, dim2)?;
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
    let has_excl = !p.exclude_groups.is_empty()
        || !p.exclude_mol_intra.is_empty()
        || !p.exclude_mol_inter.is_empty();

    // candidate test shared by half and full lists (i's position and cutoff row given);
    // returns the stored index or None
    let accept = |i: usize, xi: &V3, row: &[f64], j: usize, k: usize| -> Option<u32> {
        // the type first: an excluded type pair (wall-wall) never needs j's position
        let cut = row[bins.ts[k] as usize];
        if cut < 0.0 {
            return None;
        }
        let sx = &bins.sx;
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
    let run =
        |i: usize, xi: &V3, row: &[f64], s0: usize, s1: usize, own: Own, out: &mut Vec<u32>| {
            let ord = &bins.order[s0..s1];
            let n = ord.len();
            // the candidates four at a time: the same rsq, lane by lane, as one at a time
            // (((dx·dx + dy·dy) + dz·dz), compared as `rsq > cut`: rejected, so a NaN
            // distance is kept), so the list holds the same pairs in the same order; the
            // last quad reads into the padding or the next bins, its extra lanes masked out
            let (ts, [sx, sy, sz]) = (
                &bins.ts[s0..s1 + 4],
                [
                    &bins.sx[0][s0..s1 + 4],
                    &bins.sx[1][s0..s1 + 4],
                    &bins.sx[2][s0..s1 + 4],
                ],
            );
            let xi4 = [0, 1, 2].map(|d| f64x4::splat(xi[d]));
            let cut_of = |k: usize| row[ts[k] as usize];
            let mut k0 = 0;
            while k0 < n {
                let take = {
                    let at = |v: &[f64]| f64x4::from([v[k0], v[k0 + 1], v[k0 + 2], v[k0 + 3]]);
                    let d = [xi4[0] - at(sx), xi4[1] - at(sy), xi4[2] - at(sz)];
                    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    let cut =
                        f64x4::from([cut_of(k0), cut_of(k0 + 1), cut_of(k0 + 2), cut_of(k0 + 3)]);
                    // an excluded type pair has cut −1: never accepted
                    let m = !rsq.simd_gt(cut).to_bitmask() & 0xf;
                    if n - k0 < 4 {
                        m & ((1 << (n - k0)) - 1)
                    } else {
                        m
                    }
                };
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
                    } else if let Some(e) = accept(i, xi, row, ju, s0 + k) {
                        out.push(e);
                    }
                }
            }
        };
    let per_atom = |i: usize, full: bool, out: &mut Vec<u32>| {
        let c = bins.cell[i];
        let xi = atoms.x[i];
        let ti = atoms.typ[i];
        let table = if full { &cutsq_full } else { &cutsq_flat };
        if full && full_row_empty[ti] {
            return;
        }
        let row = &table[ti * nt..(ti + 1) * nt];
        let nx = bins.n[0] as isize;
        let (x0, x1) = (
            (c[0] as isize - reach[0]).max(0) as usize,
            (c[0] as isize + reach[0]).min(nx - 1) as usize,
        );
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
                let span = |a: usize, b: usize| {
                    (
                        bins.start[base + a] as usize,
                        bins.start[base + b + 1] as usize,
                    )
                };
                if dz == 0 && dy == 0 {
                    if full {
                        let (s0, s1) = span(x0, x1);
                        run(i, &xi, row, s0, s1, Own::Full, out);
                    } else {
                        let (s0, s1) = span(c[0], c[0]);
                        run(i, &xi, row, s0, s1, Own::Half, out);
                        if c[0] < x1 {
                            let (s0, s1) = span(c[0] + 1, x1);
                            run(i, &xi, row, s0, s1, Own::No, out);
                        }
                    }
                } else {
                    let (s0, s1) = span(x0, x1);
                    run(i, &xi, row, s0, s1, Own::No, out);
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
                    per_atom(i, full, &mut v);
                    if kind == Kind::HalfFull {
                        let mut w = before;
                        for r in before..v.len() {
                            if halffull_keep(i, (v[r] & NEIGHMASK) as usize) {
                                v[w] = v[r];
                                w += 1;
                            }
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

/// Whether any owned atom moved more than half the skin since the last build.
pub fn moved_too_far(atoms: &Atoms, xhold: &[V3], skin: f64, nthreads: usize) -> bool {
    let trigger = 0.25 * skin * skin;
    if xhold.len() != atoms.nlocal {
        return true;
    }
    // in blocks: each block's largest displacement is a branch-free (vectorized) max, and the
    // scan stops after the first block with a far mover; large systems split over threads
    let far = |x: &[V3], h: &[V3]| {
        x.chunks(512).zip(h.chunks(512)).any(|(xb, hb)| {
            let mut m = 0.0f64;
            for (x, h) in xb.iter().zip(hb) {
                let d = [x[0] - h[0], x[1] - h[1], x[2] - h[2]];
                let dsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                m = if dsq > m { dsq } else { m };
            }
            m > trigger
        })
    };
    let x = &atoms.x[..atoms.nlocal];
    if nthreads <= 1 || x.len() < 65_536 {
        return far(x, xhold);
    }
    let c = x.len().div_ceil(nthreads);
    x.par_chunks(c)
        .zip(xhold.par_chunks(c))
        .any(|(xb, hb)| far(xb, hb))
}
