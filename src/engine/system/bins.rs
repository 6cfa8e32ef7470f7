//! Atoms binned for the neighbor build as LAMMPS's NBinStandard bins them (`neighbor::build`).

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::domain::Domain;
use crate::engine::system::memory::alloc_guard;
use rayon::prelude::*;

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
