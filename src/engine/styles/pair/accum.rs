//! The threaded pair loop shared by every pair style: owned atoms are split into one
//! contiguous range per thread with equal neighbor counts; each thread adds its pair
//! contributions (to i and, newton on, to j — ghosts included) into its own buffers, which are
//! summed afterwards. Thread 0 works directly in the atoms' arrays.

use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::neighbor::NeighList;
use rayon::prelude::*;
use std::sync::Mutex;

/// Neighbors a batched kernel (`pair_loop_rows`) works on at once: 8 f64 fill one AVX-512
/// register, two AVX2 ones.
pub const LANES: usize = 4;

/// Buffers of the extra threads, kept between calls so the step loop does not allocate.
static POOL: Mutex<Vec<Acc>> = Mutex::new(Vec::new());

/// Bytes held by the extra threads' accumulators (for the log's memory line).
pub fn pool_bytes() -> usize {
    let pool = POOL.lock().unwrap_or_else(|e| e.into_inner());
    pool.iter()
        .map(|a| a.f.capacity() * 24 + (a.drho.capacity() + a.desph.capacity()) * 8)
        .sum::<usize>()
        + terms_bytes()
}

/// Per-thread accumulators of f, drho, desph and energy.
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
    /// Size the buffers to n atoms. They are zero between calls (the summation zeroes what it
    /// adds), so only new entries need it.
    fn prepare(&mut self, n: usize) {
        self.f.resize(n, [0.0; 3]);
        self.drho.resize(n, 0.0);
        self.desph.resize(n, 0.0);
        self.evdwl = 0.0;
        self.cur_i = usize::MAX;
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
/// directly) and j's through `acc.pair_j` or `acc.f`.
pub fn pair_loop_rows<K>(atoms: &mut Atoms, list: &NeighList, nthreads: usize, kernel: K) -> f64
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
    let nthreads = if list.total() < 20_000 {
        1
    } else {
        nthreads.max(1)
    };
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
        if nthreads == 1 {
            run_range((0, list.inum()), &mut main);
            energy = main.evdwl;
        } else {
            energy = rows_threaded(&mut main, &read, list, nthreads, nall, &kernel);
        }
    }
    atoms.f = main.f;
    atoms.drho = main.drho;
    atoms.desph = main.desph;
    energy
}

/// List entries one block of the threaded loop covers (its terms, 88 bytes a pair, stay in
/// the shared cache between the two passes).
const BLOCK: usize = 1 << 16;

/// What each pair of a block adds: to i (f, drho, desph), to j (the same), to the energy.
#[derive(Default)]
struct Terms {
    ti: Vec<[f64; 5]>,
    tj: Vec<[f64; 5]>,
    e: Vec<f64>,
}

/// The two blocks' terms of the threaded loop (one filled while the other is added).
static TERMS: Mutex<Vec<Terms>> = Mutex::new(Vec::new());

/// Bytes of the threaded loop's per-pair terms.
fn terms_bytes() -> usize {
    let t = TERMS.lock().unwrap_or_else(|e| e.into_inner());
    t.iter()
        .map(|t| (t.ti.capacity() + t.tj.capacity()) * 40 + t.e.capacity() * 8)
        .sum()
}

/// The first row in `a..=b` whose entries start at or after `entry`.
fn row_at(list: &NeighList, (a, b): (usize, usize), entry: usize) -> usize {
    a + list.offsets[a..b].partition_point(|&o| o < entry)
}

/// Cut `0..nall` into `n` atom ranges that receive about equal numbers of terms (i's row
/// sums and j's terms, the latter counted on a sample of the list).
fn target_cuts(list: &NeighList, nall: usize, n: usize) -> Vec<usize> {
    const SH: usize = 10;
    const STEP: usize = 8;
    let inum = list.inum();
    let nb = nall.div_ceil(1 << SH).max(1);
    let mut w = vec![0usize; nb];
    for (b, wb) in w.iter_mut().enumerate() {
        let (lo, hi) = ((b << SH).min(inum), ((b + 1) << SH).min(inum));
        *wb += list.offsets[hi] - list.offsets[lo];
    }
    for &jw in list.neigh.iter().step_by(STEP) {
        let j = (jw & crate::engine::system::neighbor::NEIGHMASK) as usize;
        w[(j >> SH).min(nb - 1)] += STEP;
    }
    let total: usize = w.iter().sum::<usize>().max(1);
    let mut cuts = vec![0; n + 1];
    let (mut acc, mut b) = (0, 0);
    for (t, c) in cuts.iter_mut().enumerate().skip(1) {
        let target = total * t / n;
        while b < nb && acc < target {
            acc += w[b];
            b += 1;
        }
        *c = (b << SH).min(nall);
    }
    cuts[n] = nall;
    cuts
}

/// Pass 1 of a block: the terms of rows a..b, pair by pair. Each pair runs alone with i's
/// sums and the energy at zero and j's buffers at zero, so what it leaves there is exactly
/// the term it adds (each pair adds at most one term to each of i's and j's sums). Returns
/// whether any pair had an energy.
fn record<K>(
    list: &NeighList,
    (a, b): (usize, usize),
    read: &Read,
    acc: &mut Acc,
    kernel: &K,
    (ti, tj, e): (&mut [[f64; 5]], &mut [[f64; 5]], &mut [f64]),
) -> bool
where
    K: Fn(usize, &[u32], &Read, &mut Acc) + Sync,
{
    let base = list.offsets[a];
    let mut energy = false;
    for i in a..b {
        let js = list.of(i);
        let o = list.offsets[i] - base;
        for k in 0..js.len() {
            let j = (js[k] & crate::engine::system::neighbor::NEIGHMASK) as usize;
            acc.ai = AccI::default();
            acc.evdwl = 0.0;
            kernel(i, &js[k..k + 1], read, acc);
            let ai = acc.ai;
            ti[o + k] = [ai.f[0], ai.f[1], ai.f[2], ai.drho, ai.desph];
            let fj = std::mem::take(at_mut(&mut acc.f, j));
            let dr = std::mem::take(at_mut(&mut acc.drho, j));
            let de = std::mem::take(at_mut(&mut acc.desph, j));
            tj[o + k] = [fj[0], fj[1], fj[2], dr, de];
            e[o + k] = acc.evdwl;
            energy |= acc.evdwl.to_bits() != 0;
        }
    }
    energy
}

/// Pass 2 of a block (rows a..b): add its terms to the atoms `lo..lo + f.len()` in the
/// serial loop's order: row after row, i's terms one by one onto what i holds when its row
/// starts, j's onto j as its entry comes.
fn apply(
    list: &NeighList,
    (a, b): (usize, usize),
    (ti, tj): (&[[f64; 5]], &[[f64; 5]]),
    lo: usize,
    (f, drho, desph): (&mut [V3], &mut [f64], &mut [f64]),
) {
    let base = list.offsets[a];
    let hi = lo + f.len();
    for i in a..b {
        let js = list.of(i);
        let o = list.offsets[i] - base;
        if (lo..hi).contains(&i) {
            let k = i - lo;
            let mut s = [f[k][0], f[k][1], f[k][2], drho[k], desph[k]];
            for t in &ti[o..o + js.len()] {
                for c in 0..5 {
                    s[c] += t[c];
                }
            }
            f[k] = [s[0], s[1], s[2]];
            drho[k] = s[3];
            desph[k] = s[4];
        }
        for (&jw, t) in js.iter().zip(&tj[o..o + js.len()]) {
            let j = (jw & crate::engine::system::neighbor::NEIGHMASK) as usize;
            if (lo..hi).contains(&j) {
                let k = j - lo;
                for d in 0..3 {
                    f[k][d] += t[d];
                }
                drho[k] += t[3];
                desph[k] += t[4];
            }
        }
    }
}

/// One job of the threaded loop.
enum Job<'a> {
    /// Pass 1 of rows (a, b) with a thread's buffers, into the block's terms.
    Record(
        (usize, usize),
        &'a mut Acc,
        (&'a mut [[f64; 5]], &'a mut [[f64; 5]], &'a mut [f64]),
    ),
    /// Pass 2 of the block's rows (a, b) onto the atoms from `lo`.
    Apply(
        (usize, usize),
        (&'a [[f64; 5]], &'a [[f64; 5]]),
        usize,
        (&'a mut [V3], &'a mut [f64], &'a mut [f64]),
    ),
    /// The block's energies, in list order.
    Energy(&'a [f64], &'a mut f64),
}

/// The threaded loop, with the serial loop's bits: block by block of rows, pass 1 evaluates
/// every pair of the block (rows split between the threads) and keeps its terms; pass 2 adds
/// them (atoms split between the threads, each walking the whole block in list order), so
/// every sum gets its terms in the serial order. The energy is summed in list order too.
/// Pass 2 of one block runs beside pass 1 of the next.
fn rows_threaded<K>(
    main: &mut Acc,
    read: &Read,
    list: &NeighList,
    nt: usize,
    nall: usize,
    kernel: &K,
) -> f64
where
    K: Fn(usize, &[u32], &Read, &mut Acc) + Sync,
{
    let mut accs: Vec<Acc> = {
        let mut pool = POOL.lock().unwrap_or_else(|e| e.into_inner());
        let mut v: Vec<Acc> = Vec::with_capacity(nt);
        while v.len() < nt {
            v.push(pool.pop().unwrap_or_default());
        }
        v
    };
    for acc in &mut accs {
        acc.prepare(nall);
    }
    let mut terms = TERMS.lock().unwrap_or_else(|e| e.into_inner());
    terms.resize_with(2, Terms::default);
    let cuts = target_cuts(list, nall, nt);
    let inum = list.inum();
    let mut blocks = Vec::new();
    let mut r0 = 0;
    while r0 < inum {
        let r1 = row_at(list, (r0, inum), list.offsets[r0] + BLOCK).max(r0 + 1);
        blocks.push((r0, r1));
        r0 = r1;
    }
    let len = |(a, b): (usize, usize)| list.offsets[b] - list.offsets[a];
    let n = blocks.iter().map(|&r| len(r)).max().unwrap_or(0);
    for t in terms.iter_mut() {
        if t.ti.len() < n {
            t.ti.resize(n, [0.0; 5]);
            t.tj.resize(n, [0.0; 5]);
            t.e.resize(n, 0.0);
        }
    }
    let mut energy = 0.0;
    let mut with_energy = false;
    for step in 0..=blocks.len() {
        let (ta, tb) = terms.split_at_mut(1);
        let (fill, done) = if step % 2 == 0 {
            (&mut ta[0], &tb[0])
        } else {
            (&mut tb[0], &ta[0])
        };
        let mut jobs = Vec::with_capacity(2 * nt + 1);
        if let Some(&(r0, r1)) = blocks.get(step) {
            // pass 1 of this block: rows split into nt runs of about equal entries
            let (base, n) = (list.offsets[r0], len((r0, r1)));
            let (mut ti, mut tj, mut e) = (&mut fill.ti[..n], &mut fill.tj[..n], &mut fill.e[..n]);
            let mut a = r0;
            for (t, acc) in accs.iter_mut().enumerate() {
                let b = if t + 1 == nt {
                    r1
                } else {
                    row_at(list, (a, r1), base + n * (t + 1) / nt)
                };
                let m = len((a, b));
                let (ti0, ti1) = std::mem::take(&mut ti).split_at_mut(m);
                let (tj0, tj1) = std::mem::take(&mut tj).split_at_mut(m);
                let (e0, e1) = std::mem::take(&mut e).split_at_mut(m);
                (ti, tj, e) = (ti1, tj1, e1);
                jobs.push(Job::Record((a, b), acc, (ti0, tj0, e0)));
                a = b;
            }
        }
        if let Some(&rows) = step.checked_sub(1).and_then(|s| blocks.get(s)) {
            // pass 2 of the block before: atoms split at `cuts`
            let n = len(rows);
            let (ti, tj, e) = (&done.ti[..n], &done.tj[..n], &done.e[..n]);
            let (mut f, mut dr, mut de) =
                (&mut main.f[..], &mut main.drho[..], &mut main.desph[..]);
            for t in 0..nt {
                let m = cuts[t + 1] - cuts[t];
                let (f0, f1) = std::mem::take(&mut f).split_at_mut(m);
                let (dr0, dr1) = std::mem::take(&mut dr).split_at_mut(m);
                let (de0, de1) = std::mem::take(&mut de).split_at_mut(m);
                (f, dr, de) = (f1, dr1, de1);
                jobs.push(Job::Apply(rows, (ti, tj), cuts[t], (f0, dr0, de0)));
            }
            if with_energy {
                jobs.push(Job::Energy(e, &mut energy));
            }
        }
        with_energy = jobs
            .into_par_iter()
            .with_max_len(1)
            .map(|job| match job {
                Job::Record(rows, acc, out) => record(list, rows, read, acc, kernel, out),
                Job::Apply(rows, t, lo, out) => {
                    apply(list, rows, t, lo, out);
                    false
                }
                Job::Energy(e, sum) => {
                    for &x in e {
                        *sum += x;
                    }
                    false
                }
            })
            .reduce(|| false, |x, y| x || y);
    }
    drop(terms);
    POOL.lock()
        .unwrap_or_else(|e| e.into_inner())
        .append(&mut accs);
    energy
}
