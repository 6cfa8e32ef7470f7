//! The compressed neighbour list (`NeighList`): its rows, the hybrid sub-lists filtered by
//! type pair, and the opt engine's near/far split of each row (`partition_inside`).

use crate::engine::system::atoms::V3;
use rayon::prelude::*;

/// Special level stored in the two top bits of a neighbor index (LAMMPS SBBITS).
pub const SBBITS: u32 = 30;
pub const NEIGHMASK: u32 = (1 << SBBITS) - 1;

#[inline]
pub fn sbmask(j: u32) -> usize {
    (j >> SBBITS) as usize
}

/// Compressed list: neighbors of owned atom i are `neigh[offsets[i]..offsets[i+1]]`.
#[derive(Debug, Clone, Default)]
pub struct NeighList {
    pub full: bool,
    /// Types whose atoms this (skip) list leaves out entirely (empty: none).
    pub skip_type: Vec<bool>,
    /// u32: 4 bytes per row (a list of more than 2³² entries is refused when built)
    pub offsets: Vec<u32>,
    pub neigh: Vec<u32>,
    /// Number of atoms (owned + ghost) the list was built over: every neighbor index is below it.
    pub nall: usize,
    /// `-sf opt` (`partition_inside`): per row, how many of its first entries the opt loops
    /// walk (the rest lie provably outside every cutoff); empty: every row whole.
    pub near: Vec<u32>,
}

impl NeighList {
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neigh[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
    /// The entries of row i that may lie inside their cutoffs: the row's near part when the
    /// list is partitioned (`partition_inside`), the whole row otherwise. Only loops that
    /// read no pair beyond the force cutoff may walk this (the opt loops).
    #[inline]
    pub fn near_of(&self, i: usize) -> &[u32] {
        let a = self.offsets[i] as usize;
        match self.near.get(i) {
            Some(&n) => &self.neigh[a..a + n as usize],
            None => &self.neigh[a..self.offsets[i + 1] as usize],
        }
    }
    pub fn inum(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
    pub fn total(&self) -> usize {
        self.neigh.len()
    }
    /// Keep only pairs whose type pair passes `keep` (hybrid sub-lists, LAMMPS skip lists).
    /// The predicates are asked once per type (pair) and read from a table per pair.
    pub fn filtered(
        &self,
        typ: &[usize],
        keep: &dyn Fn(usize, usize) -> bool,
        keep_i: &dyn Fn(usize) -> bool,
    ) -> NeighList {
        let nt = typ[..self.nall.min(typ.len())]
            .iter()
            .copied()
            .max()
            .unwrap_or(0)
            + 1;
        let mut pair_ok = vec![false; nt * nt];
        for a in 0..nt {
            for b in 0..nt {
                pair_ok[a * nt + b] = keep(a, b);
            }
        }
        let i_ok: Vec<bool> = (0..nt).map(keep_i).collect();
        // rows in fixed blocks, filtered on all threads and joined in order (the same list
        // on any thread count): each block's kept entries, its rows' ends within them and
        // the near parts' lengths
        const ROWS: usize = 2048;
        let inum = self.inum();
        let block = |p: usize| {
            let rows = p * ROWS..((p + 1) * ROWS).min(inum);
            let mut neigh: Vec<u32> = Vec::new();
            let mut ends = Vec::with_capacity(rows.len());
            let mut near = Vec::new();
            for i in rows {
                let ti = typ[i];
                if i_ok[ti] {
                    let row = &pair_ok[ti * nt..(ti + 1) * nt];
                    let keep = |j: &&u32| row[typ[(**j & NEIGHMASK) as usize]];
                    let all = self.of(i);
                    // the near part keeps its place: the kept entries of it come first
                    if let Some(&n) = self.near.get(i) {
                        let before = neigh.len();
                        neigh.extend(all[..n as usize].iter().filter(keep));
                        near.push((neigh.len() - before) as u32);
                        neigh.extend(all[n as usize..].iter().filter(keep));
                    } else {
                        neigh.extend(all.iter().filter(keep));
                    }
                } else if !self.near.is_empty() {
                    near.push(0);
                }
                ends.push(neigh.len());
            }
            (neigh, ends, near)
        };
        let nblock = inum.div_ceil(ROWS);
        let blocks: Vec<(Vec<u32>, Vec<usize>, Vec<u32>)> =
            if nblock > 1 && rayon::current_num_threads() > 1 {
                (0..nblock).into_par_iter().map(block).collect()
            } else {
                (0..nblock).map(block).collect()
            };
        let total: usize = blocks.iter().map(|b| b.0.len()).sum();
        let mut out = NeighList {
            full: self.full,
            nall: self.nall,
            skip_type: Vec::new(),
            offsets: Vec::with_capacity(inum + 1),
            neigh: Vec::with_capacity(total),
            near: Vec::with_capacity(self.near.len()),
        };
        out.offsets.push(0);
        for (neigh, ends, near) in blocks {
            let base = out.neigh.len();
            out.neigh.extend_from_slice(&neigh);
            out.offsets.extend(ends.iter().map(|&e| (base + e) as u32));
            out.near.extend_from_slice(&near);
        }
        out.neigh.shrink_to_fit();
        out
    }

    /// `-sf opt`: reorder every row so that its neighbours nearer than `reachsq[ti * nt + tj]`
    /// (1-based types; the pair's force cutoff plus a margin, squared) come first, the rest after
    /// them, each part in its list order (a stable partition), and record the near part's
    /// length (`near`). Until an atom has moved half the margin, no pair of a far part can
    /// come inside its cutoff, so the opt loops walk only the near parts (`near_of`): four
    /// entries at a time, lanes filled with pairs that count. Each row's order depends only
    /// on the row and the positions, never on the thread count.
    pub fn partition_inside(&mut self, x: &[V3], typ: &[usize], reachsq: &[f64], nt: usize) {
        assert_eq!(
            reachsq.len(),
            nt * nt,
            "reach table and type count disagree"
        );
        let inum = self.inum();
        let offsets = &self.offsets;
        let row_part = |i: usize, row: &mut [u32], shell: &mut Vec<u32>| -> u32 {
            let xi = x[i];
            let crow = &reachsq[typ[i] * nt..(typ[i] + 1) * nt];
            // branch-free: each entry is written to both parts, and the part it belongs to
            // advances (whether a neighbour is near is a coin toss the branch predictor loses)
            if shell.len() < row.len() {
                shell.resize(row.len(), 0);
            }
            let (mut w, mut s) = (0, 0);
            for r in 0..row.len() {
                let e = row[r];
                let j = (e & NEIGHMASK) as usize;
                let xj = x[j];
                let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let near = usize::from(rsq < crow[typ[j]]);
                row[w] = e;
                shell[s] = e;
                w += near;
                s += 1 - near;
            }
            row[w..].copy_from_slice(&shell[..s]);
            w as u32
        };
        // rows in fixed chunks of the row index (the same partition on any thread count)
        const ROWS: usize = 1024;
        self.near.clear();
        self.near.resize(inum, 0);
        let mut pieces: Vec<(usize, &mut [u32], &mut [u32])> =
            Vec::with_capacity(inum.div_ceil(ROWS));
        let mut rest: &mut [u32] = &mut self.neigh[..offsets[inum] as usize];
        let mut near: &mut [u32] = &mut self.near;
        for c in 0..inum.div_ceil(ROWS) {
            let (a, b) = (c * ROWS, ((c + 1) * ROWS).min(inum));
            let (head, tail) = rest.split_at_mut((offsets[b] - offsets[a]) as usize);
            let (nh, nt) = near.split_at_mut(b - a);
            pieces.push((a, head, nh));
            rest = tail;
            near = nt;
        }
        let run = |(a, piece, near): (usize, &mut [u32], &mut [u32])| {
            let mut shell = Vec::new();
            let base = offsets[a] as usize;
            for (k, n) in near.iter_mut().enumerate() {
                let i = a + k;
                let row = &mut piece[offsets[i] as usize - base..offsets[i + 1] as usize - base];
                *n = row_part(i, row, &mut shell);
            }
        };
        if rayon::current_num_threads() > 1 && pieces.len() > 1 {
            pieces.into_par_iter().for_each(run);
        } else {
            pieces.into_iter().for_each(run);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Atom 0 at the origin with neighbours 1..=5 at distances 0.5, 1.5, 0.9, 2.5, 1.05
    /// (one type, reach 1.1): the near part holds 1, 3, 5 in list order, the far part 2, 4.
    fn row() -> (NeighList, Vec<V3>, Vec<usize>) {
        let x: Vec<V3> = [0.0, 0.5, 1.5, 0.9, 2.5, 1.05]
            .iter()
            .map(|&d| [d, 0.0, 0.0])
            .collect();
        let list = NeighList {
            offsets: vec![0, 5, 5, 5, 5, 5, 5],
            neigh: vec![1, 2, 3, 4, 5 | (1 << SBBITS)],
            nall: 6,
            ..Default::default()
        };
        (list, x, vec![1; 6])
    }

    #[test]
    fn partition_puts_the_near_neighbours_first_in_list_order() {
        let (mut list, x, typ) = row();
        let reachsq = [0.0, 0.0, 0.0, 1.1 * 1.1];
        list.partition_inside(&x, &typ, &reachsq, 2);
        assert_eq!(list.of(0), &[1, 3, 5 | (1 << SBBITS), 2, 4]);
        assert_eq!(list.near_of(0), &[1, 3, 5 | (1 << SBBITS)]);
        assert!(list.near_of(1).is_empty());
        // a filtered (hybrid) list keeps the near part first and its length
        let f = list.filtered(&typ, &|_, _| true, &|_| true);
        assert_eq!(f.near_of(0), list.near_of(0));
        assert_eq!(f.of(0), list.of(0));
        // without near parts every row is walked whole
        list.near.clear();
        assert_eq!(list.near_of(0).len(), 5);
    }
}
