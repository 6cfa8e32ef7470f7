//! `pair_modify` settings a pair style keeps (LAMMPS `Pair::mix_flag`, `offset_flag`,
//! `tail_flag`) and the mixing rules of `Pair::mix_energy` / `Pair::mix_distance`.

use crate::api::{logical, CmdError, CmdResult};

/// LAMMPS's mixing rules (its enum order: GEOMETRIC = 0, ARITHMETIC = 1, SIXTHPOWER = 2, as
/// restart files store them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mix {
    #[default]
    Geometric,
    Arithmetic,
    Sixthpower,
}

impl Mix {
    pub fn code(self) -> i32 {
        match self {
            Mix::Geometric => 0,
            Mix::Arithmetic => 1,
            Mix::Sixthpower => 2,
        }
    }
    pub fn from_code(c: i32) -> Option<Mix> {
        match c {
            0 => Some(Mix::Geometric),
            1 => Some(Mix::Arithmetic),
            2 => Some(Mix::Sixthpower),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Mix::Geometric => "geometric",
            Mix::Arithmetic => "arithmetic",
            Mix::Sixthpower => "sixthpower",
        }
    }
}

/// The `pair_modify` flags one style holds.
#[derive(Clone, Copy, Debug, Default)]
pub struct PairModify {
    pub mix: Mix,
    /// `shift yes`: energies are shifted to zero at the cutoff.
    pub shift: bool,
    /// `tail yes` (long-range corrections: no style of dmp computes them)
    pub tail: bool,
    /// `neigh/trim yes|no` (a hybrid sub-style's own list cutoff, `system/sublists.rs`)
    pub trim: Option<bool>,
}

fn missing(kw: &str) -> CmdError {
    CmdError::at(
        format!("Illegal pair_modify {kw} command: missing argument(s)"),
        kw,
    )
}

impl PairModify {
    /// `Pair::modify_params` (LAMMPS 22 Jul 2025 messages): mix, shift, tail are kept; the
    /// other keywords (table, table/disp, tabinner, tabinner/disp, compute, nofdotr) are
    /// checked for their value and change nothing for the styles dmp has.
    pub fn apply(&mut self, args: &[String]) -> CmdResult {
        if args.is_empty() {
            return Err(CmdError::new("Illegal pair_modify command"));
        }
        let mut i = 0;
        while i < args.len() {
            let kw = args[i].as_str();
            let val = || {
                args.get(i + 1)
                    .map(|s| s.as_str())
                    .ok_or_else(|| missing(kw))
            };
            match kw {
                "mix" => {
                    let w = val()?;
                    self.mix = match w {
                        "geometric" => Mix::Geometric,
                        "arithmetic" => Mix::Arithmetic,
                        "sixthpower" => Mix::Sixthpower,
                        _ => {
                            return Err(CmdError::at(
                                format!("Unknown pair_modify mix argument: {w}"),
                                w,
                            ))
                        }
                    };
                    i += 2;
                }
                "shift" => {
                    self.shift = logical(val()?)?;
                    i += 2;
                }
                "tail" => {
                    self.tail = logical(val()?)?;
                    i += 2;
                }
                "compute" => {
                    if !logical(val()?)? {
                        return Err(CmdError::at(
                            "pair_modify compute no is not supported by dmp",
                            kw,
                        ));
                    }
                    i += 2;
                }
                "table" | "table/disp" => {
                    crate::engine::parse_i64(val()?)?;
                    i += 2;
                }
                "tabinner" | "tabinner/disp" => {
                    crate::engine::parse_f64(val()?)?;
                    i += 2;
                }
                "neigh/trim" => {
                    // hybrid sub-style lists only (`hybrid.rs` reads it); checked here
                    self.trim = Some(logical(val()?)?);
                    i += 2;
                }
                "nofdotr" => i += 1,
                w => return Err(CmdError::at(format!("Unknown pair_modify keyword: {w}"), w)),
            }
        }
        if self.shift && self.tail {
            return Err(CmdError::new(
                "Cannot have both pair_modify shift and tail set to yes",
            ));
        }
        Ok(())
    }

    /// `Pair::mix_energy`
    pub fn mix_energy(&self, eps1: f64, eps2: f64, sig1: f64, sig2: f64) -> f64 {
        match self.mix {
            Mix::Geometric | Mix::Arithmetic => (eps1 * eps2).sqrt(),
            Mix::Sixthpower => {
                2.0 * (eps1 * eps2).sqrt() * sig1.powf(3.0) * sig2.powf(3.0)
                    / (sig1.powf(6.0) + sig2.powf(6.0))
            }
        }
    }

    /// `Pair::mix_distance`
    pub fn mix_distance(&self, sig1: f64, sig2: f64) -> f64 {
        match self.mix {
            Mix::Geometric => (sig1 * sig2).sqrt(),
            Mix::Arithmetic => 0.5 * (sig1 + sig2),
            Mix::Sixthpower => (0.5 * (sig1.powf(6.0) + sig2.powf(6.0))).powf(1.0 / 6.0),
        }
    }
}

/// LAMMPS's "All pair coeffs are not set. Status:" error, with its table of which I <= J are
/// set (Info::get_pair_coeff_status).
pub fn not_set_error(set: &[Vec<bool>], n: usize) -> CmdError {
    let mut msg = String::from("All pair coeffs are not set. Status:");
    for i in 1..=n {
        for j in i..=n {
            let s = set.get(i).and_then(|r| r.get(j)).copied().unwrap_or(false);
            msg.push_str(&format!(
                "\n{i:6} {j:6}: {}",
                if s { "is set" } else { "is not set" }
            ));
        }
    }
    CmdError::new(msg)
}

/// Per-type-pair tables (1-based, (n+1)²) every Lennard-Jones-like style keeps.
pub fn table(n: usize) -> Vec<Vec<f64>> {
    vec![vec![0.0; n + 1]; n + 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::api::words;

    #[test]
    fn keywords_and_rules() {
        let mut m = PairModify::default();
        m.apply(&words("shift yes mix arithmetic")).unwrap();
        assert!(m.shift);
        assert_eq!(m.mix, Mix::Arithmetic);
        assert_eq!(m.mix_distance(1.0, 2.0), 1.5);
        assert_eq!(m.mix_energy(1.0, 4.0, 1.0, 2.0), 2.0);
        m.apply(&words("mix geometric")).unwrap();
        assert_eq!(m.mix_distance(1.0, 4.0), 2.0);
        m.apply(&words("mix sixthpower")).unwrap();
        assert!((m.mix_distance(1.0, 1.0) - 1.0).abs() < 1e-15);
        assert!(m.apply(&words("shift maybe")).is_err());
        assert!(m.apply(&words("mix")).is_err());
        assert!(m.apply(&words("bogus 1")).is_err());
    }
}
