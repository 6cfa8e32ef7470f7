//! The pair loop shared by every exact pair style: LAMMPS's half-list loop, row by row in
//! list order, i's terms summed in registers seeded with what i holds, j's added to j as
//! their entries come.
//!
//! It runs on one thread whatever the thread count: the per-atom sums must get their terms
//! in LAMMPS's order, and the faithful threaded forms tried (per-thread j buffers merged
//! afterwards: other bits; per-pair terms kept and added back in list order by atom ranges:
//! the same bits, but 2-2.5x the serial work, so slower on 2 threads) do not pay.

use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::neighbor::NeighList;

/// Neighbors a batched kernel (`pair_loop_rows`) works on at once: 8 f64 fill one AVX-512
/// register, two AVX2 ones.
pub const LANES: usize = 4;

/// Accumulators of f, drho, desph and energy.
#[derive(Default)]
pub struct Acc {
    pub f: Vec<V3>,
    pub drho: Vec<f64>,
    pub desph: Vec<f64>,
    pub evdwl: f64,
    /// Per-i state a kernel may carry across i's neighbors (sph/lj's accumulating pressure):
    /// the i it belongs to (usize::MAX: none) and two values.
    pub cur_i: usize,
    pub cur: [f64; 2],
    /// Contributions to the current i, kept in registers while its neighbors are visited and
    /// added to f[i], drho[i], desph[i] when its list ends.
    pub ai: AccI,
}

/// i-side accumulators of one atom's neighbor loop.
#[derive(Default, Clone, Copy)]
pub struct AccI {
    pub f: V3,
    pub drho: f64,
    pub desph: f64,
}

impl Acc {
    /// The current i gets +del·fpair (in `ai`), j gets −del·fpair.
    #[inline(always)]
    pub fn central(&mut self, j: usize, del: &V3, fpair: f64) {
        for d in 0..3 {
            self.ai.f[d] += del[d] * fpair;
        }
        let fj = at_mut(&mut self.f, j);
        for d in 0..3 {
            fj[d] -= del[d] * fpair;
        }
    }
    /// The current i gets +fv (in `ai`), j gets −fv (a pair force summed in LAMMPS's order).
    #[inline(always)]
    pub fn force(&mut self, j: usize, fv: &V3) {
        for d in 0..3 {
            self.ai.f[d] += fv[d];
        }
        let fj = at_mut(&mut self.f, j);
        for d in 0..3 {
            fj[d] -= fv[d];
        }
    }
    /// Continuity and energy of an SPH pair: drho_i += m_j v·∇W, drho_j += m_i v·∇W,
    /// desph_i = desph_j += de.
    #[inline(always)]
    pub fn continuity(&mut self, j: usize, imass: f64, jmass: f64, dvdr: f64, wfd: f64, de: f64) {
        self.ai.drho += jmass * dvdr * wfd;
        *at_mut(&mut self.drho, j) += imass * dvdr * wfd;
        self.ai.desph += de;
        *at_mut(&mut self.desph, j) += de;
    }
    /// j's side of one pair: f[j] −= fv, drho[j] += drho, desph[j] += de.
    #[inline(always)]
    pub fn pair_j(&mut self, j: usize, fv: &V3, drho: f64, de: f64) {
        let fj = at_mut(&mut self.f, j);
        for d in 0..3 {
            fj[d] -= fv[d];
        }
        *at_mut(&mut self.drho, j) += drho;
        *at_mut(&mut self.desph, j) += de;
    }
    /// desph[j] −= de (heat conduction's j side).
    #[inline(always)]
    pub fn sub_desph(&mut self, j: usize, de: f64) {
        *at_mut(&mut self.desph, j) -= de;
    }
}

/// Read a per-atom array at an index the caller has proven in range (neighbor indices are
/// below `NeighList::nall`, and `pair_loop` asserts every array it hands out has that length).
#[inline(always)]
pub fn at<T: Copy>(v: &[T], k: usize) -> T {
    debug_assert!(k < v.len());
    // SAFETY: see above; pair_loop checks the lengths before the loop.
    unsafe { *v.get_unchecked(k) }
}

#[inline(always)]
fn at_mut<T>(v: &mut [T], k: usize) -> &mut T {
    debug_assert!(k < v.len());
    // SAFETY: as for `at`; Acc buffers are sized to nall.
    unsafe { v.get_unchecked_mut(k) }
}

/// What kernels read.
pub struct Read<'a> {
    pub x: &'a [V3],
    pub vest: &'a [V3],
    pub rho: &'a [f64],
    pub esph: &'a [f64],
    pub cv: &'a [f64],
    pub typ: &'a [usize],
    pub mass: &'a [f64],
}

impl<'a> Read<'a> {
    /// The per-atom arrays the pair loops read, of `atoms`.
    pub fn of(atoms: &'a Atoms) -> Self {
        Read {
            x: &atoms.x,
            vest: &atoms.vest,
            rho: &atoms.rho,
            esph: &atoms.esph,
            cv: &atoms.cv,
            typ: &atoms.typ,
            mass: &atoms.mass,
        }
    }
}

/// Run `kernel(i, jword, read, acc)` over every (i, j) of `list`. `jword` keeps the special
/// bits; mask with NEIGHMASK for the index. Returns the summed energy.
pub fn pair_loop<K>(atoms: &mut Atoms, list: &NeighList, nthreads: usize, kernel: K) -> f64
where
    K: Fn(usize, u32, &Read, &mut Acc) + Sync,
{
    pair_loop_rows(atoms, list, nthreads, |i, js, read, acc| {
        for &j in js {
            kernel(i, j, read, acc);
        }
    })
}

/// Run `kernel(i, neighbors_of_i, read, acc)` once per owned atom of `list`: for kernels that
/// work on several neighbors at a time (see `Lanes`). The kernel adds i's contributions to
/// `acc.ai` (seeded with what i holds, stored back after its row: never write `acc.f[i]`
/// directly) and j's through `acc.pair_j` or `acc.f`. One thread, whatever `_nthreads` says
/// (see the module's note).
pub fn pair_loop_rows<K>(atoms: &mut Atoms, list: &NeighList, _nthreads: usize, kernel: K) -> f64
where
    K: Fn(usize, &[u32], &Read, &mut Acc) + Sync,
{
    let nall = atoms.nall();
    // the invariant behind `at`: every neighbor index and every array below cover nall atoms
    assert!(
        list.nall <= nall || list.total() == 0,
        "neighbor list built over a different atom set"
    );
    assert!([
        atoms.x.len(),
        atoms.vest.len(),
        atoms.rho.len(),
        atoms.esph.len(),
        atoms.cv.len(),
        atoms.typ.len(),
        atoms.f.len(),
        atoms.drho.len(),
        atoms.desph.len()
    ]
    .iter()
    .all(|&n| n == nall));
    let mut main = Acc {
        f: std::mem::take(&mut atoms.f),
        drho: std::mem::take(&mut atoms.drho),
        desph: std::mem::take(&mut atoms.desph),
        evdwl: 0.0,
        cur_i: usize::MAX,
        cur: [0.0; 2],
        ai: AccI::default(),
    };
    let energy;
    {
        let read = Read::of(atoms);
        let run_range = |(a, b): (usize, usize), acc: &mut Acc| {
            for i in a..b {
                // i's sums start from what i holds (LAMMPS's SPH loops add each pair into
                // f[i] as they go: seeding the registers keeps that rounding) and are stored
                // back after its row
                acc.ai = AccI {
                    f: *at_mut(&mut acc.f, i),
                    drho: *at_mut(&mut acc.drho, i),
                    desph: *at_mut(&mut acc.desph, i),
                };
                kernel(i, list.of(i), &read, acc);
                let ai = acc.ai;
                *at_mut(&mut acc.f, i) = ai.f;
                *at_mut(&mut acc.drho, i) = ai.drho;
                *at_mut(&mut acc.desph, i) = ai.desph;
            }
        };
        run_range((0, list.inum()), &mut main);
        energy = main.evdwl;
    }
    atoms.f = main.f;
    atoms.drho = main.drho;
    atoms.desph = main.desph;
    energy
}
