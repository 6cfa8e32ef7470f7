//! `fix ID group store/state N attr... [com yes|no]`: per-atom values stored at fix creation
//! (atom attributes) and at the first run setup (c_/f_/v_ references), then every N steps
//! (N = 0: never again). Read as f_ID (one value) or f_ID[k] (several).
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods, illegal, unwrapped};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_i64, Sim};
use std::collections::HashMap;

#[derive(Debug, Clone)]
enum Attr {
    Keyword(String),
    Compute(String, Option<usize>),
    FixRef(String, Option<usize>),
    Var(String),
}

const KEYWORDS: &[&str] = &[
    "id", "mol", "type", "mass", "x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "ix", "iy",
    "iz", "vx", "vy", "vz", "fx", "fy", "fz",
];

pub struct FixStoreState {
    b: FixBase,
    nevery: u64,
    attrs: Vec<Attr>,
    com: bool,
    /// values by atom tag
    values: HashMap<i64, Vec<f64>>,
    first: bool,
}

/// Parse `c_ID`, `c_ID[i]` style references: (id, index).
pub fn parse_ref(word: &str) -> CmdResult<(String, Option<usize>)> {
    if let Some(open) = word.find('[') {
        let Some(inner) = word[open + 1..].strip_suffix(']') else {
            return Err(CmdError::at(
                format!("Illegal reference {word}: missing ]"),
                word,
            ));
        };
        let k = parse_i64(inner)?;
        if k <= 0 {
            return Err(CmdError::at(
                format!("Illegal reference index in {word}"),
                word,
            ));
        }
        Ok((word[..open].to_string(), Some(k as usize)))
    } else {
        Ok((word.to_string(), None))
    }
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "store/state";
    if args.len() < 2 {
        return Err(illegal(
            st,
            "expected: fix ID group store/state N attr ...",
            args.last(),
        ));
    }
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
        let a = if let Some(r) = w.strip_prefix("c_") {
            let (cid, k) = parse_ref(r)?;
            if sim.find_compute(&cid).is_none() {
                return Err(CmdError::at(
                    format!("Compute ID {cid} for fix store/state does not exist"),
                    w,
                ));
            }
            Attr::Compute(cid, k)
        } else if let Some(r) = w.strip_prefix("f_") {
            let (fid, k) = parse_ref(r)?;
            if sim.find_fix(&fid).is_none() {
                return Err(CmdError::at(
                    format!("Fix ID {fid} for fix store/state does not exist"),
                    w,
                ));
            }
            Attr::FixRef(fid, k)
        } else if let Some(r) = w.strip_prefix("v_") {
            match sim.var_style(r) {
                None => {
                    return Err(CmdError::at(
                        format!("Variable name {r} for fix store/state does not exist"),
                        w,
                    ))
                }
                Some(crate::input::variables::VarStyle::Atom) => {}
                Some(_) => {
                    return Err(CmdError::at(
                        format!("Fix store/state variable {r} is not atom-style variable"),
                        w,
                    ))
                }
            }
            Attr::Var(r.to_string())
        } else if KEYWORDS.contains(&w) {
            if w == "mol" && !sim.atoms.style.molecular {
                return Err(CmdError::at(
                    "Fix store/state for atom property that isn't allocated",
                    w,
                ));
            }
            Attr::Keyword(w.to_string())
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

pub(crate) fn keyword_value(sim: &Sim, w: &str, i: usize) -> f64 {
    let a = &sim.atoms;
    let lo = sim.domain.boxlo;
    let p = sim.domain.prd();
    match w {
        "xu" => unwrapped(sim, i)[0],
        "yu" => unwrapped(sim, i)[1],
        "zu" => unwrapped(sim, i)[2],
        "xs" => (a.x[i][0] - lo[0]) / p[0],
        "ys" => (a.x[i][1] - lo[1]) / p[1],
        "zs" => (a.x[i][2] - lo[2]) / p[2],
        "ix" => a.image[i][0] as f64,
        "iy" => a.image[i][1] as f64,
        "iz" => a.image[i][2] as f64,
        w => crate::engine::system::atoms::atom_value(&sim.atoms, w, i),
    }
}

impl FixStoreState {
    /// Store keyword values (`kflag`) and/or compute/fix/variable values (`cfv`).
    fn store(&mut self, sim: &mut Sim, kflag: bool, cfv: bool) -> CmdResult {
        let n = sim.atoms.nlocal;
        let nv = self.attrs.len();
        let mut cols: Vec<Option<Vec<f64>>> = Vec::with_capacity(nv);
        for a in &self.attrs {
            let col = match a {
                Attr::Keyword(w) if kflag => {
                    Some((0..n).map(|i| keyword_value(sim, w, i)).collect())
                }
                Attr::Compute(cid, k) if cfv => {
                    let c = sim.find_compute(cid).ok_or_else(|| {
                        CmdError::new(format!(
                            "Compute ID {cid} for fix store/state does not exist"
                        ))
                    })?;
                    Some(
                        sim.with_compute(c, |c, s| c.peratom(s, *k))
                            .unwrap_or_else(|| Err(CmdError::new("compute refers to itself")))?,
                    )
                }
                Attr::FixRef(fid, k) if cfv => {
                    let fx = sim.find_fix(fid).ok_or_else(|| {
                        CmdError::new(format!("Fix ID {fid} for fix store/state does not exist"))
                    })?;
                    Some(
                        sim.with_fix(fx, |f, s| f.peratom(s, *k))
                            .flatten()
                            .ok_or_else(|| {
                                CmdError::new(format!(
                                    "Fix store/state fix {fid} does not calculate per-atom values"
                                ))
                            })?,
                    )
                }
                Attr::Var(name) if cfv => Some(sim.eval_atom_group(name, self.b.groupbit)?),
                _ => None,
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
                    if let (Some(cm), Attr::Keyword(w)) = (&com, &self.attrs[k]) {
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
    base_methods!();
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        super::common::modify_energy(args, &mut self.b, false, false)
    }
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
        let nv = self.attrs.len();
        let k = match (col, nv) {
            (None, 1) => 0,
            (Some(c), _) if c >= 1 && c <= nv => c - 1,
            _ => return None,
        };
        Some(
            (0..sim.atoms.nlocal)
                .map(|i| self.values.get(&sim.atoms.tag[i]).map_or(0.0, |r| r[k]))
                .collect(),
        )
    }
}
