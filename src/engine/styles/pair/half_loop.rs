//! The exact loops of the plain pairwise styles (lj/cut, morse): every pair of the half list
//! once (newton on) inside the type pair's cutoff, f[i] += del·fpair and f[j] −= del·fpair pair
//! by pair as LAMMPS does (no i-side register sum), and the per-atom energies of the same
//! pairs. `pair(rsq, itype, jtype, factor_lj)` is the style's formula: (fpair, energy).
#![allow(clippy::needless_range_loop)]

use super::accum::pair_loop;
use super::api::{PairEnv, PairTally};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{sbmask, Lists, NEIGHMASK};

/// `Pair::compute` over the half list.
#[inline(always)]
pub fn compute<P>(
    atoms: &mut Atoms,
    lists: &Lists,
    env: &PairEnv,
    cutsq: &[Vec<f64>],
    pair: P,
) -> PairTally
where
    P: Fn(f64, usize, usize, f64) -> (f64, f64) + Sync,
{
    let special_lj = env.special_lj;
    let evdwl = pair_loop(atoms, &lists.half, env.nthreads, |i, jw, r, acc| {
        let factor_lj = special_lj[sbmask(jw)];
        let j = (jw & NEIGHMASK) as usize;
        let (xi, xj) = (r.x[i], r.x[j]);
        let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let (it, jt) = (r.typ[i], r.typ[j]);
        if rsq >= cutsq[it][jt] {
            return;
        }
        let (fpair, e) = pair(rsq, it, jt, factor_lj);
        for d in 0..3 {
            acc.ai.f[d] += del[d] * fpair;
            acc.f[j][d] -= del[d] * fpair;
        }
        acc.evdwl += e;
    });
    PairTally {
        evdwl,
        virial: None,
    }
}

/// `PairStyle::energy_atom`: half of each pair's energy to i and half to j.
pub fn energy_atom<P>(
    atoms: &Atoms,
    lists: &Lists,
    env: &PairEnv,
    cutsq: &[Vec<f64>],
    eatom: &mut [f64],
    pair: P,
) where
    P: Fn(f64, usize, usize, f64) -> (f64, f64),
{
    let list = &lists.half;
    let (x, typ) = (&atoms.x, &atoms.typ);
    for i in 0..list.inum() {
        let (xi, it) = (x[i], typ[i]);
        for &jw in list.of(i) {
            let factor_lj = env.special_lj[sbmask(jw)];
            let Some((j, _, rsq, jt)) = inside(x, typ, cutsq, (xi, it), jw) else {
                continue;
            };
            let (_, e) = pair(rsq, it, jt, factor_lj);
            eatom[i] += 0.5 * e;
            eatom[j] += 0.5 * e;
        }
    }
}

/// `PairStyle::virial_atom` (compute stress/atom): ½ d⊗d·fpair of each pair to i and to j,
/// the pairs and fpair of `compute` (LAMMPS's `ev_tally` with `vflag_atom`, newton on).
pub fn virial_atom<P>(
    atoms: &Atoms,
    lists: &Lists,
    env: &PairEnv,
    cutsq: &[Vec<f64>],
    vatom: &mut [[f64; 6]],
    pair: P,
) -> Result<(), String>
where
    P: Fn(f64, usize, usize, f64) -> (f64, f64),
{
    let list = &lists.half;
    if vatom.len() != atoms.nall() || (list.total() > 0 && list.nall > atoms.nall()) {
        return Err(
            "compute stress/atom: the pair state does not match the atoms (internal)".into(),
        );
    }
    let (x, typ) = (&atoms.x, &atoms.typ);
    for i in 0..list.inum() {
        let (xi, it) = (x[i], typ[i]);
        for &jw in list.of(i) {
            let factor_lj = env.special_lj[sbmask(jw)];
            let Some((j, del, rsq, jt)) = inside(x, typ, cutsq, (xi, it), jw) else {
                continue;
            };
            let (fpair, _) = pair(rsq, it, jt, factor_lj);
            super::virial_atom::tally(vatom, i, j, &del, fpair);
        }
    }
    Ok(())
}

/// The neighbour of list entry `jw` when i–j lies inside the pair's cutoff (unless r² ≥ cutsq, as
/// LAMMPS's loops test): (j, del = xᵢ − xⱼ, r², j's type).
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(r² ≥ cutsq)` keeps a NaN distance, as LAMMPS
pub fn inside(
    x: &[[f64; 3]],
    typ: &[usize],
    cutsq: &[Vec<f64>],
    (xi, it): ([f64; 3], usize),
    jw: u32,
) -> Option<(usize, [f64; 3], f64, usize)> {
    let j = (jw & NEIGHMASK) as usize;
    let xj = x[j];
    let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
    let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
    let jt = typ[j];
    // kept unless r² ≥ cutsq (a NaN distance is kept, as in those loops)
    (!(rsq >= cutsq[it][jt])).then_some((j, del, rsq, jt))
}
