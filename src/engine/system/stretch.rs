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

/// Run `f(lo, hi)` over the stretches of the owned atoms `0..nlocal` and of the ghosts
/// `nlocal..n`, each part cut into one stretch per worker (worker `w` takes stretch `w` of
/// both: the rows of the owned atoms are the pair loops' stretches), when the pool has
/// several threads and `n` is at least `min`; otherwise `f(0, n)` on the calling thread.
pub fn for_stretches(nlocal: usize, n: usize, min: usize, f: impl Fn(usize, usize) + Sync) {
    let nt = rayon::current_num_threads();
    let nlocal = nlocal.min(n);
    if nt <= 1 || n < min {
        f(0, n);
        return;
    }
    rayon::broadcast(|ctx| {
        let (w, nt) = (ctx.index(), ctx.num_threads());
        let (lo, hi) = bounds(nlocal, w, nt);
        f(lo, hi);
        let (lo, hi) = bounds(n - nlocal, w, nt);
        f(nlocal + lo, nlocal + hi);
    });
}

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
        pool.install(|| {
            for_stretches(6_000, hits.len(), 1, |lo, hi| {
                for h in &hits[lo..hi] {
                    h.fetch_add(1, Ordering::Relaxed);
                }
            })
        });
        assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1));
    }
}
