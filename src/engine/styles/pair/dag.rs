//! The dependency-graph run of `Sym::run_passes`: one worker per thread takes ready chunks
//! (those whose predecessors, the earlier-coloured chunks writing one of their atoms, are
//! done) until all are, so that every atom receives its chunks' terms in colour order on any
//! thread count.

use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};
use std::sync::Mutex;

/// The chunk results' buffer, one slot per chunk, each written by its chunk only.
#[derive(Clone, Copy)]
pub(super) struct OutPtr(pub(super) *mut [f64; 6]);
// SAFETY: each chunk writes its own slot (`Dag::run`), read after the scope ends.
unsafe impl Sync for OutPtr {}
unsafe impl Send for OutPtr {}

/// One run of `Sym::run_passes` over the dependency graph.
pub(super) struct Dag<'a, F> {
    pub(super) chunks: &'a [(u32, u32)],
    pub(super) soff: &'a [u32],
    pub(super) succ: &'a [u32],
    /// predecessors not yet done, per chunk
    pub(super) left: &'a [AtomicU32],
    /// chunks whose predecessors are all done
    pub(super) ready: Mutex<Vec<u32>>,
    pub(super) done: AtomicUsize,
    pub(super) out: OutPtr,
    pub(super) chunk: &'a F,
}

impl<F: Fn(&(u32, u32)) -> [f64; 6] + Sync> Dag<'_, F> {
    /// Take ready chunks and run them until all `n` are done; a finished chunk makes ready
    /// each chunk whose last predecessor it was. The counters' acquire-release order (and
    /// the queue's lock) make every predecessor's writes visible to the chunk that follows.
    /// A worker keeps to its own stretch of rows, `[lo, hi)`: it takes the ready chunk of
    /// its stretch that starts nearest after the rows it ran last (from `lo` on), and only
    /// when none of its stretch is ready the nearest other one. So each thread sweeps its
    /// own atoms, both colours of them, and the cache lines of one thread's rows (their f,
    /// drho, desph, and the packed data read with them) stay in its core's cache: only the
    /// chunks at a stretch's ends share atoms with another thread. (Taking the nearest chunk
    /// in colour order instead made the two threads sweep alternate chunks of the same rows,
    /// every chunk's lines crossing between the cores; with 220 ns from core to core, as
    /// this machine's vCPUs measured at times, 2 threads were no faster than one.)
    pub(super) fn work(&self, n: usize, (lo, hi): (u32, u32)) {
        let mut idle = 0u32;
        let mut at = lo;
        while self.done.load(Ordering::Acquire) < n {
            let next = {
                let mut q = self.ready.lock().unwrap_or_else(|e| e.into_inner());
                let best = q
                    .iter()
                    .enumerate()
                    .min_by_key(|&(_, &c)| {
                        let r = self.chunks[c as usize].0;
                        (r < lo || r >= hi, r < at, r.abs_diff(at))
                    })
                    .map(|(k, _)| k);
                best.map(|k| q.swap_remove(k))
            };
            let Some(c) = next else {
                idle = idle.saturating_add(1);
                if idle > 64 {
                    std::thread::yield_now();
                } else {
                    std::hint::spin_loop();
                }
                continue;
            };
            idle = 0;
            let c = c as usize;
            at = self.chunks[c].1;
            let w = (self.chunk)(&self.chunks[c]);
            // SAFETY: slot c is this chunk's alone; the buffer outlives the workers
            unsafe { *self.out.0.add(c) = w };
            // the queue's lock only when a successor became ready (no allocation per chunk)
            let mut q = None;
            for &d in &self.succ[self.soff[c] as usize..self.soff[c + 1] as usize] {
                if self.left[d as usize].fetch_sub(1, Ordering::AcqRel) == 1 {
                    q.get_or_insert_with(|| self.ready.lock().unwrap_or_else(|e| e.into_inner()))
                        .push(d);
                }
            }
            drop(q);
            self.done.fetch_add(1, Ordering::AcqRel);
        }
    }
}
