//! The opt loop strategy (`-sf opt`): every pair once, from the half list (newton on, as
//! LAMMPS's own loops), four neighbours of a row at a time (`f64x4` lanes), j's side scattered.
//!
//! Same bits on any thread count: the rows are cut into chunks of consecutive atoms (sized
//! by the row count, whatever the thread count), and the chunks are coloured greedily, in order, so
//! that no two chunks of one colour write the same atom (a chunk writes its rows' atoms and
//! their neighbours; the test is exact, atom by atom). Every atom receives its chunks' terms
//! in colour order: a chunk waits only for the earlier chunks that write one of its atoms (a
//! dependency graph, no barrier between colours), each chunk's rows run in ascending order,
//! so what an atom receives, and in which order, depends only on the neighbour list, never on
//! the threads.
//! Atoms in spatial order (`atom_modify sort`, a lattice's creation order) give few colours
//! and many chunks per colour.
//!
//! The per-pair formulas are the styles' own (`sph_*::*_pair`), evaluated lane-wise.

use super::api::PairTally;
use super::dag::{Dag, OutPtr};
use super::gather::{
    live_lanes, lucy_quads_in, quad_js, quad_pos, uniform_rows_into, OptCall, Pack, PackTerm, Quad,
    RowI,
};
use super::real::{f64x4, hsum};
use super::sph_coeffs::{PairParam, PairTable};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{NeighList, NEIGHMASK};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};
use std::sync::Mutex;
use wide::f64x2;

/// What one pair (four lanes of pairs) adds to its two atoms.
pub struct SymOut {
    /// The force on i; j gets −f.
    pub f: [f64x4; 3],
    pub drho_i: f64x4,
    pub drho_j: f64x4,
    pub desph_i: f64x4,
    pub desph_j: f64x4,
}

/// Rows per chunk: from the row count alone (never the thread count), at most `MAX_CHUNKS`
/// chunks of at least `MIN_CHUNK` rows. Large chunks keep the neighbour data a chunk reads
/// in cache while its rows reuse it; small ones shorten the dependency graph's critical path
/// where a row's neighbours reach far in atom index (measured on 2 threads against 512 / 64:
/// shock tube 3-D pair −16 %, heat conduction 3-D −27 %, dam break −11 %, water collapse
/// unchanged; 1 thread unchanged).
const MIN_CHUNK: usize = 256;
const MAX_CHUNKS: usize = 128;

/// The chunk colouring of the last neighbour build and the still rows' walks. The rows' sums
/// go straight into the atoms' f, drho and desph (owned + ghosts), which hold +0.0 on entry
/// (`sym_rows`): no scatter buffer, no merge pass.
#[derive(Default)]
pub struct Sym {
    /// (build id, list entries, rows) of the list the colouring was made for
    key: Option<(u64, usize, usize)>,
    /// row ranges of the chunks, grouped by colour (chunk order within a colour)
    chunks: Vec<(u32, u32)>,
    /// colours used (for the log and tests; the chunks left when 64 colours are used up
    /// count as one more, ordered by the dependency graph alone)
    pub colours: usize,
    /// The order each atom's writers keep, as a dependency graph over `chunks`: chunk d
    /// waits for every chunk listed before it that writes one of its atoms (`succ[soff[c]..
    /// soff[c + 1]]` are those waiting for c; `npred[d]` how many d waits for). Run in any
    /// order the graph allows, every atom still receives its chunks' terms in `chunks`
    /// order (the colours' order), so the bits are those of the colour-by-colour passes,
    /// without a barrier between colours: a colour of one or two chunks no longer idles the
    /// other threads.
    soff: Vec<u32>,
    succ: Vec<u32>,
    npred: Vec<u32>,
    /// per chunk, predecessors not yet done in the current `run_passes` (kept between calls)
    left: Vec<AtomicU32>,
    /// `sym_rows` on atoms whose f, drho or desph did not hold +0.0 (a later hybrid
    /// sub-style, a fix's pre_force): what they held, per atom the five values the loop adds
    /// to (f, drho, desph), put back under the sums afterwards
    saved: Vec<[f64; 5]>,
    /// Still atoms (`PairEnv::still`) as of the last check, by kind (`MOVING`, ...), and for
    /// each still row with both still and moving neighbours its moving ones, in list order:
    /// what a step that may leave out still-still pairs walks. Those sub-rows lie one after
    /// another in row order, each as its length and then its entries; `mchunk[c]` is where
    /// the first one of the rows from `c * size` on starts (each chunk walks its rows in
    /// order, so it finds its rows' sub-rows one after another).
    still: Vec<u8>,
    /// (list key, row order) the still rows were listed for
    still_key: Option<((u64, usize, usize), u64)>,
    mchunk: Vec<u32>,
    moving: Vec<u32>,
    /// rows per chunk of the colouring (the chunks start at multiples of it)
    size: usize,
    /// per-step scratch kept between steps: the rows' uniform parameters, per-chunk virials
    uniform: Vec<Option<PairParam>>,
    parts: Vec<[f64; 6]>,
    /// a density sum's results (`OptLoop::scalar`), apart from `de`, which stays zero
    /// between `sym_rows` calls
    sums: Vec<f64>,
}

/// Kinds of atoms in `Sym::still`: not still; still, whose row walks its whole near part
/// (every near neighbour moves, or no row); still with no moving near neighbour (nothing
/// to walk); still with both (a sub-row of the moving ones).
const MOVING: u8 = 0;
const STILL_ALL: u8 = 1;
const STILL_NONE: u8 = 2;
const STILL_SUB: u8 = 3;

/// The arrays the chunks of one colour share: they write disjoint atoms (module docs).
#[derive(Clone, Copy)]
struct Shared {
    f: *mut [f64; 3],
    drho: *mut f64,
    desph: *mut f64,
}
// SAFETY: concurrent users write disjoint elements (the colouring), never the same one.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

/// A density sum's buffer, shared as `Shared`.
#[derive(Clone, Copy)]
struct Sums(*mut f64);
// SAFETY: as `Shared`
unsafe impl Sync for Sums {}
unsafe impl Send for Sums {}

impl Sym {
    pub fn bytes(&self) -> usize {
        self.chunks.capacity() * 8
            + self.saved.capacity() * 40
            + self.sums.capacity() * 8
            + (self.soff.capacity() + self.succ.capacity() + self.npred.capacity()) * 4
            + self.left.capacity() * 4
            + self.still.capacity()
            + (self.mchunk.capacity() + self.moving.capacity()) * 4
            + self.parts.capacity() * 48
    }

    /// Mark the still atoms (in no group of `moving`, vest exactly zero) and, when they
    /// changed or the list did, list each still row's neighbours that are not still.
    fn refresh_still(&mut self, atoms: &Atoms, list: &NeighList, moving: u32, order: u64) {
        let key = self.key.map(|k| (k, order));
        let nall = atoms.nall();
        let (mask, vest) = (&atoms.mask, &atoms.vest);
        let is_still = |k: usize| mask[k] & moving == 0 && vest[k] == [0.0; 3];
        let was = |k: usize| self.still[k] != MOVING;
        let same = self.still.len() == nall
            && self.still_key == key
            && if nall >= crate::engine::system::PAR_ATOMS && rayon::current_num_threads() > 1 {
                (0..nall).into_par_iter().all(|k| was(k) == is_still(k))
            } else {
                (0..nall).all(|k| was(k) == is_still(k))
            };
        if same {
            return;
        }
        self.still.clear();
        self.still
            .extend((0..nall).map(|k| if is_still(k) { STILL_ALL } else { MOVING }));
        self.still_key = key;
        let inum = list.inum();
        self.mchunk.clear();
        self.moving.clear();
        for i in 0..inum {
            if i % self.size == 0 {
                self.mchunk.push(self.moving.len() as u32);
            }
            if self.still[i] == MOVING {
                continue;
            }
            let js = list.near_of(i);
            let still = &self.still;
            let nmove = js
                .iter()
                .filter(|&&jw| still[(jw & NEIGHMASK) as usize] == MOVING)
                .count();
            let kind = if nmove == 0 {
                STILL_NONE
            } else if nmove < js.len() {
                self.moving.push(nmove as u32);
                self.moving.extend(
                    js.iter()
                        .filter(|&&jw| still[(jw & NEIGHMASK) as usize] == MOVING),
                );
                STILL_SUB
            } else {
                STILL_ALL
            };
            self.still[i] = kind;
        }
        self.moving.shrink_to_fit();
    }

    /// Run `chunk` on every chunk (one thread: in `chunks` order; more: as the dependency
    /// graph allows) and return the chunks' results in the fixed order of `chunks`.
    fn run_passes<'p>(
        &self,
        parts: &'p mut Vec<[f64; 6]>,
        chunk: impl Fn(&(u32, u32)) -> [f64; 6] + Sync,
    ) -> &'p [[f64; 6]] {
        parts.clear();
        let n = self.chunks.len();
        if rayon::current_num_threads() <= 1 || n <= 1 {
            parts.extend(self.chunks.iter().map(&chunk));
            return parts;
        }
        parts.resize(n, [0.0; 6]);
        for (l, &k) in self.left.iter().zip(&self.npred) {
            l.store(k, Ordering::Relaxed);
        }
        let dag = Dag {
            chunks: &self.chunks,
            soff: &self.soff,
            succ: &self.succ,
            left: &self.left,
            ready: Mutex::new(
                (0..n as u32)
                    .filter(|&c| self.npred[c as usize] == 0)
                    .collect(),
            ),
            done: AtomicUsize::new(0),
            out: OutPtr(parts.as_mut_ptr()),
            chunk: &chunk,
        };
        // one worker per thread, each taking ready chunks until all are done, from the
        // stretch of rows of the thread it runs on (`Dag::work`)
        let rows = self.chunks.iter().map(|c| c.1).max().unwrap_or(0) as usize;
        rayon::scope(|sc| {
            let nt = rayon::current_num_threads();
            for _ in 0..nt {
                let d = &dag;
                sc.spawn(move |_| {
                    let w = rayon::current_thread_index().unwrap_or(0).min(nt - 1);
                    let (lo, hi) = crate::engine::system::stretch::bounds(rows, w, nt);
                    d.work(n, (lo as u32, hi as u32))
                });
            }
        });
        parts
    }

    /// Colour the chunks of `list` unless the colouring is of this list already.
    fn colour(&mut self, build_id: u64, list: &NeighList, nall: usize) {
        let key = (build_id, list.total(), list.inum());
        if self.key != Some(key) {
            self.build(list, nall);
            self.key = Some(key);
        }
    }

    /// Colour the chunks of `list` (over `nall` atoms). Checks the invariant the opt loops'
    /// unchecked reads rely on: every entry of the list is below `nall`.
    fn build(&mut self, list: &NeighList, nall: usize) {
        assert!(list.nall <= nall, "neighbour list longer than the atoms");
        let inum = list.inum();
        let size = inum.div_ceil(MAX_CHUNKS).max(MIN_CHUNK);
        self.size = size;
        let nchunk = inum.div_ceil(size);
        // per chunk, the atoms it writes (its rows and their neighbours), each once (in the
        // order first met): found for every chunk at once (on all threads), so that the
        // colouring and the graph, which go chunk after chunk, visit each atom of a chunk once
        // instead of every list entry (in 2-D a chunk's rows hold about six entries per atom
        // they write). `mark[k] == c`: atom k is in chunk c's list already.
        let writes = |mark: &mut Vec<u32>, c: usize| {
            let (a, b) = (c * size, ((c + 1) * size).min(inum));
            let (lo, hi) = (list.offsets[a] as usize, list.offsets[b] as usize);
            let mut w: Vec<u32> = Vec::with_capacity((b - a) * 3);
            let mut top = 0u32;
            let mut add = |k: u32| {
                top = top.max(k);
                // an index past the atoms is caught below, before any loop reads it
                if let Some(m) = mark.get_mut(k as usize) {
                    if *m != c as u32 {
                        *m = c as u32;
                        w.push(k);
                    }
                }
            };
            (a as u32..b as u32).for_each(&mut add);
            list.neigh[lo..hi]
                .iter()
                .for_each(|&jw| add(jw & NEIGHMASK));
            (w, top)
        };
        let fresh = || vec![u32::MAX; nall];
        let touched: Vec<(Vec<u32>, u32)> = if rayon::current_num_threads() > 1
            && list.total() >= crate::engine::system::PAR_ATOMS
        {
            (0..nchunk)
                .into_par_iter()
                .map_init(fresh, writes)
                .collect()
        } else {
            let mut mark = fresh();
            (0..nchunk).map(|c| writes(&mut mark, c)).collect()
        };
        // the invariant the opt loops' unchecked reads rely on: every entry is below nall
        assert!(
            touched.iter().all(|&(_, top)| (top as usize) < list.nall),
            "neighbour list index out of range"
        );
        let touched: Vec<Vec<u32>> = touched.into_iter().map(|(w, _)| w).collect();
        // per atom: the colours of the chunks that write it (scratch of this build only)
        let mut seen = vec![0u64; nall];
        let mut colour = vec![64u8; nchunk];
        for (c, w) in touched.iter().enumerate() {
            let used = w.iter().fold(0u64, |u, &k| u | seen[k as usize]);
            if used == u64::MAX {
                continue; // colour 64: the sequential pass
            }
            let k = (!used).trailing_zeros();
            colour[c] = k as u8;
            let bit = 1u64 << k;
            for &k in w {
                seen[k as usize] |= bit;
            }
        }
        self.chunks.clear();
        self.colours = 0;
        let mut order = Vec::with_capacity(nchunk);
        for k in 0..=64u8 {
            let start = self.chunks.len();
            for c in (0..nchunk).filter(|&c| colour[c] == k) {
                let (a, b) = (c * size, ((c + 1) * size).min(inum));
                self.chunks.push((a as u32, b as u32));
                order.push(c);
            }
            self.colours += usize::from(self.chunks.len() > start);
        }
        drop(seen);
        self.build_graph(&touched, &order, nall);
    }

    /// The dependency graph of `chunks` (see `succ`): for every atom, each chunk that writes
    /// it waits for the one before it in `chunks` order that does. `order[d]` is the chunk
    /// (by row position) at `chunks[d]`, `touched[c]` the atoms chunk c writes, each once.
    fn build_graph(&mut self, touched: &[Vec<u32>], order: &[usize], nall: usize) {
        const NONE: u32 = u32::MAX;
        let mut last = vec![NONE; nall];
        let mut edges: Vec<(u32, u32)> = Vec::new();
        for (d, &c) in order.iter().enumerate() {
            let d = d as u32;
            for &k in &touched[c] {
                let p = last[k as usize];
                if p != NONE {
                    edges.push((p, d));
                }
                last[k as usize] = d;
            }
        }
        edges.sort_unstable();
        edges.dedup();
        let n = self.chunks.len();
        self.soff.clear();
        self.soff.resize(n + 1, 0);
        self.npred.clear();
        self.npred.resize(n, 0);
        for &(p, c) in &edges {
            self.soff[p as usize + 1] += 1;
            self.npred[c as usize] += 1;
        }
        for c in 0..n {
            self.soff[c + 1] += self.soff[c];
        }
        self.succ.clear();
        self.succ.extend(edges.iter().map(|&(_, c)| c));
        self.left.clear();
        self.left.resize_with(n, || AtomicU32::new(0));
    }
}

/// One opt style's loop state: the packed per-atom data, the colouring and the still rows' walks.
#[derive(Default)]
pub struct OptLoop {
    pack: Pack,
    sym: Sym,
}

impl OptLoop {
    pub fn bytes(&self) -> usize {
        self.pack.bytes() + self.sym.bytes()
    }
    /// Pack the atoms with `term(atoms, k)` as each atom's style term (P/ρ², esph, ...) and run
    /// `sym_rows` over `list`.
    pub fn run<const D3: bool, const V: bool, const F: bool, K>(
        &mut self,
        c: OptCall,
        t: &PairTable,
        term: impl PackTerm,
        kernel: K,
    ) -> PairTally
    where
        K: Fn(&RowI, &Quad) -> SymOut + Sync,
    {
        let a: &Atoms = c.atoms;
        self.pack.fill(a, &term);
        sym_rows::<D3, V, F, K>(
            &mut self.sym,
            (c.build, c.order),
            c.atoms,
            c.list,
            &self.pack,
            t,
            (c.still, c.moving, c.cleared),
            kernel,
        )
    }
}

impl OptLoop {
    /// One scalar per atom summed over the pairs of `list`, every pair once, for both atoms
    /// (`sph/rhosum`): `row_kernel(it)` is asked once per row (i's type `it`: what the row's
    /// pairs share is read there, not per quad) and gives the row's `kernel(jt, rsq)`, the
    /// lanes' (term of i, term of j), zero outside the pair's cutoff. Returns the sums of
    /// owned atoms and ghosts (the caller takes the ghosts' to their owners); each atom's
    /// terms come in one fixed order, so the bits do not depend on the thread count.
    pub fn scalar<K, R>(
        &mut self,
        build_id: u64,
        atoms: &Atoms,
        list: &NeighList,
        row_kernel: K,
    ) -> &mut [f64]
    where
        K: Fn(usize) -> R + Sync,
        R: Fn([usize; 4], f64x4) -> (f64x4, f64x4),
    {
        let (pack, sym) = (&mut self.pack, &mut self.sym);
        pack.fill_positions(atoms);
        let nall = atoms.nall();
        assert!(list.nall <= nall && pack.pk.len() == nall);
        sym.colour(build_id, list, nall);
        sym.sums.clear();
        sym.sums.resize(nall, 0.0);
        let shared = Sums(sym.sums.as_mut_ptr());
        let (pk, typ) = (&pack.pk[..nall], &atoms.typ[..nall]);
        let zero = f64x4::splat(0.0);
        let row_of = |i: usize| {
            let sh = shared;
            let js = list.near_of(i);
            if js.is_empty() {
                return;
            }
            let it = typ[i];
            let xi = pk[i].a;
            let xi4 = [
                f64x4::splat(xi[0]),
                f64x4::splat(xi[1]),
                f64x4::splat(xi[2]),
            ];
            let kernel = row_kernel(it);
            let mut acc = zero;
            let mut k = 0;
            while k < js.len() {
                // SAFETY: k < js.len(); every entry is below nall = pk.len() = typ.len()
                // (checked when the chunks were coloured for this list: `Sym::build`)
                let (j, r) = unsafe { quad_js(js, k) };
                let (_, rsq, _, jt) = unsafe { quad_pos(pk, typ, &xi4, &j) };
                let (mut si, mut sj) = kernel(jt, rsq);
                if r < 4 {
                    // padding lanes repeat the row's last entry: zero them
                    let live = live_lanes(r);
                    si *= live;
                    sj *= live;
                }
                acc += si;
                let sj = sj.to_array();
                for m in 0..4 {
                    // SAFETY: j < nall (clamped) = the buffer's length; no other chunk of this
                    // colour writes j (the colouring, module docs)
                    unsafe { *sh.0.add(j[m]) += sj[m] };
                }
                k += 4;
            }
            // SAFETY: no other chunk of this colour writes i
            unsafe { *sh.0.add(i) += hsum(acc) };
        };
        let chunk = |&(r0, r1): &(u32, u32)| {
            for i in r0 as usize..r1 as usize {
                row_of(i);
            }
            [0.0; 6]
        };
        let mut parts = std::mem::take(&mut sym.parts);
        sym.run_passes(&mut parts, chunk);
        sym.parts = parts;
        &mut sym.sums
    }
}

/// i-side lane accumulators of one row.
#[derive(Clone, Copy)]
struct SymAcc {
    f: [f64x4; 3],
    drho: f64x4,
    desph: f64x4,
    w: [f64x4; 6],
}

/// What every row of one `sym_rows` call reads.
struct RowCtx<'a, K> {
    sh: Shared,
    pack: &'a Pack,
    /// the atoms' types
    typ: &'a [usize],
    t: &'a PairTable,
    list: &'a NeighList,
    /// walk the moving sub-rows of still rows (`PairEnv::still`)
    skip: bool,
    still: &'a [u8],
    moving: &'a [u32],
    kernel: &'a K,
}

/// One row of `sym_rows`: `U`, every j type has i's pair parameters `up`; `M`, every atom
/// has the mass `um`. Adds i's sums and j's shares into the atoms' f, drho, desph, the virial into
/// `w` when `V`.
#[inline(never)]
fn sym_row<const D3: bool, const V: bool, const F: bool, const U: bool, const M: bool, K>(
    c: &RowCtx<K>,
    i: usize,
    up: PairParam,
    um: f64,
    w: &mut [f64; 6],
    at: &mut usize,
) where
    K: Fn(&RowI, &Quad) -> SymOut + Sync,
{
    let (sh, pack) = (c.sh, c.pack);
    let pa = pack.pk[i];
    let s = f64x4::splat;
    let it = c.typ[i];
    let row = RowI {
        i,
        it,
        rho: s(pa.a[3]),
        term: s(pa.b[3]),
        mass: s(if M { um } else { pack.mass[i] }),
        v: [s(pa.b[0]), s(pa.b[1]), s(pa.b[2])],
        run: std::cell::Cell::new(pa.b[3]),
    };
    let z = s(0.0);
    let mut acc = SymAcc {
        f: [z; 3],
        drho: z,
        desph: z,
        w: [z; 6],
    };
    // `at`: where the chunk's next moving sub-row starts
    let js = match c.skip.then(|| c.still[i]) {
        Some(STILL_NONE) => return,
        Some(STILL_SUB) => {
            let (s, n) = (*at + 1, c.moving[*at] as usize);
            *at = s + n;
            &c.moving[s..s + n]
        }
        _ => c.list.near_of(i),
    };
    if js.is_empty() {
        return;
    }
    let kernel = c.kernel;
    lucy_quads_in::<D3, U, M>(i, js, (pack, c.typ), c.t, up, um, |q| {
        let o = kernel(&row, q);
        // 2-D: z is zero in every term (d_z = 0), so the z lanes are neither summed nor
        // scattered
        if F {
            acc.f[0] += o.f[0];
            acc.f[1] += o.f[1];
            if D3 {
                acc.f[2] += o.f[2];
            }
            acc.drho += o.drho_i;
        }
        acc.desph += o.desph_i;
        if V && F {
            let (d, f) = (&q.d, &o.f);
            acc.w[0] += d[0] * f[0];
            acc.w[1] += d[1] * f[1];
            // LAMMPS fdotr: xy = x·fy, xz = x·fz, yz = y·fz
            acc.w[3] += d[0] * f[1];
            if D3 {
                acc.w[2] += d[2] * f[2];
                acc.w[4] += d[0] * f[2];
                acc.w[5] += d[1] * f[2];
            }
        }
        let dej = o.desph_j.to_array();
        if !F {
            for k in 0..4 {
                // SAFETY: as below
                unsafe { *sh.desph.add(q.j[k]) += dej[k] };
            }
            return;
        }
        // j's side per neighbour, into the atoms' arrays: (fx, fy) −= one two-lane vector,
        // then fz (3-D), drho −= −drho_j and desph −= −desph_j (the same bits as adding)
        let cols = f64x4::transpose([o.f[0], o.f[1], o.f[2], -o.drho_j]);
        for k in 0..4 {
            let c = cols[k].to_array();
            // SAFETY: j < nall (lucy_quads_in clamps to the pack, which is nall long, as are
            // the atoms' arrays); no other chunk of this colour writes j (module docs).
            // Padding lanes repeat a real j with zero terms, written one after another.
            unsafe {
                let j = q.j[k];
                let p = sh.f.add(j).cast::<[f64; 2]>();
                *p = (f64x2::from(*p) - f64x2::from([c[0], c[1]])).to_array();
                if D3 {
                    (*sh.f.add(j))[2] -= c[2];
                }
                *sh.drho.add(j) -= c[3];
                *sh.desph.add(j) += dej[k];
            }
        }
    });
    // SAFETY: no other chunk of this colour writes i: no concurrent writer.
    unsafe {
        if F {
            let p = &mut *sh.f.add(i);
            p[0] += hsum(acc.f[0]);
            p[1] += hsum(acc.f[1]);
            if D3 {
                p[2] += hsum(acc.f[2]);
            }
            *sh.drho.add(i) += hsum(acc.drho);
        }
        *sh.desph.add(i) += hsum(acc.desph);
    }
    if V {
        for m in 0..6 {
            w[m] += hsum(acc.w[m]);
        }
    }
}

/// The rows of a Lucy-kernel SPH style, each pair once: `kernel(row, quad)` gives what four
/// pairs add to i and to j. `pack` was filled by the caller with the style's per-atom term.
/// Adds into f, drho, desph (ghosts too: reverse comm takes them to their owners) and returns
/// the virial when `V` (d⊗F of every pair, summed chunk by chunk in a fixed order). `F`: the
/// kernel has forces or density terms (false: only desph, e.g. heat conduction, whose f and
/// drho lanes are zero and are neither summed nor scattered).
pub fn sym_rows<const D3: bool, const V: bool, const F: bool, K>(
    sym: &mut Sym,
    (build_id, order): (u64, u64),
    atoms: &mut Atoms,
    list: &NeighList,
    pack: &Pack,
    t: &PairTable,
    (still, moving, cleared): (Option<u32>, Option<u32>, bool),
    kernel: K,
) -> PairTally
where
    K: Fn(&RowI, &Quad) -> SymOut + Sync,
{
    t.check_types(atoms);
    let nall = atoms.nall();
    assert!(list.nall <= nall && pack.pk.len() == nall);
    assert!(atoms.f.len() >= nall && atoms.drho.len() >= nall && atoms.desph.len() >= nall);
    sym.colour(build_id, list, nall);
    // a step whose still-still pair forces nobody reads (`PairEnv::still`): those pairs add
    // nothing else (their vest are zero, so every drho and desph term vanishes) and are left
    // out; the kernel must keep that promise (`skips_still` styles only)
    // (listed from the first step of a run with such steps: what they walk is counted then)
    if let Some(moving) = still.or(moving) {
        sym.refresh_still(atoms, list, moving, order);
    }
    let skip = still.is_some();
    // The sums go straight into f, drho and desph, each atom's terms in the order the
    // scatter buffers took them, from +0.0: the same bits as summing into zeroed buffers and
    // adding those to arrays that held +0.0 (x + 0.0 = x for every sum from +0.0, which is
    // never −0.0). Arrays that hold anything else (`cleared` false and a value not +0.0)
    // are saved and zeroed, and put back under the sums afterwards (saved + sum, the
    // buffers' order).
    let restore = !cleared && !fields_zero::<D3, F>(atoms, nall);
    if restore {
        save_fields::<D3, F>(atoms, nall, &mut sym.saved);
    }
    let mut uniform = std::mem::take(&mut sym.uniform);
    uniform_rows_into(t, &mut uniform);
    let mut parts = std::mem::take(&mut sym.parts);
    let shared = Shared {
        f: atoms.f.as_mut_ptr(),
        drho: atoms.drho.as_mut_ptr(),
        desph: atoms.desph.as_mut_ptr(),
    };
    let ctx = RowCtx {
        sh: shared,
        pack,
        typ: &atoms.typ[..nall],
        t,
        list,
        skip,
        still: &sym.still,
        moving: &sym.moving,
        kernel: &kernel,
    };
    let um = pack.uniform_mass;
    let row_of = |i: usize, w: &mut [f64; 6], at: &mut usize| {
        // the row's walk specialised on its uniformity (one instantiation each, with the
        // kernel inlined into its own copy of the walk)
        let up = uniform[ctx.typ[i]];
        let d = PairParam::default();
        match (up, um) {
            (Some(p), Some(m)) => sym_row::<D3, V, F, true, true, K>(&ctx, i, p, m, w, at),
            (Some(p), None) => sym_row::<D3, V, F, true, false, K>(&ctx, i, p, 0.0, w, at),
            (None, Some(m)) => sym_row::<D3, V, F, false, true, K>(&ctx, i, d, m, w, at),
            (None, None) => sym_row::<D3, V, F, false, false, K>(&ctx, i, d, 0.0, w, at),
        }
    };
    let (mchunk, size) = (&sym.mchunk, sym.size.max(1));
    let chunk = |&(r0, r1): &(u32, u32)| {
        let mut w = [0.0; 6];
        let mut at = if skip {
            mchunk[r0 as usize / size] as usize
        } else {
            0
        };
        for i in r0 as usize..r1 as usize {
            row_of(i, &mut w, &mut at);
        }
        w
    };
    let mut virial = [0.0; 6];
    for w in sym.run_passes(&mut parts, chunk) {
        for m in 0..6 {
            virial[m] += w[m];
        }
    }
    sym.parts = parts;
    sym.uniform = uniform;
    if restore {
        restore_fields::<D3, F>(atoms, nall, &sym.saved);
    }
    PairTally {
        evdwl: 0.0,
        virial: Some(virial),
    }
}

/// Whether every value `sym_rows` adds to (f's x and y, z in 3-D, drho when `F`; desph)
/// holds +0.0 in the first `nall` atoms (stops at the first that does not).
fn fields_zero<const D3: bool, const F: bool>(atoms: &Atoms, nall: usize) -> bool {
    let z = |v: f64| v.to_bits() == 0;
    let de = atoms.desph[..nall].iter().all(|&v| z(v));
    if !F || !de {
        return de;
    }
    atoms.drho[..nall].iter().all(|&v| z(v))
        && atoms.f[..nall]
            .iter()
            .all(|f| z(f[0]) && z(f[1]) && (!D3 || z(f[2])))
}

/// Save what `sym_rows` adds to (`fields_zero`) into `saved` and zero it.
fn save_fields<const D3: bool, const F: bool>(
    atoms: &mut Atoms,
    nall: usize,
    saved: &mut Vec<[f64; 5]>,
) {
    saved.clear();
    saved.resize(nall, [0.0; 5]);
    for (k, s) in saved.iter_mut().enumerate() {
        if F {
            let f = &mut atoms.f[k];
            s[0] = std::mem::take(&mut f[0]);
            s[1] = std::mem::take(&mut f[1]);
            if D3 {
                s[2] = std::mem::take(&mut f[2]);
            }
            s[3] = std::mem::take(&mut atoms.drho[k]);
        }
        s[4] = std::mem::take(&mut atoms.desph[k]);
    }
}

/// Put the saved values back under the sums: saved + sum, each atom's (the order in which
/// the scatter buffers were added to the atoms' arrays, saved value first).
#[allow(clippy::assign_op_pattern)]
fn restore_fields<const D3: bool, const F: bool>(
    atoms: &mut Atoms,
    nall: usize,
    saved: &[[f64; 5]],
) {
    for (k, s) in saved[..nall].iter().enumerate() {
        if F {
            let f = &mut atoms.f[k];
            f[0] = s[0] + f[0];
            f[1] = s[1] + f[1];
            if D3 {
                f[2] = s[2] + f[2];
            }
            atoms.drho[k] = s[3] + atoms.drho[k];
        }
        atoms.desph[k] = s[4] + atoms.desph[k];
    }
}
