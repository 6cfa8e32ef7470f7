//! `pair_style zero rc [nocoeff]` — computes nothing; gives type pairs a cutoff so they enter
//! the neighbor list (and ghosts reach far enough).

use super::api::{PairEnv, PairStyle, PairTally, TypePairs};
use super::sph_coeffs::PairTable;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::Lists;

#[derive(Default)]
pub struct Zero {
    cut_global: f64,
    nocoeff: bool,
    t: PairTable,
}

impl PairStyle for Zero {
    fn name(&self) -> &str {
        "zero"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.is_empty() || args.len() > 3 {
            return Err("Illegal pair_style zero command: expected rc [nocoeff] [full]".into());
        }
        self.cut_global = crate::engine::parse_f64(&args[0])?;
        self.nocoeff = args[1..].iter().any(|a| a == "nocoeff");
        if let Some(bad) = args[1..].iter().find(|a| *a != "nocoeff" && *a != "full") {
            return Err(CmdError::at(
                format!("Illegal pair_style zero keyword {bad}"),
                bad.as_str(),
            ));
        }
        self.t = PairTable::new(ntypes);
        Ok(())
    }
    fn coeff(&mut self, ij: TypePairs, args: &[String]) -> CmdResult {
        if args.len() > 1 && !self.nocoeff {
            return Err("Incorrect args for pair coefficients: pair zero takes [rc]".into());
        }
        let cut = if !args.is_empty() && !self.nocoeff {
            crate::engine::parse_f64(&args[0])?
        } else {
            self.cut_global
        };
        self.t.assign(ij, 0.0, cut)
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (a, b) = (i.min(j), i.max(j));
        if !self.t.set[a][b] {
            // zero mixes: cut = mix of the ii and jj cutoffs when both set
            if self.t.set[a][a] && self.t.set[b][b] {
                self.t.cut[a][b] = (self.t.cut[a][a] * self.t.cut[b][b]).sqrt();
                self.t.set[a][b] = true;
            } else {
                return Err("All pair zero coeffs are not set".into());
            }
        }
        self.t.init_one(i, j, "zero", true)
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        self.t.is_set(i, j)
    }
    fn force_free(&self) -> bool {
        true
    }
    fn compute(&mut self, _atoms: &mut Atoms, _lists: &Lists, _env: &PairEnv) -> PairTally {
        PairTally::default()
    }
}
