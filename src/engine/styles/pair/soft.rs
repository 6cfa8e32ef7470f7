//! `pair_style soft rc_global` — `pair_coeff I J A [rc]`, E = A [1 + cos(π r / rc)] for r < rc
//! (spec §6.1). Purely repulsive; scaled by special_lj for bonded pairs. Unset I,J mix from
//! I,I and J,J: A = sqrt(A_I A_J), rc geometric.
#![allow(clippy::needless_range_loop)]

use super::api::{PairEnv, PairStyle, PairTally, Vatom, VatomResult};
use super::gather::{self, RowOut};
use super::half_loop;
use super::mix_table::{table_methods, Flag, MixTable, Rule, Spec};
use crate::api::CmdResult;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{sbmask, Lists, NeighList};
use std::f64::consts::PI;

/// The table `t`: the prefactor A (`t.get("a")`, `t.p[A]`).
#[derive(Default)]
pub struct Soft {
    pub t: MixTable<Soft>,
    /// `-sf opt`: the gather loop
    pub opt: bool,
}

/// One pair (LAMMPS PairSoft::compute, its operations in its order): fpair (the force on i
/// is del·fpair) and the pair energy, for r² < rc².
#[inline(always)]
pub fn soft_pair(rsq: f64, cut: f64, prefactor: f64, factor_lj: f64) -> (f64, f64) {
    let rr = rsq.sqrt();
    let arg = PI * rr / cut;
    let fpair = if rr > 0.0 {
        factor_lj * prefactor * arg.sin() * PI / cut / rr
    } else {
        0.0
    };
    (fpair, factor_lj * prefactor * (1.0 + arg.cos()))
}

pub const A: usize = 0;

impl Spec for Soft {
    const STYLE: &'static str = "soft";
    const PARAMS: &'static [&'static str] = &["a"];
    const DERIVED: &'static [&'static str] = &[];
    const USAGE: &'static str = "A [rc]";
    /// PairSoft::init_one: A = sqrt(A_I A_J), rc by mix_distance (dmp: geometric only)
    const MIX: Option<&'static [Rule]> = Some(&[Rule::Geometric]);
    const RESTART: &'static [Flag] = &[Flag::MixGeometric];
}

impl PairStyle for Soft {
    fn name(&self) -> &str {
        "soft"
    }
    table_methods!();
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (i, j) = self.t.init_ij(i, j)?;
        Ok(self.t.mirror(i, j))
    }
    /// PairSoft::extract: `a` (the prefactor table).
    fn extract(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        match name {
            "a" => self.t.get_mut(name),
            _ => None,
        }
    }
    gather::opt_methods!(full: "opt (gather, scalar: libm sin/cos per pair)");
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        if let (true, Some(full)) = (self.opt, lists.full.as_ref()) {
            return if env.virial {
                self.gather::<true>(atoms, full, env)
            } else {
                self.gather::<false>(atoms, full, env)
            };
        }
        let (pre, cut) = (&self.t.p[A], &self.t.cut);
        half_loop::compute(atoms, lists, env, &self.t.cutsq, |rsq, it, jt, f| {
            soft_pair(rsq, cut[it][jt], pre[it][jt], f)
        })
    }
    fn energy_atom(&mut self, atoms: &Atoms, lists: &Lists, env: &PairEnv, eatom: &mut [f64]) {
        // the pairs, cutoff test and energy of `compute` (PairSoft::compute + ev_tally)
        let (pre, cut) = (&self.t.p[A], &self.t.cut);
        half_loop::energy_atom(atoms, lists, env, &self.t.cutsq, eatom, |rsq, it, jt, f| {
            soft_pair(rsq, cut[it][jt], pre[it][jt], f)
        })
    }
    fn virial_atom(&mut self, a: &Atoms, l: &Lists, e: &PairEnv, v: &mut Vatom) -> VatomResult {
        let (pre, cut) = (&self.t.p[A], &self.t.cut);
        half_loop::virial_atom(a, l, e, &self.t.cutsq, v, |rsq, it, jt, f| {
            soft_pair(rsq, cut[it][jt], pre[it][jt], f)
        })
    }
}

impl Soft {
    /// The opt loop: each owned atom gathers its full list (scalar: sin and cos are libm's,
    /// as in the exact loop, so each pair has the exact loop's bits); half of each pair's
    /// energy and virial from each side.
    fn gather<const V: bool>(
        &self,
        atoms: &mut Atoms,
        list: &NeighList,
        env: &PairEnv,
    ) -> PairTally {
        let (pre, cut, cutsq) = (&self.t.p[A], &self.t.cut, &self.t.cutsq);
        let special_lj = env.special_lj;
        let Atoms {
            x,
            typ,
            f,
            drho,
            desph,
            ..
        } = atoms;
        let (x, typ) = (&*x, &*typ);
        gather::rows(f, drho, desph, list, |i, js, _| {
            let (xi, it) = (x[i], typ[i]);
            let mut o = RowOut::default();
            for &jw in js {
                let Some((_, del, rsq, jt)) = super::half_loop::inside(x, typ, cutsq, (xi, it), jw)
                else {
                    continue;
                };
                let (fpair, e) = soft_pair(rsq, cut[it][jt], pre[it][jt], special_lj[sbmask(jw)]);
                let fv = [del[0] * fpair, del[1] * fpair, del[2] * fpair];
                for d in 0..3 {
                    o.f[d] += fv[d];
                }
                o.evdwl += 0.5 * e;
                if V {
                    o.virial_half(&del, &fv);
                }
            }
            o
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::styles::pair::api::TypePairs;

    #[test]
    fn mixing_rules() {
        let mut s = Soft::default();
        s.settings(&["0.15".into()], 2).unwrap();
        s.coeff(TypePairs::one(1, 1), &["5.0".into()]).unwrap();
        s.coeff(TypePairs::one(2, 2), &["20.0".into(), "0.6".into()])
            .unwrap();
        assert_eq!(s.init_one(1, 1).unwrap(), 0.15);
        let c12 = s.init_one(1, 2).unwrap();
        assert!((c12 - (0.15f64 * 0.6).sqrt()).abs() < 1e-15);
        assert!((s.t.p[A][1][2] - 10.0).abs() < 1e-14);
    }

    /// The style's own pair function: the force is −dE/dr of its energy (tests/pair_soft.rs
    /// checks the style's compute through the PairStyle trait).
    #[test]
    fn soft_pair_force_is_minus_the_energy_derivative() {
        let (rc, a) = (0.15f64, 5.0f64);
        for r in [0.01, 0.08, 0.149] {
            let (fpair, _) = soft_pair(r * r, rc, a, 1.0);
            let e = |r: f64| soft_pair(r * r, rc, a, 1.0).1;
            let h = 1e-7;
            let dedr = (e(r + h) - e(r - h)) / (2.0 * h);
            assert!((fpair * r + dedr).abs() < 1e-6 * dedr.abs().max(1.0), "{r}");
        }
        assert_eq!(soft_pair(0.0, rc, a, 1.0).0, 0.0);
        assert_eq!(
            soft_pair(0.01, rc, a, 0.5).1,
            0.5 * soft_pair(0.01, rc, a, 1.0).1
        );
    }

    /// lmp 22 Jul 2025 `write_data` after `pair_coeff 1 1 2.0`, `2 2 3.0 0.8`, `3 3 4.0`:
    /// "Pair Coeffs # soft" lines `1 2`, `2 3`, `3 4` (i A, no cutoff).
    #[test]
    fn data_coeffs_are_type_and_prefactor() {
        let mut s = Soft::default();
        s.settings(&["1.0".into()], 3).unwrap();
        s.coeff(TypePairs::one(1, 1), &["2.0".into()]).unwrap();
        s.coeff(TypePairs::one(2, 2), &["3.0".into(), "0.8".into()])
            .unwrap();
        s.coeff(TypePairs::one(3, 3), &["4.0".into()]).unwrap();
        for i in 1..=3 {
            s.init_one(i, i).unwrap();
        }
        assert_eq!(s.data_coeffs().unwrap(), vec!["1 2", "2 3", "3 4"]);
    }
}
