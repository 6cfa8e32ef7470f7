//! `pair_style lj/cut rc_global` — `pair_coeff I J epsilon sigma [rc]`,
//! E = 4ε[(σ/r)¹² − (σ/r)⁶] − offset for r < rc (LAMMPS PairLJCut, its operations in its
//! order). `pair_modify shift yes` subtracts E(rc); unset I,J mix from I,I and J,J by the
//! `pair_modify mix` rule (geometric by default). Scaled by special_lj for bonded pairs.

use super::api::{PairEnv, PairStyle, PairTally, Vatom, VatomResult};
use super::half_loop;
use super::mix_table::{table_methods, Flag, MixTable, Rule, Spec};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::Lists;

/// The table `t`: epsilon, sigma (`t.get("epsilon")`), then lj1..lj4 and offset.
#[derive(Default)]
pub struct LjCut {
    pub t: MixTable<LjCut>,
}

pub const EPSILON: usize = 0;
pub const SIGMA: usize = 1;
const LJ1: usize = 2;
const OFFSET: usize = 6;

impl Spec for LjCut {
    const STYLE: &'static str = "lj/cut";
    const PARAMS: &'static [&'static str] = &["epsilon", "sigma"];
    const DERIVED: &'static [&'static str] = &["lj1", "lj2", "lj3", "lj4", "offset"];
    const USAGE: &'static str = "epsilon sigma [rc]";
    const MIX: Option<&'static [Rule]> = Some(&[Rule::Energy(SIGMA), Rule::Distance]);
    const RESTART: &'static [Flag] = &[Flag::Offset, Flag::Mix, Flag::Tail];
}

/// One pair (PairLJCut::compute): fpair (force on i = del·fpair) and the pair energy.
#[inline(always)]
pub fn lj_pair(rsq: f64, lj: [f64; 4], offset: f64, factor_lj: f64) -> (f64, f64) {
    let r2inv = 1.0 / rsq;
    let r6inv = r2inv * r2inv * r2inv;
    let forcelj = r6inv * (lj[0] * r6inv - lj[1]);
    let fpair = factor_lj * forcelj * r2inv;
    let evdwl = r6inv * (lj[2] * r6inv - lj[3]) - offset;
    (fpair, evdwl * factor_lj)
}

impl LjCut {
    fn coeffs(&self, it: usize, jt: usize) -> [f64; 4] {
        let p = &self.t.p;
        [
            p[LJ1][it][jt],
            p[LJ1 + 1][it][jt],
            p[LJ1 + 2][it][jt],
            p[LJ1 + 3][it][jt],
        ]
    }
    /// The pair function of type pair (it, jt).
    #[inline(always)]
    fn pair(&self, rsq: f64, it: usize, jt: usize, factor_lj: f64) -> (f64, f64) {
        lj_pair(
            rsq,
            self.coeffs(it, jt),
            self.t.p[OFFSET][it][jt],
            factor_lj,
        )
    }
}

impl PairStyle for LjCut {
    fn name(&self) -> &str {
        "lj/cut"
    }
    table_methods!();
    fn modify_params(&mut self, args: &[String]) -> CmdResult {
        self.t.m.apply(args)?;
        if self.t.m.tail {
            return Err(CmdError::new(
                "pair_modify tail yes (long-range correction) is not supported by dmp for pair style lj/cut",
            ));
        }
        Ok(())
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (i, j) = self.t.init_ij(i, j)?;
        let p = &mut self.t.p;
        let (eps, sig, c) = (p[EPSILON][i][j], p[SIGMA][i][j], self.t.cut[i][j]);
        let v = [
            48.0 * eps * sig.powf(12.0),
            24.0 * eps * sig.powf(6.0),
            4.0 * eps * sig.powf(12.0),
            4.0 * eps * sig.powf(6.0),
        ];
        let off = if self.t.m.shift && c > 0.0 {
            let ratio = sig / c;
            4.0 * eps * (ratio.powf(12.0) - ratio.powf(6.0))
        } else {
            0.0
        };
        for k in 0..4 {
            p[LJ1 + k][i][j] = v[k];
        }
        p[OFFSET][i][j] = off;
        Ok(self.t.mirror(i, j))
    }
    /// PairLJCut::extract: `epsilon`, `sigma`.
    fn extract(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        match name {
            "epsilon" | "sigma" => self.t.get_mut(name),
            _ => None,
        }
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let this = &*self;
        half_loop::compute(atoms, lists, env, &this.t.cutsq, |rsq, it, jt, f| {
            this.pair(rsq, it, jt, f)
        })
    }
    fn energy_atom(&mut self, atoms: &Atoms, lists: &Lists, env: &PairEnv, eatom: &mut [f64]) {
        let this = &*self;
        half_loop::energy_atom(atoms, lists, env, &this.t.cutsq, eatom, |rsq, it, jt, f| {
            this.pair(rsq, it, jt, f)
        })
    }
    fn virial_atom(&mut self, a: &Atoms, l: &Lists, e: &PairEnv, v: &mut Vatom) -> VatomResult {
        let this = &*self;
        half_loop::virial_atom(a, l, e, &this.t.cutsq, v, |rsq, it, jt, f| {
            this.pair(rsq, it, jt, f)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::styles::pair::api::TypePairs;

    use crate::api::words as w;

    #[test]
    fn mixing_shift_and_force() {
        let mut p = LjCut::default();
        p.settings(&w("2.5"), 2).unwrap();
        p.coeff(TypePairs::one(1, 1), &w("1.0 1.0")).unwrap();
        p.coeff(TypePairs::one(2, 2), &w("4.0 2.0 3.0")).unwrap();
        p.modify_params(&w("shift yes mix arithmetic")).unwrap();
        assert_eq!(p.init_one(1, 1).unwrap(), 2.5);
        assert_eq!(p.init_one(2, 2).unwrap(), 3.0);
        assert_eq!(p.init_one(1, 2).unwrap(), 2.75);
        assert_eq!(p.t.p[EPSILON][1][2], 2.0);
        assert_eq!(p.t.p[SIGMA][1][2], 1.5);
        // shifted energy is zero at the cutoff
        let rc: f64 = 2.5;
        let (_, e) = lj_pair(rc * rc, p.coeffs(1, 1), p.t.p[OFFSET][1][1], 1.0);
        assert!(e.abs() < 1e-15, "{e}");
        // force is −dE/dr
        for r in [0.95f64, 1.12, 1.7] {
            let e = |r: f64| lj_pair(r * r, p.coeffs(1, 1), p.t.p[OFFSET][1][1], 1.0).1;
            let (fpair, _) = lj_pair(r * r, p.coeffs(1, 1), p.t.p[OFFSET][1][1], 1.0);
            let h = 1e-6;
            let dedr = (e(r + h) - e(r - h)) / (2.0 * h);
            assert!((fpair * r + dedr).abs() < 1e-6 * dedr.abs().max(1.0), "{r}");
        }
        assert!(p.modify_params(&w("tail yes")).is_err());
        let mut q = LjCut::default();
        q.settings(&w("2.5"), 2).unwrap();
        q.coeff(TypePairs::one(1, 1), &w("1.0 1.0")).unwrap();
        assert!(q.init_one(1, 2).is_err());
        assert!(q.coeff(TypePairs::one(1, 1), &w("1.0")).is_err());
    }
}
