//! `bond_style harmonic` — `bond_coeff T K r0`, E = K (r − r0)² (K holds the ½, spec §7.1).

use super::api::BondStyle;
use crate::api::{CmdError, CmdResult};
use crate::engine::parse_f64;
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

#[derive(Default)]
pub struct Harmonic {
    pub k: Vec<f64>,
    pub r0: Vec<f64>,
    pub set: Vec<bool>,
}

impl BondStyle for Harmonic {
    fn name(&self) -> &str {
        "harmonic"
    }
    fn settings(&mut self, args: &[String], nbondtypes: usize) -> CmdResult {
        if !args.is_empty() {
            return Err(CmdError::at(
                "Illegal bond_style command: harmonic takes no arguments",
                &args[0],
            ));
        }
        self.k = vec![0.0; nbondtypes + 1];
        self.r0 = vec![0.0; nbondtypes + 1];
        self.set = vec![false; nbondtypes + 1];
        Ok(())
    }
    fn coeff(&mut self, lo: usize, hi: usize, args: &[String]) -> CmdResult {
        if args.len() != 2 {
            return Err(CmdError::new(format!(
                "Incorrect args for bond coefficients: bond harmonic takes K r0, got {} values",
                args.len()
            )));
        }
        let k = parse_f64(&args[0])?;
        let r0 = parse_f64(&args[1])?;
        if self.k.len() <= hi {
            self.k.resize(hi + 1, 0.0);
            self.r0.resize(hi + 1, 0.0);
            self.set.resize(hi + 1, false);
        }
        for t in lo..=hi {
            self.k[t] = k;
            self.r0[t] = r0;
            self.set[t] = true;
        }
        Ok(())
    }
    /// BondHarmonic::extract: `k`, `r0`.
    fn extract(&mut self, name: &str) -> Option<&mut Vec<f64>> {
        match name {
            "k" => Some(&mut self.k),
            "r0" => Some(&mut self.r0),
            _ => None,
        }
    }
    fn is_set(&self, t: usize) -> bool {
        self.set.get(t).copied().unwrap_or(false)
    }
    #[inline]
    fn single(&self, t: usize, rsq: f64) -> (f64, f64) {
        let r = rsq.sqrt();
        let dr = r - self.r0[t];
        let rk = self.k[t] * dr;
        let fbond = if r > 0.0 { -2.0 * rk / r } else { 0.0 };
        (fbond, rk * dr)
    }
    fn equilibrium_distance(&self, t: usize) -> f64 {
        self.r0[t]
    }
    /// BondHarmonic::write_restart: K of every type, then r0 of every type.
    fn write_restart(&self, w: &mut RestartWriter, n: usize) -> Result<(), String> {
        let get = |v: &Vec<f64>, t: usize| v.get(t).copied().unwrap_or(0.0);
        for t in 1..=n {
            w.double(get(&self.k, t));
        }
        for t in 1..=n {
            w.double(get(&self.r0, t));
        }
        Ok(())
    }
    /// Every type counts as set afterwards, as in LAMMPS.
    fn read_restart(&mut self, r: &mut RestartReader, n: usize) -> Result<(), String> {
        let k = r.doubles(n)?;
        let r0 = r.doubles(n)?;
        self.k = std::iter::once(0.0).chain(k).collect();
        self.r0 = std::iter::once(0.0).chain(r0).collect();
        self.set = (0..=n).map(|t| t > 0).collect();
        Ok(())
    }
    fn data_coeffs(&self) -> Option<Vec<String>> {
        let g = |v: f64| crate::format::fmt_g(v, 6);
        Some(
            (1..self.k.len())
                .map(|t| format!("{} {} {}", t, g(self.k[t]), g(self.r0[t])))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_force() {
        let mut h = Harmonic::default();
        h.settings(&[], 1).unwrap();
        h.coeff(1, 1, &["100.0".into(), "0.09".into()]).unwrap();
        let (fbond, e) = h.single(1, 0.01);
        assert!(((fbond * 0.1).abs() - 2.0).abs() < 1e-12);
        assert!((e - 0.01).abs() < 1e-12);
    }
}
