//! `fix ID group ave/atom Nevery Nrepeat Nfreq values...`: per-atom values (x y z vx vy vz
//! fx fy fz xu yu zu, c_ID, c_ID[i], f_ID, f_ID[i], v_name) averaged over Nrepeat samples
//! taken every Nevery steps, refreshed every Nfreq steps. f_ID (one value) or f_ID[k].
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::atom_input::{by_tag, AtomInput};
use super::ave_time::{epoch_done, nextvalid, parse_freq};
use super::common::{base, base_methods, min_args, sample_hooks};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use std::collections::HashMap;

const KEYWORDS: &[&str] = &[
    "x", "y", "z", "xu", "yu", "zu", "vx", "vy", "vz", "fx", "fy", "fz",
];

pub struct FixAveAtom {
    b: FixBase,
    nevery: u64,
    nrepeat: u64,
    nfreq: u64,
    values: Vec<AtomInput>,
    /// by atom tag
    array: HashMap<i64, Vec<f64>>,
    nvalid: u64,
    nvalid_last: Option<u64>,
    irepeat: u64,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "ave/atom";
    min_args(args, 4, st, "Nevery Nrepeat Nfreq value ...")?;
    let (nevery, nrepeat, nfreq) = parse_freq(args, st)?;
    let mut values = Vec::new();
    for w in &args[3..] {
        let v = if let Some(v) = AtomInput::parse_ref(sim, w, st)? {
            v
        } else if KEYWORDS.contains(&w.as_str()) {
            AtomInput::Keyword(w.clone())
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
            let col = v.values(sim, self.b.groupbit, "ave/atom")?;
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
        let freq = (self.nevery, self.nrepeat, self.nfreq);
        if !epoch_done(step, freq, &mut self.irepeat, &mut self.nvalid) {
            return Ok(());
        }
        let r = self.nrepeat as f64;
        for row in self.array.values_mut() {
            row.iter_mut().for_each(|v| *v /= r);
        }
        Ok(())
    }
}

impl Fix for FixAveAtom {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.array, map);
    }
    base_methods!();
    sample_hooks!(sample);
    fn peratom(&mut self, sim: &mut Sim, col: Option<usize>) -> Option<Vec<f64>> {
        by_tag(sim, &self.array, self.values.len(), col)
    }
}
