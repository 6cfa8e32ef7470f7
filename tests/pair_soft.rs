//! `pair_style soft` through its public style API (the `PairStyle` trait) on a two-atom system:
//! the force the style's `compute` applies is minus the derivative of the energy it reports
//! (central differences of its own `compute` energies), equals the closed form of the LAMMPS doc
//! (E = A [1 + cos(π r / rc)], F = A π / rc · sin(π r / rc)) with the mixed prefactor
//! A_12 = sqrt(A_1 A_2) and cutoff sqrt(rc_1 rc_2), obeys Newton's third law, is scaled by the
//! pair's special_lj weight, vanishes beyond the cutoff, and `energy_atom` splits the energy
//! half and half. (Replaces a unit test that recomputed the formula without calling the style.)

use dmp::engine::styles::pair::api::{PairEnv, PairStyle, TypePairs};
use dmp::engine::styles::pair::soft::Soft;
use dmp::engine::system::atoms::Atoms;
use dmp::engine::system::neighbor::{Lists, NeighList, SBBITS};
use std::f64::consts::PI;

fn env(special: f64) -> PairEnv {
    PairEnv {
        dimension: 3,
        special_lj: [1.0, special, special, special],
        ntimestep: 0,
        nthreads: 1,
        virial: false,
        still: None,
        moving: None,
        cleared: false,
    }
}

/// Atoms 1 (type 1) at the origin and 2 (type 2) at `d`; the half list holds the pair (1, 2)
/// at special level `level` (0 = ordinary).
fn system(d: [f64; 3], level: u32) -> (Atoms, Lists) {
    let mut a = Atoms {
        nlocal: 2,
        ntypes: 2,
        tag: vec![1, 2],
        typ: vec![1, 2],
        mask: vec![1, 1],
        image: vec![[0; 3]; 2],
        x: vec![[0.0; 3], d],
        v: vec![[0.0; 3]; 2],
        f: vec![[0.0; 3]; 2],
        vest: vec![[0.0; 3]; 2],
        rho: vec![1.0; 2],
        drho: vec![0.0; 2],
        esph: vec![0.0; 2],
        desph: vec![0.0; 2],
        cv: vec![1.0; 2],
        mass: vec![0.0, 1.0, 1.0],
        mass_set: vec![false, true, true],
        ..Default::default()
    };
    a.molecule = vec![0; 2];
    let half = NeighList {
        full: false,
        skip_type: Vec::new(),
        offsets: vec![0, 1, 1],
        neigh: vec![1 | (level << SBBITS)],
        nall: 2,
        near: Vec::new(),
    };
    (
        a,
        Lists {
            half,
            full: None,
            build_id: 1,
            order_id: 1,
            custom: Vec::new(),
        },
    )
}

/// `pair_style soft 0.15`, `pair_coeff 1 1 5.0`, `pair_coeff 2 2 20.0 0.6`, 1-2 mixed.
fn style() -> Soft {
    let mut s = Soft::default();
    s.settings(&["0.15".into()], 2).unwrap();
    s.coeff(TypePairs::one(1, 1), &["5.0".into()]).unwrap();
    s.coeff(TypePairs::one(2, 2), &["20.0".into(), "0.6".into()])
        .unwrap();
    for (i, j) in [(1, 1), (1, 2), (2, 2)] {
        s.init_one(i, j).unwrap();
    }
    s
}

/// Forces on both atoms and the energy `compute` reports.
fn compute(s: &mut Soft, d: [f64; 3], special: f64) -> ([[f64; 3]; 2], f64) {
    let (mut a, lists) = system(d, if special == 1.0 { 0 } else { 1 });
    let t = s.compute(&mut a, &lists, &env(special));
    ([a.f[0], a.f[1]], t.evdwl)
}

#[test]
fn mixed_cutoff_and_prefactor() {
    let mut s = style();
    assert_eq!(s.init_one(1, 1).unwrap(), 0.15);
    let rc12 = s.init_one(1, 2).unwrap();
    assert!((rc12 - (0.15f64 * 0.6).sqrt()).abs() <= 1e-16, "{rc12}");
    assert!(s.is_set(1, 1) && s.is_set(2, 2) && !s.is_set(1, 2));
}

#[test]
fn force_is_minus_the_energy_gradient_and_the_closed_form() {
    let mut s = style();
    let (a12, rc12) = ((5.0f64 * 20.0).sqrt(), (0.15f64 * 0.6).sqrt());
    let dir = [0.6, -0.48, 0.64]; // unit vector
    for r in [0.02, 0.08, 0.15, 0.25, 0.29] {
        let at = |r: f64| [dir[0] * r, dir[1] * r, dir[2] * r];
        let (f, e) = compute(&mut s, at(r), 1.0);
        let e_closed = a12 * (1.0 + (PI * r / rc12).cos());
        assert!(
            (e - e_closed).abs() <= 1e-13 * a12,
            "r {r}: E {e} vs {e_closed}"
        );
        // force on atom 2 (at +r·dir) points away from atom 1 (repulsive)
        let fr: f64 = (0..3).map(|k| f[1][k] * dir[k]).sum();
        let f_closed = a12 * PI / rc12 * (PI * r / rc12).sin();
        assert!(
            (fr - f_closed).abs() <= 1e-12 * a12 / rc12,
            "r {r}: F {fr} vs {f_closed}"
        );
        assert!(fr > 0.0, "r {r}: not repulsive ({fr})");
        // minus the derivative of the style's own energy
        let h = 1e-6;
        let de =
            (compute(&mut s, at(r + h), 1.0).1 - compute(&mut s, at(r - h), 1.0).1) / (2.0 * h);
        assert!(
            (fr + de).abs() <= 1e-6 * f_closed.abs().max(1.0),
            "r {r}: F {fr}, -dE/dr {}",
            -de
        );
        for k in 0..3 {
            // along the separation, and equal and opposite
            assert!((f[1][k] - fr * dir[k]).abs() <= 1e-12 * fr.abs(), "r {r}");
            assert_eq!(f[0][k], -f[1][k], "r {r}: Newton's third law");
        }
    }
}

#[test]
fn special_weight_scales_and_cutoff_ends_the_pair() {
    let mut s = style();
    let d = [0.05, 0.02, -0.03];
    let (f1, e1) = compute(&mut s, d, 1.0);
    let (fh, eh) = compute(&mut s, d, 0.5);
    assert!(e1 > 0.0);
    assert!((eh - 0.5 * e1).abs() <= 1e-15 * e1, "{eh} vs {e1}");
    for k in 0..3 {
        assert!(
            (fh[1][k] - 0.5 * f1[1][k]).abs() <= 1e-15 * f1[1][k].abs(),
            "{k}"
        );
    }
    // beyond rc12 = 0.3: nothing
    let (f, e) = compute(&mut s, [0.0, 0.0, 0.3000001], 1.0);
    assert_eq!(e, 0.0);
    assert_eq!(f, [[0.0; 3]; 2]);
}

#[test]
fn energy_atom_splits_the_pair_energy() {
    let mut s = style();
    let d = [0.1, 0.0, 0.05];
    let (_, e) = compute(&mut s, d, 1.0);
    let (a, lists) = system(d, 0);
    let mut eatom = vec![0.0; 2];
    s.energy_atom(&a, &lists, &env(1.0), &mut eatom);
    assert_eq!(eatom[0], eatom[1]);
    assert!(
        (eatom[0] + eatom[1] - e).abs() <= 1e-15 * e,
        "{eatom:?} vs {e}"
    );
}
