//! `pair_style morse rc_global` — `pair_coeff I J D0 alpha r0 [rc]`,
//! E = D0 [e^(−2α(r−r0)) − 2 e^(−α(r−r0))] − offset for r < rc (LAMMPS PairMorse, its
//! operations in its order). `pair_modify shift yes` subtracts E(rc). No mixing: every I,J
//! must be set. Scaled by special_lj for bonded pairs.

use super::api::{PairEnv, PairStyle, PairTally, Vatom, VatomResult};
use super::half_loop;
use super::mix_table::{table_methods, Flag, MixTable, Rule, Spec};
use crate::api::CmdResult;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::Lists;

/// The table `t`: d0, alpha, r0 (`t.get("d0")`), then morse1 and offset.
#[derive(Default)]
pub struct Morse {
    pub t: MixTable<Morse>,
}

pub const D0: usize = 0;
pub const ALPHA: usize = 1;
pub const R0: usize = 2;
const MORSE1: usize = 3;
const OFFSET: usize = 4;

impl Spec for Morse {
    const STYLE: &'static str = "morse";
    const PARAMS: &'static [&'static str] = &["d0", "alpha", "r0"];
    const DERIVED: &'static [&'static str] = &["morse1", "offset"];
    const USAGE: &'static str = "D0 alpha r0 [rc]";
    const MIX: Option<&'static [Rule]> = None;
    const RESTART: &'static [Flag] = &[Flag::Offset, Flag::Mix];
}

/// Coefficients of one type pair: d0, alpha, r0, morse1 = 2 d0 alpha, offset.
#[derive(Clone, Copy)]
pub struct MorseIJ {
    pub d0: f64,
    pub alpha: f64,
    pub r0: f64,
    pub morse1: f64,
    pub offset: f64,
}

/// One pair (PairMorse::compute): fpair (force on i = del·fpair) and the pair energy.
#[inline(always)]
pub fn morse_pair(rsq: f64, c: MorseIJ, factor_lj: f64) -> (f64, f64) {
    let r = rsq.sqrt();
    let dr = r - c.r0;
    let dexp = (-c.alpha * dr).exp();
    let fpair = factor_lj * c.morse1 * (dexp * dexp - dexp) / r;
    let evdwl = c.d0 * (dexp * dexp - 2.0 * dexp) - c.offset;
    (fpair, evdwl * factor_lj)
}

impl Morse {
    fn ij(&self, i: usize, j: usize) -> MorseIJ {
        let p = &self.t.p;
        MorseIJ {
            d0: p[D0][i][j],
            alpha: p[ALPHA][i][j],
            r0: p[R0][i][j],
            morse1: p[MORSE1][i][j],
            offset: p[OFFSET][i][j],
        }
    }
}

impl PairStyle for Morse {
    fn name(&self) -> &str {
        "morse"
    }
    table_methods!();
    fn modify_params(&mut self, args: &[String]) -> CmdResult {
        // morse does not mix (every I,J is set) and has no tail correction
        self.t.m.apply(args)
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (i, j) = self.t.init_ij(i, j)?;
        let (p, cut) = (&mut self.t.p, &self.t.cut);
        p[MORSE1][i][j] = 2.0 * p[D0][i][j] * p[ALPHA][i][j];
        p[OFFSET][i][j] = if self.t.m.shift {
            let alpha_dr = -p[ALPHA][i][j] * (cut[i][j] - p[R0][i][j]);
            p[D0][i][j] * ((2.0 * alpha_dr).exp() - 2.0 * alpha_dr.exp())
        } else {
            0.0
        };
        Ok(self.t.mirror(i, j))
    }
    /// PairMorse::extract: `d0`, `r0`, `alpha`.
    fn extract(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        match name {
            "d0" | "r0" | "alpha" => self.t.get_mut(name),
            _ => None,
        }
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let this = &*self;
        half_loop::compute(atoms, lists, env, &this.t.cutsq, |rsq, it, jt, f| {
            morse_pair(rsq, this.ij(it, jt), f)
        })
    }
    fn energy_atom(&mut self, atoms: &Atoms, lists: &Lists, env: &PairEnv, eatom: &mut [f64]) {
        let this = &*self;
        half_loop::energy_atom(atoms, lists, env, &this.t.cutsq, eatom, |rsq, it, jt, f| {
            morse_pair(rsq, this.ij(it, jt), f)
        })
    }
    fn virial_atom(&mut self, a: &Atoms, l: &Lists, e: &PairEnv, v: &mut Vatom) -> VatomResult {
        let this = &*self;
        half_loop::virial_atom(a, l, e, &this.t.cutsq, v, |rsq, it, jt, f| {
            morse_pair(rsq, this.ij(it, jt), f)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::styles::pair::api::TypePairs;

    use crate::api::words as w;

    #[test]
    fn shift_force_and_unset_pairs() {
        let mut p = Morse::default();
        p.settings(&w("3.0"), 2).unwrap();
        p.coeff(TypePairs::one(1, 1), &w("1.0 2.0 1.2")).unwrap();
        p.coeff(TypePairs::one(2, 2), &w("1.0 2.0 1.2")).unwrap();
        p.modify_params(&w("shift yes")).unwrap();
        assert!(p.init_one(1, 2).is_err(), "morse does not mix");
        assert_eq!(p.init_one(1, 1).unwrap(), 3.0);
        let (_, e) = morse_pair(9.0, p.ij(1, 1), 1.0);
        assert!(e.abs() < 1e-15, "{e}");
        let (f0, _) = morse_pair(1.44, p.ij(1, 1), 1.0);
        assert!(f0.abs() < 1e-15, "no force at r0");
        for r in [0.9f64, 1.5, 2.5] {
            let e = |r: f64| morse_pair(r * r, p.ij(1, 1), 1.0).1;
            let (fpair, _) = morse_pair(r * r, p.ij(1, 1), 1.0);
            let h = 1e-6;
            let dedr = (e(r + h) - e(r - h)) / (2.0 * h);
            assert!((fpair * r + dedr).abs() < 1e-6 * dedr.abs().max(1.0), "{r}");
        }
        assert!(p.coeff(TypePairs::one(1, 1), &w("1.0 2.0")).is_err());
    }
}
