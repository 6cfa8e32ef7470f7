//! Tests of the neighbor build (`neighbor.rs`).

use super::*;
use crate::engine::system::atoms::NewAtom;

/// xorshift64*: the configurations of a seed, on any machine
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

struct Case {
    atoms: Atoms,
    domain: Domain,
    cutneighsq: Vec<Vec<f64>>,
    cutneighmax: f64,
    full_pairs: Vec<Vec<bool>>,
    exclude_types: Vec<(usize, usize)>,
    binsize_user: f64,
}

/// A random system: 2-D or 3-D, each axis periodic or fixed (atoms a little outside a
/// fixed side too), one to three types with their own cutoffs (one type pair excluded at
/// times), atoms scattered, on a lattice whose spacing divides the bins (coordinates on
/// bin boundaries), or clustered; the periodic images within the cutoff as ghosts.
fn case(seed: u64) -> Case {
    let mut r = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let dim2 = r.below(3) == 0;
    let mut domain = Domain {
        dimension: if dim2 { 2 } else { 3 },
        ..Default::default()
    };
    let words: Vec<String> = (0..3)
        .map(|d| {
            if (dim2 && d == 2) || r.below(2) == 0 {
                "p".to_string()
            } else {
                "f".to_string()
            }
        })
        .collect();
    domain.set_boundary(&words).unwrap();
    let ntypes = 1 + r.below(3);
    let base = 0.2 + r.unit();
    let mut cutneighsq = vec![vec![0.0; ntypes + 1]; ntypes + 1];
    let mut cutneighmax = 0.0f64;
    for a in 1..=ntypes {
        for b in a..=ntypes {
            let c = base * (0.3 + 0.7 * r.unit());
            cutneighsq[a][b] = c * c;
            cutneighsq[b][a] = c * c;
            cutneighmax = cutneighmax.max(c);
        }
    }
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for d in 0..3 {
        lo[d] = -5.0 * r.unit();
        hi[d] = lo[d] + cutneighmax * (1.5 + 8.0 * r.unit());
    }
    if dim2 {
        lo[2] = -0.5;
        hi[2] = 0.5;
    }
    domain.set_initial_box(lo, hi, false).unwrap();
    let mut atoms = Atoms::default();
    atoms.set_ntypes(ntypes);
    let prd = domain.prd();
    let n = 50 + r.below(900);
    let layout = r.below(3);
    let spacing = 0.25 * cutneighmax;
    let centers: Vec<V3> = (0..4)
        .map(|_| [0, 1, 2].map(|d| lo[d] + prd[d] * r.unit()))
        .collect();
    for k in 0..n {
        let mut x = [0.0; 3];
        for d in 0..3 {
            x[d] = match layout {
                0 => lo[d] + prd[d] * r.unit(),
                1 => lo[d] + spacing * r.below((prd[d] / spacing) as usize + 1) as f64,
                _ => centers[k % 4][d] + 0.3 * cutneighmax * (r.unit() - 0.5),
            };
            if domain.periodic(d) {
                // inside [lo, hi)
                x[d] = x[d].clamp(lo[d], hi[d]);
                if x[d] >= hi[d] {
                    x[d] = lo[d];
                }
            } else if r.below(20) == 0 {
                x[d] = if r.below(2) == 0 { lo[d] } else { hi[d] } + cutneighmax * (r.unit() - 0.5);
            }
        }
        if dim2 {
            x[2] = 0.0;
        }
        let typ = 1 + r.below(ntypes);
        atoms.push(NewAtom {
            tag: k as i64 + 1,
            ..NewAtom::at(typ, x)
        });
    }
    crate::engine::system::comm::borders(&mut atoms, &domain, cutneighmax);
    let full_pairs = if r.below(2) == 0 {
        Vec::new()
    } else {
        (0..=ntypes)
            .map(|_| (0..=ntypes).map(|_| r.below(2) == 0).collect())
            .collect()
    };
    let exclude_types = if ntypes > 1 && r.below(2) == 0 {
        vec![(1, 2)]
    } else {
        Vec::new()
    };
    let binsize_user = match r.below(4) {
        0 => cutneighmax * (0.2 + r.unit()),
        _ => 0.0,
    };
    Case {
        atoms,
        domain,
        cutneighsq,
        cutneighmax,
        full_pairs,
        exclude_types,
        binsize_user,
    }
}

fn params(c: &Case, want_full: bool, halffull: bool) -> BuildParams<'_> {
    BuildParams {
        cutneighsq: &c.cutneighsq,
        cutneighmax: c.cutneighmax,
        want_full,
        halffull,
        full_pairs: &c.full_pairs,
        special_lj: [1.0; 4],
        special_coul: [1.0; 4],
        exclude_types: &c.exclude_types,
        exclude_groups: &[],
        exclude_mol_intra: &[],
        exclude_mol_inter: &[],
        binsize_user: c.binsize_user,
    }
}

fn same(a: &NeighList, b: &NeighList, what: &str) {
    assert_eq!(a.full, b.full, "{what}");
    assert_eq!(a.offsets, b.offsets, "{what}: row lengths");
    assert_eq!(a.neigh, b.neigh, "{what}: entries");
}

/// Every list of every kind the same, entry for entry, with and without pruning.
fn check(c: &Case, seed: u64) -> usize {
    let mut entries = 0;
    for (want_full, halffull) in [(false, false), (false, true), (true, false), (true, true)] {
        let p = params(c, want_full, halffull);
        let what = format!("seed {seed}, want_full {want_full}, halffull {halffull}");
        let (h0, f0) = build_lists(&c.atoms, &c.domain, &p, false).unwrap();
        let (h1, f1) = build_lists(&c.atoms, &c.domain, &p, true).unwrap();
        same(&h0, &h1, &format!("{what}: half"));
        assert_eq!(f0.is_some(), f1.is_some(), "{what}");
        if let (Some(f0), Some(f1)) = (&f0, &f1) {
            same(f0, f1, &format!("{what}: full"));
        }
        entries += h0.neigh.len();
    }
    entries
}

#[test]
fn pruned_lists_are_the_unpruned_ones() {
    let mut entries = 0;
    for seed in 0..300 {
        entries += check(&case(seed), seed);
    }
    assert!(entries > 100_000, "{entries}");
}

/// A non-finite position turns pruning off (a NaN distance is kept in a list).
#[test]
fn pruning_with_non_finite_positions() {
    for seed in 0..40 {
        let mut c = case(seed);
        let k = seed as usize % c.atoms.nlocal;
        let d = seed as usize % 3;
        c.atoms.x[k][d] = if seed % 2 == 0 {
            f64::NAN
        } else {
            f64::INFINITY
        };
        check(&c, seed);
    }
}

/// Against brute force: the pruned half list holds every owned pair within its
/// cutoff exactly once (owned-ghost pairs are left to the comparison above).
#[test]
fn pruned_half_list_against_brute_force() {
    for seed in 0..200 {
        let c = case(seed);
        let p = params(&c, false, false);
        let (h, _) = build_lists(&c.atoms, &c.domain, &p, true).unwrap();
        let a = &c.atoms;
        let mut got: Vec<(usize, usize)> = (0..a.nlocal)
            .flat_map(|i| h.of(i).iter().map(move |&j| (i, (j & NEIGHMASK) as usize)))
            .filter(|&(_, j)| j < a.nlocal)
            .map(|(i, j)| (i.min(j), i.max(j)))
            .collect();
        got.sort_unstable();
        let mut want = Vec::new();
        for i in 0..a.nlocal {
            for j in (i + 1)..a.nlocal {
                let (ti, tj) = (a.typ[i], a.typ[j]);
                let excl = c
                    .exclude_types
                    .iter()
                    .any(|&(u, v)| (ti == u && tj == v) || (ti == v && tj == u));
                let (xi, xj) = (a.x[i], a.x[j]);
                let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if !excl && rsq <= c.cutneighsq[ti][tj] {
                    want.push((i, j));
                }
            }
        }
        assert_eq!(got, want, "seed {seed}");
    }
}
