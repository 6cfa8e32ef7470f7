//! Per-atom virial of the pair styles, for `compute stress/atom` (LAMMPS `Pair::ev_tally`
//! with `vflag_atom`, newton on): each pair inside its cutoff adds ½·(d_a d_b fpair) to both
//! of its atoms, ghosts included, in the half list's order, with the fpair the style hands to
//! `ev_tally`. A separate pass over the same half list, run right after the force loop on the
//! steps that tally (`stress_atom::tally`): the hot loops carry no extra work, and every pair
//! term comes from the same operations as in the force loop, so the values are LAMMPS's bits.
//!
//! What the SPH styles tally (LAMMPS 22 Jul 2025, src/SPH): sph/taitwater, sph/idealgas and
//! sph/lj their whole central fpair (pressure and Monaghan viscosity); sph/taitwater/morris
//! only the pressure part (its Morris viscosity is along dv, "viscous forces do not
//! contribute to virial"); sph/heatconduction and sph/rhosum add no force and tally nothing.
//! The global virial stays LAMMPS's F·r sum (`virial_fdotr_compute`), viscosity included, so
//! Σ stress/atom equals −P·V·(d) only for styles whose forces are all tallied.

use super::accum::{at, Read};
use super::sph_coeffs::{PairTable, SphPair, SphRow, TaitTypes};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{NeighList, NEIGHMASK};

/// Six virial components xx yy zz xy xz yz.
pub type V6 = [f64; 6];

/// `sph_taitwater::monaghan_pair::<false, f64>` (the style files hand it in, so that this
/// file imports none of them): fpair and dv·d of a Monaghan pair.
pub type MonaghanFn = fn(
    [f64; 3],
    [f64; 3],
    (f64, f64, f64, f64),
    (f64, f64),
    (f64, f64),
    (f64, f64),
    (f64, f64),
) -> (f64, f64);

/// `Pair::ev_tally`'s per-atom part, newton on: v = d_a d_b fpair, ½v to i and to j.
#[inline(always)]
pub fn tally(vatom: &mut [V6], i: usize, j: usize, d: &[f64; 3], fpair: f64) {
    let v = [
        d[0] * d[0] * fpair,
        d[1] * d[1] * fpair,
        d[2] * d[2] * fpair,
        d[0] * d[1] * fpair,
        d[0] * d[2] * fpair,
        d[1] * d[2] * fpair,
    ];
    for k in 0..6 {
        vatom[i][k] += 0.5 * v[k];
    }
    for k in 0..6 {
        vatom[j][k] += 0.5 * v[k];
    }
}

fn check(atoms: &Atoms, list: &NeighList, vatom: &[V6], p: &[f64]) -> Result<(), String> {
    let n = atoms.nall();
    if vatom.len() != n || (list.total() > 0 && (list.nall > n || p.len() < n)) {
        return Err(
            "compute stress/atom: the pair state does not match the atoms (internal)".into(),
        );
    }
    Ok(())
}

/// The Tait styles: sph/taitwater (`monaghan` Some: its fpair) and sph/taitwater/morris
/// (None: the pressure fpair −m_i m_j (p_i + p_j) wfd). `p` is the P/ρ² the force loop filled
/// (empty after an opt loop, which computes it as it packs: then computed here, from the same
/// densities, so the same numbers).
pub fn tait(
    t: &PairTable,
    tait: &TaitTypes,
    p: &[f64],
    monaghan: Option<MonaghanFn>,
    (atoms, list, dim3): (&Atoms, &NeighList, bool),
    vatom: &mut [V6],
) -> Result<(), String> {
    let mut own = Vec::new();
    let p = if p.is_empty() && atoms.nall() > 0 {
        tait.fill_p_over_rho2(atoms, &mut own, 1);
        &own[..]
    } else {
        p
    };
    check(atoms, list, vatom, p)?;
    if dim3 {
        tait_rows::<true>(t, tait, p, monaghan, atoms, list, vatom);
    } else {
        tait_rows::<false>(t, tait, p, monaghan, atoms, list, vatom);
    }
    Ok(())
}

fn tait_rows<const D3: bool>(
    t: &PairTable,
    tait: &TaitTypes,
    p: &[f64],
    monaghan: Option<MonaghanFn>,
    atoms: &Atoms,
    list: &NeighList,
    vatom: &mut [V6],
) {
    let r = Read::of(atoms);
    for i in 0..list.inum() {
        let row = SphRow::new(i, &r, t);
        let vi = at(r.vest, i);
        let (rhoi, pi, imass) = (at(r.rho, i), at(p, i), at(r.mass, row.it));
        for &jw in list.of(i) {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = row.pair::<D3>(j, &r) else {
                continue;
            };
            let jmass = at(r.mass, q.jt);
            let fpair = if let Some(monaghan_pair) = monaghan {
                let vj = at(r.vest, j);
                let dv = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
                monaghan_pair(
                    q.d,
                    dv,
                    (q.rsq, q.wfd, q.pp.cut, q.pp.coef),
                    (rhoi, at(r.rho, j)),
                    (pi, at(p, j)),
                    (at(&tait.soundspeed, row.it), at(&tait.soundspeed, q.jt)),
                    (imass, jmass),
                )
                .0
            } else {
                -imass * jmass * (pi + at(p, j)) * q.wfd
            };
            tally(vatom, i, j, &q.d, fpair);
        }
    }
}

/// sph/idealgas: its fpair, with p = 0.4 e/m/ρ and c = √(0.4 e/m) formed as its compute does.
pub fn idealgas(
    t: &PairTable,
    monaghan_pair: MonaghanFn,
    (atoms, list, dim3): (&Atoms, &NeighList, bool),
    vatom: &mut [V6],
) -> Result<(), String> {
    let n = atoms.nall();
    let (mut p, mut c) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        let m = atoms.mass[atoms.typ[i]];
        p.push(0.4 * atoms.esph[i] / m / atoms.rho[i]);
        c.push((0.4 * atoms.esph[i] / m).sqrt());
    }
    check(atoms, list, vatom, &p)?;
    let r = Read::of(atoms);
    for i in 0..list.inum() {
        for &jw in list.of(i) {
            let j = (jw & NEIGHMASK) as usize;
            let Some(q) = SphPair::new(i, j, &r, t, dim3) else {
                continue;
            };
            let (dv, _) = q.vel(i, j, &r);
            let (fpair, _) = monaghan_pair(
                q.del,
                dv,
                (q.rsq, q.wfd, q.h, q.coef),
                (at(r.rho, i), at(r.rho, j)),
                (at(&p, i), at(&p, j)),
                (at(&c, i), at(&c, j)),
                (q.imass, q.jmass),
            );
            tally(vatom, i, j, &q.del, fpair);
        }
    }
    Ok(())
}

/// A style's `PairStyle::virial_atom` (one line in its impl): `hook!(tait Some(monaghan))`
/// (sph/taitwater), `hook!(tait None)` (sph/taitwater/morris), `hook!(idealgas monaghan)`.
macro_rules! hook {
    (tait $monaghan:expr) => {
        $crate::engine::styles::pair::virial_atom::hook!(@ self, on, v =>
            $crate::engine::styles::pair::virial_atom::tait(
                &self.t, &self.tait, &self.p, $monaghan, on, v,
            ));
    };
    (idealgas $monaghan:expr) => {
        $crate::engine::styles::pair::virial_atom::hook!(@ self, on, v =>
            $crate::engine::styles::pair::virial_atom::idealgas(&self.t, $monaghan, on, v));
    };
    // the method: `$call` with `$on` = (atoms, the half list, 3-D) and `$v` the output
    (@ $s:ident, $on:ident, $v:ident => $call:expr) => {
        fn virial_atom(
            &mut $s,
            a: &$crate::engine::system::atoms::Atoms,
            l: &$crate::engine::system::neighbor::Lists,
            e: &$crate::engine::styles::pair::api::PairEnv,
            $v: &mut $crate::engine::styles::pair::api::Vatom,
        ) -> $crate::engine::styles::pair::api::VatomResult {
            let $on = (a, &l.half, e.dimension == 3);
            $call
        }
    };
}
pub(crate) use hook;

#[cfg(test)]
mod tests {
    use super::*;

    /// ½ d⊗d fpair to each atom, LAMMPS's component order xx yy zz xy xz yz.
    #[test]
    fn tally_gives_half_to_each_atom() {
        let mut v = vec![[0.0; 6]; 3];
        tally(&mut v, 0, 2, &[1.0, 2.0, 3.0], 2.0);
        assert_eq!(v[0], [1.0, 4.0, 9.0, 2.0, 3.0, 6.0]);
        assert_eq!(v[2], v[0]);
        assert_eq!(v[1], [0.0; 6]);
    }
}
