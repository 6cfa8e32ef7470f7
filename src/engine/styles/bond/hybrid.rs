//! `bond_style hybrid s1 s2 ...` — each bond type uses one sub-style
//! (`bond_coeff T style args`, or `bond_coeff T none`: the bond exerts nothing).

use super::api::BondStyle;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

#[derive(Default)]
pub struct Hybrid {
    pub styles: Vec<Box<dyn BondStyle>>,
    /// Sub-style of each bond type; None with `none` or not yet assigned.
    pub map: Vec<Option<usize>>,
    pub none: Vec<bool>,
}

impl BondStyle for Hybrid {
    fn name(&self) -> &str {
        "hybrid"
    }
    fn settings(&mut self, args: &[String], nbondtypes: usize) -> CmdResult {
        if args.is_empty() {
            return Err(CmdError::new(
                "Illegal bond_style hybrid command: no sub-styles",
            ));
        }
        self.styles.clear();
        let mut i = 0;
        while i < args.len() {
            let name = &args[i];
            if name == "hybrid" {
                return Err(CmdError::at(
                    "Bond style hybrid cannot have hybrid as an argument",
                    name.as_str(),
                ));
            }
            if name == "none" {
                return Err(CmdError::at(
                    "Bond style hybrid cannot have none as an argument",
                    name.as_str(),
                ));
            }
            if self.styles.iter().any(|s| s.name() == name) {
                return Err(CmdError::at(
                    "Bond style hybrid cannot use same bond style twice",
                    name.as_str(),
                ));
            }
            let mut st = super::create(name)?;
            let mut j = i + 1;
            while j < args.len() && !super::registry().iter().any(|e| e.name == args[j]) {
                j += 1;
            }
            st.settings(&args[i + 1..j], nbondtypes)?;
            self.styles.push(st);
            i = j;
        }
        self.map = vec![None; nbondtypes + 1];
        self.none = vec![false; nbondtypes + 1];
        Ok(())
    }
    fn coeff(&mut self, lo: usize, hi: usize, args: &[String]) -> CmdResult {
        let Some(sub) = args.first() else {
            return Err(CmdError::new(
                "Incorrect args for bond coefficients: missing sub-style name",
            ));
        };
        if self.map.len() <= hi {
            self.map.resize(hi + 1, None);
            self.none.resize(hi + 1, false);
        }
        if sub == "none" {
            for t in lo..=hi {
                self.map[t] = None;
                self.none[t] = true;
            }
            return Ok(());
        }
        let Some(k) = self.styles.iter().position(|s| s.name() == sub) else {
            let e = CmdError::at(
                format!("Bond coeff for hybrid has invalid style: {sub}"),
                sub.as_str(),
            );
            let names: Vec<&str> = self.styles.iter().map(|s| s.name()).collect();
            return Err(match crate::api::suggest(sub, names.iter().copied()) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e.hint(format!("the hybrid sub-styles are: {}", names.join(", "))),
            });
        };
        self.styles[k].coeff(lo, hi, &args[1..])?;
        for t in lo..=hi {
            self.map[t] = Some(k);
            self.none[t] = false;
        }
        Ok(())
    }
    fn is_set(&self, t: usize) -> bool {
        self.none.get(t).copied().unwrap_or(false) || self.map.get(t).copied().flatten().is_some()
    }
    fn single(&self, t: usize, rsq: f64) -> (f64, f64) {
        match self.map[t] {
            Some(k) => self.styles[k].single(t, rsq),
            None => (0.0, 0.0),
        }
    }
    fn sub_styles(&mut self) -> Option<&mut Vec<Box<dyn BondStyle>>> {
        Some(&mut self.styles)
    }
    fn check_itype(&self, t: usize, name: &str) -> bool {
        matches!(self.map.get(t), Some(Some(k)) if self.styles[*k].name() == name)
    }
    fn init_style(&self) -> CmdResult {
        // BondHybrid::init_style
        for (k, st) in self.styles.iter().enumerate() {
            if !self.map.contains(&Some(k)) {
                return Err(CmdError::new(format!(
                    "Bond hybrid sub-style {} is not used",
                    st.name()
                ))
                .hint("assign it to a bond type with bond_coeff T NAME ..., or leave it out of bond_style hybrid"));
            }
        }
        Ok(())
    }
    /// BondHybrid::write_restart: the sub-style names only; coefficients are re-specified
    /// after read_restart, as in LAMMPS.
    fn write_restart(&self, w: &mut RestartWriter, _n: usize) -> Result<(), String> {
        w.int(self.styles.len() as i32);
        for st in &self.styles {
            w.string(st.name());
        }
        Ok(())
    }
    fn read_restart(&mut self, r: &mut RestartReader, n: usize) -> Result<(), String> {
        let k = r.count(4, "bond sub-style")?;
        let names: Vec<String> = (0..k).map(|_| r.string()).collect::<Result<_, _>>()?;
        self.settings(&names, n).map_err(|e| e.to_string())
    }
    fn equilibrium_distance(&self, t: usize) -> f64 {
        match self.map[t] {
            Some(k) => self.styles[k].equilibrium_distance(t),
            None => 0.0,
        }
    }
}
