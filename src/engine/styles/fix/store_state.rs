//! `fix ID group store/state N attr... [com yes|no]`: per-atom values stored at fix creation
//! (atom attributes) and at the first run setup (c_/f_/v_ references), then every N steps
//! (N = 0: never again). Read as f_ID (one value) or f_ID[k] (several).
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::atom_input::{by_tag, AtomInput};
use super::common::{base, base_methods, illegal, min_args, unwrapped};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_i64, Sim};
use std::collections::HashMap;

const KEYWORDS: &[&str] = &[
    "id", "mol", "type", "mass", "x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "ix", "iy",
    "iz", "vx", "vy", "vz", "fx", "fy", "fz",
];

pub struct FixStoreState {
    b: FixBase,
    nevery: u64,
    attrs: Vec<AtomInput>,
    com: bool,
    /// values by atom tag
    values: HashMap<i64, Vec<f64>>,
    first: bool,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "store/state";
    min_args(args, 2, st, "N attr ...")?;
    let n = parse_i64(&args[0])?;
    if n < 0 {
        return Err(CmdError::at(
            "Illegal fix store/state command: N must be >= 0",
            &args[0],
        ));
    }
    let mut attrs = Vec::new();
    let mut com = false;
    let mut i = 1;
    while i < args.len() {
        let w = args[i].as_str();
        if w == "com" {
            let v = super::common::arg(args, i + 1, st, "com value")?;
            com = crate::engine::parse_bool(v)?;
            i += 2;
            continue;
        }
        let a = if let Some(a) = AtomInput::parse_ref(sim, w, st)? {
            a
        } else if KEYWORDS.contains(&w) {
            if w == "mol" && !sim.atoms.style.molecular {
                return Err(CmdError::at(
                    "Fix store/state for atom property that isn't allocated",
                    w,
                ));
            }
            AtomInput::Keyword(w.to_string())
        } else {
            let e = CmdError::at(format!("Unknown fix store/state keyword: {w}"), w);
            return Err(match crate::api::suggest(w, KEYWORDS.iter().copied()) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            });
        };
        attrs.push(a);
        i += 1;
    }
    if attrs.is_empty() {
        return Err(illegal(st, "no attributes to store", args.last()));
    }
    let mut f = FixStoreState {
        b: base(sim, id, group, st)?,
        nevery: n as u64,
        attrs,
        com,
        values: HashMap::new(),
        first: true,
    };
    f.store(sim, true, false)?;
    Ok(Box::new(f))
}

impl FixStoreState {
    /// Store keyword values (`kflag`) and/or compute/fix/variable values (`cfv`).
    fn store(&mut self, sim: &mut Sim, kflag: bool, cfv: bool) -> CmdResult {
        let n = sim.atoms.nlocal;
        let nv = self.attrs.len();
        let mut cols: Vec<Option<Vec<f64>>> = Vec::with_capacity(nv);
        for a in &self.attrs {
            let due = if matches!(a, AtomInput::Keyword(_)) {
                kflag
            } else {
                cfv
            };
            let col = if due {
                Some(a.values(sim, self.b.groupbit, "store/state")?)
            } else {
                None
            };
            cols.push(col);
        }
        let com = if self.com && kflag {
            Some(mol_com(sim))
        } else {
            None
        };
        for i in 0..n {
            let tag = sim.atoms.tag[i];
            let ingroup = sim.atoms.mask[i] & self.b.groupbit != 0;
            let row = self.values.entry(tag).or_insert_with(|| vec![0.0; nv]);
            for (k, c) in cols.iter().enumerate() {
                if let Some(c) = c {
                    let mut v = if ingroup {
                        c.get(i).copied().unwrap_or(0.0)
                    } else {
                        0.0
                    };
                    if let (Some(cm), AtomInput::Keyword(w)) = (&com, &self.attrs[k]) {
                        if ingroup {
                            if let Some(c) = cm.get(&sim.atoms.molecule[i]) {
                                match w.as_str() {
                                    "x" | "xu" => v -= c[0],
                                    "y" | "yu" => v -= c[1],
                                    "z" | "zu" => v -= c[2],
                                    _ => {}
                                }
                            }
                        }
                    }
                    row[k] = v;
                }
            }
        }
        Ok(())
    }
}

/// Centre of mass (unwrapped) of each molecule ID.
fn mol_com(sim: &Sim) -> HashMap<i64, [f64; 3]> {
    let mut acc: HashMap<i64, [f64; 4]> = HashMap::new();
    for i in 0..sim.atoms.nlocal {
        let m = sim.atoms.mass_of(i);
        let u = unwrapped(sim, i);
        let e = acc.entry(sim.atoms.molecule[i]).or_insert([0.0; 4]);
        for d in 0..3 {
            e[d] += m * u[d];
        }
        e[3] += m;
    }
    acc.into_iter()
        .map(|(k, e)| (k, [e[0] / e[3], e[1] / e[3], e[2] / e[3]]))
        .collect()
}

impl Fix for FixStoreState {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.values, map);
    }
    base_methods!();
    fn hooks(&self) -> u32 {
        let mut h = hook::SETUP;
        if self.nevery > 0 {
            h |= hook::END_OF_STEP;
        }
        h
    }
    fn nevery(&self) -> u64 {
        self.nevery
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        if self.first {
            self.first = false;
            self.store(sim, false, true)?;
        }
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        self.store(sim, true, true)
    }
    // LAMMPS stores the values; the first run's setup still takes the c_/f_/v_ values anew
    fn restart_peratom_size(&self) -> usize {
        self.attrs.len()
    }
    fn restart_peratom(&self, sim: &Sim, i: usize) -> Vec<f64> {
        self.values
            .get(&sim.atoms.tag[i])
            .cloned()
            .unwrap_or_else(|| vec![0.0; self.attrs.len()])
    }
    fn restore_peratom(&mut self, tag: i64, vals: &[f64]) {
        let nv = self.attrs.len();
        if vals.len() >= nv {
            self.values.insert(tag, vals[..nv].to_vec());
        }
    }
    fn peratom(&mut self, sim: &mut Sim, col: Option<usize>) -> Option<Vec<f64>> {
        by_tag(sim, &self.values, self.attrs.len(), col)
    }
}
