//! `pair_style soft rc_global` — `pair_coeff I J A [rc]`, E = A [1 + cos(π r / rc)] for r < rc
//! (spec §6.1). Purely repulsive; scaled by special_lj for bonded pairs. Unset I,J mix from
//! I,I and J,J: A = sqrt(A_I A_J), rc geometric.
#![allow(clippy::needless_range_loop)]

use super::accum::pair_loop;
use super::api::{PairEnv, PairStyle, PairTally};
use super::gather::{self, RowOut};
use crate::api::{CmdError, CmdResult};
use crate::engine::parse_f64;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{sbmask, Lists, NeighList, NEIGHMASK};
use crate::engine::system::restart_io::{RestartReader, RestartWriter};
use std::f64::consts::PI;

#[derive(Default)]
pub struct Soft {
    pub cut_global: f64,
    pub n: usize,
    pub prefactor: Vec<Vec<f64>>,
    pub cut: Vec<Vec<f64>>,
    pub cutsq: Vec<Vec<f64>>,
    pub set: Vec<Vec<bool>>,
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

impl Soft {
    fn allocate(&mut self, n: usize) {
        self.n = n;
        self.prefactor = vec![vec![0.0; n + 1]; n + 1];
        self.cut = vec![vec![0.0; n + 1]; n + 1];
        self.cutsq = vec![vec![0.0; n + 1]; n + 1];
        self.set = vec![vec![false; n + 1]; n + 1];
    }
}

impl PairStyle for Soft {
    fn name(&self) -> &str {
        "soft"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.len() != 1 {
            return Err(CmdError::new(
                "Illegal pair_style soft command: expected one global cutoff",
            ));
        }
        self.cut_global = parse_f64(&args[0])?;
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
        if args.is_empty() || args.len() > 2 {
            return Err(CmdError::new(format!(
                "Incorrect args for pair coefficients: pair soft takes A [rc], got {} values",
                args.len()
            )));
        }
        if self.n < ihi.max(jhi) {
            let cg = self.cut_global;
            self.allocate(ihi.max(jhi));
            self.cut_global = cg;
        }
        let a = parse_f64(&args[0])?;
        let c = if args.len() == 2 {
            parse_f64(&args[1])?
        } else {
            self.cut_global
        };
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.prefactor[i][j] = a;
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
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (a, b) = (i.min(j), i.max(j));
        if a < 1 || b > self.n {
            return Err(CmdError::new("All pair coeffs are not set"));
        }
        if !self.set[a][b] {
            if !(self.set[a][a] && self.set[b][b]) {
                return Err(CmdError::new("All pair coeffs are not set"));
            }
            self.prefactor[a][b] = (self.prefactor[a][a] * self.prefactor[b][b]).sqrt();
            self.cut[a][b] = (self.cut[a][a] * self.cut[b][b]).sqrt();
        }
        self.prefactor[b][a] = self.prefactor[a][b];
        self.cut[b][a] = self.cut[a][b];
        let c = self.cut[a][b];
        self.cutsq[a][b] = c * c;
        self.cutsq[b][a] = c * c;
        Ok(c)
    }
    /// PairSoft::extract: `a` (the prefactor table).
    fn extract(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        (name == "a").then_some(&mut self.prefactor)
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        a >= 1 && b <= self.n && self.set[a][b]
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
        let (pre, cut, cutsq) = (&self.prefactor, &self.cut, &self.cutsq);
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
            let (fpair, e) = soft_pair(rsq, cut[it][jt], pre[it][jt], factor_lj);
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
    fn energy_atom(&mut self, atoms: &Atoms, lists: &Lists, env: &PairEnv, eatom: &mut [f64]) {
        // the pairs, cutoff test and energy of `compute` (PairSoft::compute + ev_tally)
        let list = &lists.half;
        let (x, typ) = (&atoms.x, &atoms.typ);
        for i in 0..list.inum() {
            let xi = x[i];
            let it = typ[i];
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
                let arg = PI * rsq.sqrt() / self.cut[it][jt];
                let evdwl = factor_lj * self.prefactor[it][jt] * (1.0 + arg.cos());
                let half = 0.5 * evdwl;
                eatom[i] += half;
                eatom[j] += half;
            }
        }
    }
    fn restart_info(&self) -> bool {
        true
    }
    /// PairSoft::write_restart: settings (cut_global, mix flag) then, for each I <= J, the
    /// set flag and, when set, prefactor and cutoff.
    fn write_restart(&self, w: &mut RestartWriter) {
        w.double(self.cut_global);
        w.int(0); // mix geometric
        for i in 1..=self.n {
            for j in i..=self.n {
                w.int(i32::from(self.set[i][j]));
                if self.set[i][j] {
                    w.double(self.prefactor[i][j]);
                    w.double(self.cut[i][j]);
                }
            }
        }
    }
    fn read_restart(&mut self, r: &mut RestartReader, ntypes: usize) -> Result<(), String> {
        self.allocate(ntypes);
        self.cut_global = r.double()?;
        let mix = r.int()?;
        if mix != 0 {
            return Err(format!(
                "pair_modify mix {mix} is not supported by dmp (geometric only)"
            ));
        }
        for i in 1..=ntypes {
            for j in i..=ntypes {
                let set = r.int()?;
                self.set[i][j] = set != 0;
                if set != 0 {
                    self.prefactor[i][j] = r.double()?;
                    self.cut[i][j] = r.double()?;
                }
            }
        }
        Ok(())
    }
    fn data_coeffs(&self) -> Option<Vec<String>> {
        let g = |v: f64| crate::format::fmt_g(v, 6);
        Some(
            (1..=self.n)
                // PairSoft::write_data: "i A" per type (%g), no cutoff.
                .map(|i| format!("{} {}", i, g(self.prefactor[i][i])))
                .collect(),
        )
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
        let (pre, cut, cutsq) = (&self.prefactor, &self.cut, &self.cutsq);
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
                let j = (jw & NEIGHMASK) as usize;
                let xj = x[j];
                let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                let jt = typ[j];
                if rsq >= cutsq[it][jt] {
                    continue;
                }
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

    #[test]
    fn mixing_rules() {
        let mut s = Soft::default();
        s.settings(&["0.15".into()], 2).unwrap();
        s.coeff(1, 1, 1, 1, &["5.0".into()]).unwrap();
        s.coeff(2, 2, 2, 2, &["20.0".into(), "0.6".into()]).unwrap();
        assert_eq!(s.init_one(1, 1).unwrap(), 0.15);
        let c12 = s.init_one(1, 2).unwrap();
        assert!((c12 - (0.15f64 * 0.6).sqrt()).abs() < 1e-15);
        assert!((s.prefactor[1][2] - 10.0).abs() < 1e-14);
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
        s.coeff(1, 1, 1, 1, &["2.0".into()]).unwrap();
        s.coeff(2, 2, 2, 2, &["3.0".into(), "0.8".into()]).unwrap();
        s.coeff(3, 3, 3, 3, &["4.0".into()]).unwrap();
        for i in 1..=3 {
            s.init_one(i, i).unwrap();
        }
        assert_eq!(s.data_coeffs().unwrap(), vec!["1 2", "2 3", "3 4"]);
    }
}
