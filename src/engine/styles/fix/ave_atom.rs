//! `fix ID group ave/atom Nevery Nrepeat Nfreq values...`: per-atom values (x y z vx vy vz
//! fx fy fz xu yu zu, c_ID, c_ID[i], f_ID, f_ID[i], v_name) averaged over Nrepeat samples
//! taken every Nevery steps, refreshed every Nfreq steps. f_ID (one value) or f_ID[k].
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::ave_time::{nextvalid, parse_freq};
use super::common::{base, base_methods, illegal};
use super::store_state::{keyword_value, parse_ref};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use std::collections::HashMap;

#[derive(Debug, Clone)]
enum Val {
    Keyword(String),
    Compute(String, Option<usize>),
    FixRef(String, Option<usize>),
    Var(String),
}

const KEYWORDS: &[&str] = &[
    "x", "y", "z", "xu", "yu", "zu", "vx", "vy", "vz", "fx", "fy", "fz",
];

pub struct FixAveAtom {
    b: FixBase,
    nevery: u64,
    nrepeat: u64,
    nfreq: u64,
    values: Vec<Val>,
    /// by atom tag
    array: HashMap<i64, Vec<f64>>,
    nvalid: u64,
    nvalid_last: Option<u64>,
    irepeat: u64,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "ave/atom";
    if args.len() < 4 {
        return Err(illegal(
            st,
            "expected: fix ID group ave/atom Nevery Nrepeat Nfreq value ...",
            args.last(),
        ));
    }
    let (nevery, nrepeat, nfreq) = parse_freq(args, st)?;
    let mut values = Vec::new();
    for w in &args[3..] {
        let v = if let Some(r) = w.strip_prefix("c_") {
            let (id, k) = parse_ref(r)?;
            if sim.find_compute(&id).is_none() {
                return Err(CmdError::at(
                    format!("Compute ID {id} for fix ave/atom does not exist"),
                    w,
                ));
            }
            Val::Compute(id, k)
        } else if let Some(r) = w.strip_prefix("f_") {
            let (id, k) = parse_ref(r)?;
            if sim.find_fix(&id).is_none() {
                return Err(CmdError::at(
                    format!("Fix ID {id} for fix ave/atom does not exist"),
                    w,
                ));
            }
            Val::FixRef(id, k)
        } else if let Some(r) = w.strip_prefix("v_") {
            match sim.var_style(r) {
                None => {
                    return Err(CmdError::at(
                        format!("Variable name {r} for fix ave/atom does not exist"),
                        w,
                    ))
                }
                Some(crate::input::variables::VarStyle::Atom) => {}
                Some(_) => {
                    return Err(CmdError::at(
                        format!("Fix ave/atom variable {r} is not atom-style variable"),
                        w,
                    ))
                }
            }
            Val::Var(r.to_string())
        } else if KEYWORDS.contains(&w.as_str()) {
            Val::Keyword(w.clone())
        } else {
            return Err(CmdError::at(
                format!("Invalid fix ave/atom argument: {w}"),
                w,
            ));
        };
        values.push(v);
    }
    Ok(Box::new(FixAveAtom {
        b: base(sim, id, group, st)?,
        nevery,
        nrepeat,
        nfreq,
        values,
        array: HashMap::new(),
        nvalid: nextvalid(sim.ntimestep, nevery, nrepeat, nfreq, 0),
        nvalid_last: None,
        irepeat: 0,
    }))
}

impl FixAveAtom {
    fn sample(&mut self, sim: &mut Sim) -> CmdResult {
        let step = sim.ntimestep;
        if self.nvalid_last.is_some_and(|l| step < l) || step > self.nvalid {
            return Err(CmdError::new("Invalid timestep reset for fix ave/atom"));
        }
        if step != self.nvalid {
            return Ok(());
        }
        self.nvalid_last = Some(self.nvalid);
        let n = sim.atoms.nlocal;
        let nv = self.values.len();
        if self.irepeat == 0 {
            self.array.clear();
        }
        let mut cols = Vec::with_capacity(nv);
        for v in &self.values {
            let col: Vec<f64> = match v {
                Val::Keyword(w) => (0..n).map(|i| keyword_value(sim, w, i)).collect(),
                Val::Compute(id, k) => {
                    let c = sim.find_compute(id).ok_or_else(|| {
                        CmdError::new(format!("Compute ID {id} for fix ave/atom does not exist"))
                    })?;
                    sim.with_compute(c, |c, s| c.peratom(s, *k))
                        .unwrap_or_else(|| Err(CmdError::new("compute refers to itself")))?
                }
                Val::FixRef(id, k) => {
                    let f = sim.find_fix(id).ok_or_else(|| {
                        CmdError::new(format!("Fix ID {id} for fix ave/atom does not exist"))
                    })?;
                    sim.with_fix(f, |f, s| f.peratom(s, *k))
                        .flatten()
                        .ok_or_else(|| {
                            CmdError::new(format!(
                                "Fix ave/atom fix {id} does not calculate per-atom values"
                            ))
                        })?
                }
                Val::Var(name) => sim.eval_atom_group(name, self.b.groupbit)?,
            };
            cols.push(col);
        }
        for i in 0..n {
            let row = self
                .array
                .entry(sim.atoms.tag[i])
                .or_insert_with(|| vec![0.0; nv]);
            if sim.atoms.mask[i] & self.b.groupbit != 0 {
                for (k, c) in cols.iter().enumerate() {
                    row[k] += c.get(i).copied().unwrap_or(0.0);
                }
            }
        }
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return Ok(());
        }
        self.irepeat = 0;
        self.nvalid = step + self.nfreq - (self.nrepeat - 1) * self.nevery;
        let r = self.nrepeat as f64;
        for row in self.array.values_mut() {
            row.iter_mut().for_each(|v| *v /= r);
        }
        Ok(())
    }
}

impl Fix for FixAveAtom {
    base_methods!();
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        super::common::modify_energy(args, &mut self.b, false, false)
    }
    fn hooks(&self) -> u32 {
        hook::END_OF_STEP | hook::SETUP
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        self.sample(sim)
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        self.sample(sim)
    }
    fn peratom(&mut self, sim: &mut Sim, col: Option<usize>) -> Option<Vec<f64>> {
        let nv = self.values.len();
        let k = match (col, nv) {
            (None, 1) => 0,
            (Some(c), _) if c >= 1 && c <= nv => c - 1,
            _ => return None,
        };
        Some(
            (0..sim.atoms.nlocal)
                .map(|i| self.array.get(&sim.atoms.tag[i]).map_or(0.0, |r| r[k]))
                .collect(),
        )
    }
}
