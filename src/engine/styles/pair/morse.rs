//! `pair_style morse rc_global` — `pair_coeff I J D0 alpha r0 [rc]`,
//! E = D0 [e^(−2α(r−r0)) − 2 e^(−α(r−r0))] − offset for r < rc (LAMMPS PairMorse, its
//! operations in its order). `pair_modify shift yes` subtracts E(rc). No mixing: every I,J
//! must be set. Scaled by special_lj for bonded pairs.
#![allow(clippy::needless_range_loop)]

use super::accum::pair_loop;
use super::api::{num, PairEnv, PairStyle, PairTally};
use super::mixing::{not_set_error, table, Mix, PairModify};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{sbmask, Lists, NEIGHMASK};
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

#[derive(Default)]
pub struct Morse {
    pub cut_global: f64,
    pub n: usize,
    pub m: PairModify,
    pub d0: Vec<Vec<f64>>,
    pub alpha: Vec<Vec<f64>>,
    pub r0: Vec<Vec<f64>>,
    pub morse1: Vec<Vec<f64>>,
    pub cut: Vec<Vec<f64>>,
    pub cutsq: Vec<Vec<f64>>,
    pub offset: Vec<Vec<f64>>,
    pub set: Vec<Vec<bool>>,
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
    fn allocate(&mut self, n: usize) {
        self.n = n;
        for t in [
            &mut self.d0,
            &mut self.alpha,
            &mut self.r0,
            &mut self.morse1,
            &mut self.cut,
            &mut self.cutsq,
            &mut self.offset,
        ] {
            *t = table(n);
        }
        self.set = vec![vec![false; n + 1]; n + 1];
    }
    fn ij(&self, i: usize, j: usize) -> MorseIJ {
        MorseIJ {
            d0: self.d0[i][j],
            alpha: self.alpha[i][j],
            r0: self.r0[i][j],
            morse1: self.morse1[i][j],
            offset: self.offset[i][j],
        }
    }
}

impl PairStyle for Morse {
    fn name(&self) -> &str {
        "morse"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.len() != 1 {
            return Err(CmdError::new(
                "Illegal pair_style morse command: expected one global cutoff",
            ));
        }
        self.cut_global = num(&args[0])?;
        if self.n != ntypes || self.set.is_empty() {
            self.allocate(ntypes);
        } else {
            for i in 1..=self.n {
                for j in i..=self.n {
                    if self.set[i][j] {
                        self.cut[i][j] = self.cut_global;
                    }
                }
            }
        }
        Ok(())
    }
    fn coeff(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        args: &[String],
    ) -> CmdResult {
        if args.len() < 3 || args.len() > 4 {
            return Err(CmdError::new(format!(
                "Incorrect args for pair coefficients: pair morse takes D0 alpha r0 [rc], got {} values",
                args.len()
            )));
        }
        if self.n < ihi.max(jhi) {
            let cg = self.cut_global;
            self.allocate(ihi.max(jhi));
            self.cut_global = cg;
        }
        let d0 = num(&args[0])?;
        let alpha = num(&args[1])?;
        let r0 = num(&args[2])?;
        let c = match args.get(3) {
            Some(w) => num(w)?,
            None => self.cut_global,
        };
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.d0[i][j] = d0;
                self.alpha[i][j] = alpha;
                self.r0[i][j] = r0;
                self.cut[i][j] = c;
                self.set[i][j] = true;
                count += 1;
            }
        }
        if count == 0 {
            return Err(CmdError::new("Incorrect args for pair coefficients"));
        }
        Ok(())
    }
    fn modify_params(&mut self, args: &[String]) -> CmdResult {
        // morse does not mix (every I,J is set) and has no tail correction
        self.m.apply(args)
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (i, j) = (i.min(j), i.max(j));
        if i < 1 || j > self.n || !self.set[i][j] {
            return Err(not_set_error(&self.set, self.n));
        }
        self.morse1[i][j] = 2.0 * self.d0[i][j] * self.alpha[i][j];
        self.offset[i][j] = if self.m.shift {
            let alpha_dr = -self.alpha[i][j] * (self.cut[i][j] - self.r0[i][j]);
            self.d0[i][j] * ((2.0 * alpha_dr).exp() - 2.0 * alpha_dr.exp())
        } else {
            0.0
        };
        for t in [
            &mut self.d0,
            &mut self.alpha,
            &mut self.r0,
            &mut self.morse1,
            &mut self.offset,
            &mut self.cut,
        ] {
            t[j][i] = t[i][j];
        }
        let c = self.cut[i][j];
        self.cutsq[i][j] = c * c;
        self.cutsq[j][i] = c * c;
        Ok(c)
    }
    /// PairMorse::extract: `d0`, `r0`, `alpha`.
    fn extract(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        match name {
            "d0" => Some(&mut self.d0),
            "r0" => Some(&mut self.r0),
            "alpha" => Some(&mut self.alpha),
            _ => None,
        }
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        a >= 1 && b <= self.n && self.set[a][b]
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let special_lj = env.special_lj;
        let this = &*self;
        let evdwl = pair_loop(atoms, &lists.half, env.nthreads, |i, jw, r, acc| {
            let factor_lj = special_lj[sbmask(jw)];
            let j = (jw & NEIGHMASK) as usize;
            let (xi, xj) = (r.x[i], r.x[j]);
            let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
            let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
            let (it, jt) = (r.typ[i], r.typ[j]);
            if rsq >= this.cutsq[it][jt] {
                return;
            }
            let (fpair, e) = morse_pair(rsq, this.ij(it, jt), factor_lj);
            // f[i] += del·fpair pair by pair, as LAMMPS does (no i-side register sum)
            for d in 0..3 {
                acc.f[i][d] += del[d] * fpair;
                acc.f[j][d] -= del[d] * fpair;
            }
            acc.evdwl += e;
        });
        PairTally {
            evdwl,
            virial: None,
        }
    }
    fn energy_atom(&mut self, atoms: &Atoms, lists: &Lists, env: &PairEnv, eatom: &mut [f64]) {
        let list = &lists.half;
        let (x, typ) = (&atoms.x, &atoms.typ);
        for i in 0..list.inum() {
            let (xi, it) = (x[i], typ[i]);
            for &jw in list.of(i) {
                let factor_lj = env.special_lj[sbmask(jw)];
                let j = (jw & NEIGHMASK) as usize;
                let xj = x[j];
                let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                let jt = typ[j];
                if rsq >= self.cutsq[it][jt] {
                    continue;
                }
                let (_, e) = morse_pair(rsq, self.ij(it, jt), factor_lj);
                eatom[i] += 0.5 * e;
                eatom[j] += 0.5 * e;
            }
        }
    }
    fn restart_info(&self) -> bool {
        true
    }
    /// PairMorse::write_restart: settings (cut_global, offset_flag, mix_flag), then for each
    /// I <= J the set flag and, when set, d0, alpha, r0, cut.
    fn write_restart(&self, w: &mut RestartWriter) {
        w.double(self.cut_global);
        w.int(i32::from(self.m.shift));
        w.int(self.m.mix.code());
        for i in 1..=self.n {
            for j in i..=self.n {
                w.int(i32::from(self.set[i][j]));
                if self.set[i][j] {
                    w.double(self.d0[i][j]);
                    w.double(self.alpha[i][j]);
                    w.double(self.r0[i][j]);
                    w.double(self.cut[i][j]);
                }
            }
        }
    }
    fn read_restart(&mut self, r: &mut RestartReader, ntypes: usize) -> Result<(), String> {
        self.allocate(ntypes);
        self.cut_global = r.double()?;
        self.m.shift = r.int()? != 0;
        let mix = r.int()?;
        self.m.mix = Mix::from_code(mix).ok_or(format!("unknown pair mix flag {mix}"))?;
        for i in 1..=ntypes {
            for j in i..=ntypes {
                let set = r.int()?;
                self.set[i][j] = set != 0;
                if set != 0 {
                    self.d0[i][j] = r.double()?;
                    self.alpha[i][j] = r.double()?;
                    self.r0[i][j] = r.double()?;
                    self.cut[i][j] = r.double()?;
                }
            }
        }
        Ok(())
    }
    fn data_coeffs(&self) -> Option<Vec<String>> {
        let g = |v: f64| crate::format::fmt_g(v, 6);
        // PairMorse::write_data: "i d0 alpha r0" (%g)
        Some(
            (1..=self.n)
                .map(|i| {
                    format!(
                        "{} {} {} {}",
                        i,
                        g(self.d0[i][i]),
                        g(self.alpha[i][i]),
                        g(self.r0[i][i])
                    )
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn shift_force_and_unset_pairs() {
        let mut p = Morse::default();
        p.settings(&w("3.0"), 2).unwrap();
        p.coeff(1, 1, 1, 1, &w("1.0 2.0 1.2")).unwrap();
        p.coeff(2, 2, 2, 2, &w("1.0 2.0 1.2")).unwrap();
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
        assert!(p.coeff(1, 1, 1, 1, &w("1.0 2.0")).is_err());
    }
}
