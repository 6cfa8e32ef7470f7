//! `bond_style zero [nocoeff]` — bonds that exist (topology, special lists) but exert nothing.

use super::api::BondStyle;
use crate::api::{CmdError, CmdResult};
use crate::engine::parse_f64;
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

#[derive(Default)]
pub struct Zero {
    pub r0: Vec<f64>,
    pub set: Vec<bool>,
    pub nocoeff: bool,
}

impl BondStyle for Zero {
    fn name(&self) -> &str {
        "zero"
    }
    fn settings(&mut self, args: &[String], nbondtypes: usize) -> CmdResult {
        self.nocoeff = false;
        for a in args {
            if a == "nocoeff" {
                self.nocoeff = true;
            } else {
                return Err(CmdError::at(
                    format!("Illegal bond_style zero keyword {a}"),
                    a.as_str(),
                ));
            }
        }
        self.r0 = vec![0.0; nbondtypes + 1];
        self.set = vec![false; nbondtypes + 1];
        Ok(())
    }
    fn coeff(&mut self, lo: usize, hi: usize, args: &[String]) -> CmdResult {
        if args.len() > 1 && !self.nocoeff {
            return Err(CmdError::new(
                "Incorrect args for bond coefficients: bond zero takes [r0]",
            ));
        }
        let r0 = if !args.is_empty() && !self.nocoeff {
            parse_f64(&args[0])?
        } else {
            0.0
        };
        if self.r0.len() <= hi {
            self.r0.resize(hi + 1, 0.0);
            self.set.resize(hi + 1, false);
        }
        for t in lo..=hi {
            self.r0[t] = r0;
            self.set[t] = true;
        }
        Ok(())
    }
    /// BondZero::extract: `r0`.
    fn extract(&mut self, name: &str) -> Option<&mut Vec<f64>> {
        (name == "r0").then_some(&mut self.r0)
    }
    fn is_set(&self, t: usize) -> bool {
        self.set.get(t).copied().unwrap_or(false)
    }
    /// BondZero::write_restart: r0 of every type.
    fn write_restart(&self, w: &mut RestartWriter, n: usize) -> Result<(), String> {
        for t in 1..=n {
            w.double(self.r0.get(t).copied().unwrap_or(0.0));
        }
        Ok(())
    }
    fn read_restart(&mut self, r: &mut RestartReader, n: usize) -> Result<(), String> {
        self.r0 = std::iter::once(0.0).chain(r.doubles(n)?).collect();
        self.set = (0..=n).map(|t| t > 0).collect();
        Ok(())
    }
    fn single(&self, _t: usize, _rsq: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn equilibrium_distance(&self, t: usize) -> f64 {
        self.r0[t]
    }
    fn data_coeffs(&self) -> Option<Vec<String>> {
        Some(
            (1..self.r0.len())
                .map(|t| format!("{} {}", t, crate::format::fmt_g(self.r0[t], 6)))
                .collect(),
        )
    }
}
