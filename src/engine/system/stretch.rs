//! Per-thread stretches of atoms: the atoms `0..n` cut into one contiguous stretch per
//! worker thread, stretch `w` run on worker `w` (`rayon::broadcast`).
//!
//! The opt pair loops keep each worker to its stretch of rows (`pair/dag.rs`); a pass that
//! fills per-atom data those rows read (the packed neighbour data) fills each stretch on the
//! worker that reads it most, so that its cache lines are in that core's cache already
//! instead of crossing from the other core (on this VM a line took about 220 ns from one
//! vCPU to the other at times). Which thread runs a stretch never changes the bits: every
//! value written depends on its atom alone.

/// The atoms `[lo, hi)` of `n` that worker `w` of `nt` takes.
pub fn bounds(n: usize, w: usize, nt: usize) -> (usize, usize) {
    (w * n / nt, (w + 1) * n / nt)
}

/// Run `f(lo, &mut s[lo..hi])` over the stretches of the owned atoms `0..nlocal` and of the
/// ghosts `nlocal..s.len()`, each part cut into one stretch per worker (worker `w` takes
/// stretch `w` of both: the rows of the owned atoms are the pair loops' stretches), when the
/// pool has several threads and `s` holds at least `min` atoms; otherwise `f(0, s)` on the
/// calling thread.
pub fn for_stretches<T: Send>(
    nlocal: usize,
    s: &mut [T],
    min: usize,
    f: impl Fn(usize, &mut [T]) + Sync,
) {
    let (n, nt) = (s.len(), rayon::current_num_threads());
    if nt <= 1 || n < min {
        f(0, s);
        return;
    }
    let nlocal = nlocal.min(n);
    let base = Base(s.as_mut_ptr());
    rayon::broadcast(|ctx| {
        let (w, nt) = (ctx.index(), ctx.num_threads());
        let (a, b) = bounds(nlocal, w, nt);
        let (c, d) = bounds(n - nlocal, w, nt);
        for (lo, hi) in [(a, b), (nlocal + c, nlocal + d)] {
            let p = &base;
            // SAFETY: the stretches of distinct workers are disjoint and lie within s, which
            // the broadcast (it returns when every worker is done) borrows mutably throughout
            f(lo, unsafe {
                std::slice::from_raw_parts_mut(p.0.add(lo), hi - lo)
            });
        }
    });
}

/// `for_stretches`'s slice, shared by the workers, each writing its own stretch.
struct Base<T>(*mut T);
// SAFETY: each worker writes its own stretch only (`for_stretches`)
unsafe impl<T: Send> Sync for Base<T> {}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn stretches_cover_every_atom_once() {
        for nt in 1..6 {
            let mut next = 0;
            for w in 0..nt {
                let (lo, hi) = bounds(1000, w, nt);
                assert_eq!(lo, next);
                next = hi;
            }
            assert_eq!(next, 1000);
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let hits: Vec<AtomicUsize> = (0..10_000).map(|_| AtomicUsize::new(0)).collect();
        let mut at = vec![usize::MAX; hits.len()];
        pool.install(|| {
            for_stretches(6_000, &mut at, 1, |lo, s| {
                for (k, a) in s.iter_mut().enumerate() {
                    hits[lo + k].fetch_add(1, Ordering::Relaxed);
                    *a = lo + k;
                }
            })
        });
        assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1));
        assert!(at.iter().enumerate().all(|(k, &a)| a == k));
    }
}
