//! Which list each `pair_style hybrid` sub-style reads in LAMMPS 22 Jul 2025, worked out as
//! its Neighbor does (neighbor.cpp `init` / `morph_unique` / `morph_skip` / `sort_requests` /
//! `morph_copy_trim`; observed in lmp's "Neighbor list info" and per-atom forces):
//!
//! - each sub-style's request gets the sub-style's largest cutoff (PairHybrid::init_one, unless
//!   `pair_modify pair NAME neigh/trim no`), plus the skin;
//! - the minimum neighbor cutoff is the smallest of (cut_ij + skin) over the type pairs and of
//!   those request cutoffs; a request keeps its cutoff only when it is larger than that
//!   minimum and the request is not a skip list (its sub-style misses some type pair);
//!   otherwise it is a list of the master cutoff;
//! - a skip list derives from the first non-skip list of the same kind (requests in order of
//!   cutoff) whose cutoff is not smaller, else from a new list of the master cutoff;
//! - a list with its own cutoff is a copy or a trim of another list with a cutoff of its own,
//!   never of one of the master cutoff; a list of the master cutoff may copy an earlier one.
//!
//! A copy, a trim and a skip list hold their parent's pairs in its rows and order (a subset).
//! A list built with its own cutoff C has bins of 0.5 C and a stencil of C, and so may store
//! a pair under the other atom (or the other periodic image) than the master list does. The
//! plan gives each request the cutoff of the build its pairs come from: `None` for the master
//! build (or one laid out like it: a cutoff equal to the master's), `Some(C)` otherwise.

/// One sub-style's neighbor request.
#[derive(Clone, Debug, PartialEq)]
pub struct SubReq {
    /// the sub-style's largest cutoff (no skin), when its list is trimmed to it
    pub cut: Option<f64>,
    /// the type pairs it skips (1-based, i <= j and j <= i); empty: none (not a skip list)
    pub skip: Vec<Vec<bool>>,
    /// a full list (else half)
    pub full: bool,
}

#[derive(Clone, Debug)]
struct Req {
    cut: bool,
    cutoff: f64,
    skip: Vec<Vec<bool>>,
    full: bool,
    copy: Option<usize>,
    skiplist: Option<usize>,
}

impl Req {
    fn eff(&self, cutneighmax: f64) -> f64 {
        if self.cut {
            self.cutoff
        } else {
            cutneighmax
        }
    }
    fn is_skip(&self) -> bool {
        !self.skip.is_empty()
    }
}

/// Neighbor::sort_requests: request indices by increasing cutoff (a selection sort, ties in
/// request order first).
fn sorted(reqs: &[Req], cutneighmax: f64) -> Vec<usize> {
    let n = reqs.len();
    let mut s: Vec<usize> = (0..n).collect();
    for i in 0..n {
        let mut cmin = reqs[s[i]].eff(cutneighmax);
        let mut jmin = i;
        for j in i + 1..n {
            let c = reqs[s[j]].eff(cutneighmax);
            if cmin > c {
                jmin = j;
                cmin = c;
            }
        }
        s.swap(i, jmin);
    }
    s
}

/// The build each request's pairs come from (`None`: the master build; `Some(C)`: a build of
/// its own with cutoff C, skin included). `cutneighmin_types`: the smallest cut_ij + skin over
/// the type pairs with a cutoff (as sqrt(cutsq) + skin); `cutneighmax`: the master cutoff.
pub fn plan(
    reqs: &[SubReq],
    skin: f64,
    cutneighmin_types: f64,
    cutneighmax: f64,
) -> Vec<Option<f64>> {
    let mut cutneighmin = cutneighmin_types;
    for r in reqs {
        if let Some(c) = r.cut {
            cutneighmin = cutneighmin.min(c + skin);
        }
    }
    let mut rq: Vec<Req> = reqs
        .iter()
        .map(|r| Req {
            cut: r.cut.is_some(),
            cutoff: r.cut.unwrap_or(0.0),
            skip: r.skip.clone(),
            full: r.full,
            copy: None,
            skiplist: None,
        })
        .collect();
    // morph_unique
    for r in rq.iter_mut() {
        if r.cut {
            r.cutoff += skin;
            if r.cutoff <= cutneighmin || r.is_skip() {
                r.cut = false;
                r.cutoff = 0.0;
            }
        }
    }
    // morph_skip (positions in the sorted order, from the last; LAMMPS compares a candidate's
    // request index with that position, kept here)
    let mut js = sorted(&rq, cutneighmax);
    let n0 = rq.len();
    for p in (0..n0).rev() {
        let i = js[p];
        if !rq[i].is_skip() {
            continue;
        }
        let mut found = None;
        for &j in js.iter() {
            if j == p || rq[j].is_skip() || rq[j].full != rq[i].full {
                continue;
            }
            if rq[i].eff(cutneighmax) > rq[j].eff(cutneighmax) {
                continue;
            }
            found = Some(j);
            break;
        }
        match found {
            Some(j) => rq[i].skiplist = Some(j),
            None => {
                let mut nrq = rq[i].clone();
                nrq.skip = Vec::new();
                rq.push(nrq);
                rq[i].skiplist = Some(rq.len() - 1);
                js = sorted(&rq, cutneighmax);
            }
        }
    }
    // morph_copy_trim
    let n = rq.len();
    for i in 0..n {
        if rq[i].copy.is_some() {
            continue;
        }
        let mut found = None;
        for &j in js.iter() {
            if j == i || rq[j].copy == Some(i) {
                continue;
            }
            let (ri, rj) = (&rq[i], &rq[j]);
            let icut = ri.eff(cutneighmax);
            if ri.cut && !rj.cut && icut > cutneighmin {
                continue;
            }
            if icut > rj.eff(cutneighmax) {
                continue;
            }
            if !ri.cut && j > i {
                continue;
            }
            if ri.full != rj.full || ri.is_skip() != rj.is_skip() || ri.skip != rj.skip {
                continue;
            }
            found = Some(j);
            break;
        }
        if let Some(j) = found {
            let jp = match rq[j].copy {
                Some(g) if rq[i].cutoff == rq[g].cutoff => g,
                _ => j,
            };
            rq[i].copy = Some(jp);
        }
    }
    let root = |mut i: usize| -> Option<f64> {
        for _ in 0..=rq.len() {
            if let Some(j) = rq[i].copy.or(rq[i].skiplist) {
                i = j;
            } else {
                break;
            }
        }
        let r = &rq[i];
        (r.cut && r.cutoff != cutneighmax).then_some(r.cutoff)
    };
    (0..reqs.len()).map(root).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn req(cut: f64, skip: bool) -> SubReq {
        SubReq {
            cut: Some(cut),
            skip: if skip {
                vec![vec![false, true]]
            } else {
                Vec::new()
            },
            full: false,
        }
    }
    const SKIN: f64 = 0.005;

    // the lmp "Neighbor list info" of each case (hybrid/overlay sph/taitwater/morris
    // sph/heatconduction, skin 0.005, three types)
    #[test]
    fn own_cutoff_above_the_minimum_only() {
        // Tait 0.025 (0.02 on 1-2) on all pairs, heat 0.03 on some: "(1) Tait cut
        // 0.030000000000000002 half/bin, (2) heat skip from (3), (3) neighbor class addition"
        let p = plan(
            &[req(0.025, false), req(0.03, true)],
            SKIN,
            0.02 + SKIN,
            0.03 + SKIN,
        );
        assert_eq!(p, vec![Some(0.025 + SKIN), None]);
        // Tait 0.025 on every pair is the minimum cutoff: "(1) Tait (no cut), (2) heat skip
        // from (1)"
        let p = plan(
            &[req(0.025, false), req(0.03, true)],
            SKIN,
            0.025 + SKIN,
            0.03 + SKIN,
        );
        assert_eq!(p, vec![None, None]);
        // Tait 0.02, heat 0.03 on all pairs: Tait has the smallest request cutoff (master
        // list of its own), heat's equals the master cutoff
        let p = plan(
            &[req(0.02, false), req(0.03, false)],
            SKIN,
            0.03 + SKIN,
            0.03 + SKIN,
        );
        assert_eq!(p, vec![None, None]);
        // neigh/trim no on Tait: no request cutoff, the master list
        let mut t = req(0.025, false);
        t.cut = None;
        let p = plan(&[t, req(0.03, true)], SKIN, 0.02 + SKIN, 0.03 + SKIN);
        assert_eq!(p, vec![None, None]);
    }

    #[test]
    fn trims_chain_to_the_next_larger_own_cutoff() {
        // 0.01 < 0.015 < 0.02 on all pairs, 0.03 on some (master 0.03 + skin): the smallest
        // is the minimum cutoff (master list), the skip list has the master cutoff, 0.02
        // builds its own list and 0.015 trims it
        let reqs = [
            req(0.01, false),
            req(0.02, false),
            req(0.03, true),
            req(0.015, false),
        ];
        let p = plan(&reqs, SKIN, 0.03 + SKIN, 0.03 + SKIN);
        assert_eq!(p, vec![None, Some(0.02 + SKIN), None, Some(0.02 + SKIN)]);
        // with 0.03 on all pairs, its list (the master cutoff) is the parent of the others
        let reqs = [
            req(0.01, false),
            req(0.02, false),
            req(0.03, false),
            req(0.015, false),
        ];
        let p = plan(&reqs, SKIN, 0.03 + SKIN, 0.03 + SKIN);
        assert_eq!(p, vec![None, None, None, None]);
    }
}
