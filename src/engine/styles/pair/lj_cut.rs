//! `pair_style lj/cut rc_global` — `pair_coeff I J epsilon sigma [rc]`,
//! E = 4ε[(σ/r)¹² − (σ/r)⁶] − offset for r < rc (LAMMPS PairLJCut, its operations in its
//! order). `pair_modify shift yes` subtracts E(rc); unset I,J mix from I,I and J,J by the
//! `pair_modify mix` rule (geometric by default). Scaled by special_lj for bonded pairs.
#![allow(clippy::needless_range_loop)]

use super::accum::pair_loop;
use super::api::{num, PairEnv, PairStyle, PairTally};
use super::mixing::{not_set_error, table, Mix, PairModify};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{sbmask, Lists, NEIGHMASK};
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

#[derive(Default)]
pub struct LjCut {
    pub cut_global: f64,
    pub n: usize,
    pub m: PairModify,
    pub epsilon: Vec<Vec<f64>>,
    pub sigma: Vec<Vec<f64>>,
    pub cut: Vec<Vec<f64>>,
    pub cutsq: Vec<Vec<f64>>,
    pub lj: [Vec<Vec<f64>>; 4],
    pub offset: Vec<Vec<f64>>,
    pub set: Vec<Vec<bool>>,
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
    fn allocate(&mut self, n: usize) {
        self.n = n;
        for t in [
            &mut self.epsilon,
            &mut self.sigma,
            &mut self.cut,
            &mut self.cutsq,
            &mut self.offset,
        ] {
            *t = table(n);
        }
        for t in self.lj.iter_mut() {
            *t = table(n);
        }
        self.set = vec![vec![false; n + 1]; n + 1];
    }
    fn coeffs(&self, it: usize, jt: usize) -> [f64; 4] {
        [
            self.lj[0][it][jt],
            self.lj[1][it][jt],
            self.lj[2][it][jt],
            self.lj[3][it][jt],
        ]
    }
}

impl PairStyle for LjCut {
    fn name(&self) -> &str {
        "lj/cut"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.len() != 1 {
            return Err(CmdError::new(
                "Illegal pair_style lj/cut command: expected one global cutoff",
            ));
        }
        self.cut_global = num(&args[0])?;
        if self.n != ntypes || self.set.is_empty() {
            self.allocate(ntypes);
        } else {
            // re-issued: explicitly set cutoffs take the new global value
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
        if args.len() < 2 || args.len() > 3 {
            return Err(CmdError::new(format!(
                "Incorrect args for pair coefficients: pair lj/cut takes epsilon sigma [rc], got {} values",
                args.len()
            )));
        }
        if self.n < ihi.max(jhi) {
            let cg = self.cut_global;
            self.allocate(ihi.max(jhi));
            self.cut_global = cg;
        }
        let eps = num(&args[0])?;
        let sig = num(&args[1])?;
        let c = match args.get(2) {
            Some(w) => num(w)?,
            None => self.cut_global,
        };
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.epsilon[i][j] = eps;
                self.sigma[i][j] = sig;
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
        self.m.apply(args)?;
        if self.m.tail {
            return Err(CmdError::new(
                "pair_modify tail yes (long-range correction) is not supported by dmp for pair style lj/cut",
            ));
        }
        Ok(())
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (i, j) = (i.min(j), i.max(j));
        if i < 1 || j > self.n || !self.set[i][i] || !self.set[j][j] {
            return Err(not_set_error(&self.set, self.n));
        }
        if !self.set[i][j] {
            self.epsilon[i][j] = self.m.mix_energy(
                self.epsilon[i][i],
                self.epsilon[j][j],
                self.sigma[i][i],
                self.sigma[j][j],
            );
            self.sigma[i][j] = self.m.mix_distance(self.sigma[i][i], self.sigma[j][j]);
            self.cut[i][j] = self.m.mix_distance(self.cut[i][i], self.cut[j][j]);
        }
        let (eps, sig, c) = (self.epsilon[i][j], self.sigma[i][j], self.cut[i][j]);
        let v = [
            48.0 * eps * sig.powf(12.0),
            24.0 * eps * sig.powf(6.0),
            4.0 * eps * sig.powf(12.0),
            4.0 * eps * sig.powf(6.0),
        ];
        let off = if self.m.shift && c > 0.0 {
            let ratio = sig / c;
            4.0 * eps * (ratio.powf(12.0) - ratio.powf(6.0))
        } else {
            0.0
        };
        for k in 0..4 {
            self.lj[k][i][j] = v[k];
            self.lj[k][j][i] = v[k];
        }
        self.offset[i][j] = off;
        self.offset[j][i] = off;
        self.cut[j][i] = c;
        self.cutsq[i][j] = c * c;
        self.cutsq[j][i] = c * c;
        Ok(c)
    }
    /// PairLJCut::extract: `epsilon`, `sigma`.
    fn extract(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        match name {
            "epsilon" => Some(&mut self.epsilon),
            "sigma" => Some(&mut self.sigma),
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
            let (fpair, e) = lj_pair(rsq, this.coeffs(it, jt), this.offset[it][jt], factor_lj);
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
                let (_, e) = lj_pair(rsq, self.coeffs(it, jt), self.offset[it][jt], factor_lj);
                eatom[i] += 0.5 * e;
                eatom[j] += 0.5 * e;
            }
        }
    }
    fn restart_info(&self) -> bool {
        true
    }
    /// PairLJCut::write_restart: settings (cut_global, offset_flag, mix_flag, tail_flag), then
    /// for each I <= J the set flag and, when set, epsilon, sigma, cut.
    fn write_restart(&self, w: &mut RestartWriter) {
        w.double(self.cut_global);
        w.int(i32::from(self.m.shift));
        w.int(self.m.mix.code());
        w.int(i32::from(self.m.tail));
        for i in 1..=self.n {
            for j in i..=self.n {
                w.int(i32::from(self.set[i][j]));
                if self.set[i][j] {
                    w.double(self.epsilon[i][j]);
                    w.double(self.sigma[i][j]);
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
        if r.int()? != 0 {
            return Err("pair lj/cut with tail corrections is not supported by dmp".into());
        }
        for i in 1..=ntypes {
            for j in i..=ntypes {
                let set = r.int()?;
                self.set[i][j] = set != 0;
                if set != 0 {
                    self.epsilon[i][j] = r.double()?;
                    self.sigma[i][j] = r.double()?;
                    self.cut[i][j] = r.double()?;
                }
            }
        }
        Ok(())
    }
    fn data_coeffs(&self) -> Option<Vec<String>> {
        let g = |v: f64| crate::format::fmt_g(v, 6);
        // PairLJCut::write_data: "i epsilon sigma" (%g)
        Some(
            (1..=self.n)
                .map(|i| format!("{} {} {}", i, g(self.epsilon[i][i]), g(self.sigma[i][i])))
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
    fn mixing_shift_and_force() {
        let mut p = LjCut::default();
        p.settings(&w("2.5"), 2).unwrap();
        p.coeff(1, 1, 1, 1, &w("1.0 1.0")).unwrap();
        p.coeff(2, 2, 2, 2, &w("4.0 2.0 3.0")).unwrap();
        p.modify_params(&w("shift yes mix arithmetic")).unwrap();
        assert_eq!(p.init_one(1, 1).unwrap(), 2.5);
        assert_eq!(p.init_one(2, 2).unwrap(), 3.0);
        assert_eq!(p.init_one(1, 2).unwrap(), 2.75);
        assert_eq!(p.epsilon[1][2], 2.0);
        assert_eq!(p.sigma[1][2], 1.5);
        // shifted energy is zero at the cutoff
        let rc: f64 = 2.5;
        let (_, e) = lj_pair(rc * rc, p.coeffs(1, 1), p.offset[1][1], 1.0);
        assert!(e.abs() < 1e-15, "{e}");
        // force is −dE/dr
        for r in [0.95f64, 1.12, 1.7] {
            let e = |r: f64| lj_pair(r * r, p.coeffs(1, 1), p.offset[1][1], 1.0).1;
            let (fpair, _) = lj_pair(r * r, p.coeffs(1, 1), p.offset[1][1], 1.0);
            let h = 1e-6;
            let dedr = (e(r + h) - e(r - h)) / (2.0 * h);
            assert!((fpair * r + dedr).abs() < 1e-6 * dedr.abs().max(1.0), "{r}");
        }
        assert!(p.modify_params(&w("tail yes")).is_err());
        let mut q = LjCut::default();
        q.settings(&w("2.5"), 2).unwrap();
        q.coeff(1, 1, 1, 1, &w("1.0 1.0")).unwrap();
        assert!(q.init_one(1, 2).is_err());
        assert!(q.coeff(1, 1, 1, 1, &w("1.0")).is_err());
    }
}
