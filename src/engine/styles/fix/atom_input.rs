//! The per-atom inputs of fix ave/atom and fix store/state: an atom attribute keyword,
//! `c_ID` / `c_ID[k]`, `f_ID` / `f_ID[k]` (per-atom values of a compute or fix), `v_name`
//! (an atom-style variable), checked at the fix's creation and evaluated for the owned atoms.

use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_i64, Sim};
use crate::input::variables::VarStyle;
use std::collections::HashMap;

#[derive(Debug, Clone)]
pub enum AtomInput {
    Keyword(String),
    Compute(String, Option<usize>),
    FixRef(String, Option<usize>),
    Var(String),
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

/// An atom attribute of owned atom i (x y z xu yu zu xs ys zs ix iy iz vx vy vz fx fy fz id
/// mol type mass: `compute::atom_prop`'s values).
pub(crate) fn keyword_value(sim: &Sim, w: &str, i: usize) -> f64 {
    crate::engine::styles::compute::atom_prop(sim, w, i).unwrap_or(0.0)
}

impl AtomInput {
    /// The `c_`, `f_` or `v_` reference in `w`, its compute, fix or atom-style variable
    /// checked to exist; None for another word. `style` names the fix in the messages.
    pub fn parse_ref(sim: &Sim, w: &str, style: &str) -> CmdResult<Option<AtomInput>> {
        Ok(Some(if let Some(r) = w.strip_prefix("c_") {
            let (id, k) = parse_ref(r)?;
            if sim.find_compute(&id).is_none() {
                return Err(CmdError::at(
                    format!("Compute ID {id} for fix {style} does not exist"),
                    w,
                ));
            }
            AtomInput::Compute(id, k)
        } else if let Some(r) = w.strip_prefix("f_") {
            let (id, k) = parse_ref(r)?;
            if sim.find_fix(&id).is_none() {
                return Err(CmdError::at(
                    format!("Fix ID {id} for fix {style} does not exist"),
                    w,
                ));
            }
            AtomInput::FixRef(id, k)
        } else if let Some(r) = w.strip_prefix("v_") {
            match sim.var_style(r) {
                None => {
                    return Err(CmdError::at(
                        format!("Variable name {r} for fix {style} does not exist"),
                        w,
                    ))
                }
                Some(VarStyle::Atom) => {}
                Some(_) => {
                    return Err(CmdError::at(
                        format!("Fix {style} variable {r} is not atom-style variable"),
                        w,
                    ))
                }
            }
            AtomInput::Var(r.to_string())
        } else {
            return Ok(None);
        }))
    }

    /// The values for the owned atoms now (an atom-style variable evaluated for `groupbit`).
    pub fn values(&self, sim: &mut Sim, groupbit: u32, style: &str) -> CmdResult<Vec<f64>> {
        Ok(match self {
            AtomInput::Keyword(w) => (0..sim.atoms.nlocal)
                .map(|i| keyword_value(sim, w, i))
                .collect(),
            AtomInput::Compute(id, k) => {
                let c = sim.find_compute(id).ok_or_else(|| {
                    CmdError::new(format!("Compute ID {id} for fix {style} does not exist"))
                })?;
                sim.with_compute(c, |c, s| c.peratom(s, *k))
                    .unwrap_or_else(|| Err(CmdError::new("compute refers to itself")))?
            }
            AtomInput::FixRef(id, k) => {
                let f = sim.find_fix(id).ok_or_else(|| {
                    CmdError::new(format!("Fix ID {id} for fix {style} does not exist"))
                })?;
                sim.with_fix(f, |f, s| f.peratom(s, *k))
                    .flatten()
                    .ok_or_else(|| {
                        CmdError::new(format!(
                            "Fix {style} fix {id} does not calculate per-atom values"
                        ))
                    })?
            }
            AtomInput::Var(name) => sim.eval_atom_group(name, groupbit)?,
        })
    }
}

/// f_ID (`col` None, one value) or f_ID[k] of a fix that keeps `nv` values per atom tag,
/// for the owned atoms (0 for an atom it has none for).
pub fn by_tag(
    sim: &Sim,
    rows: &HashMap<i64, Vec<f64>>,
    nv: usize,
    col: Option<usize>,
) -> Option<Vec<f64>> {
    let k = match (col, nv) {
        (None, 1) => 0,
        (Some(c), _) if c >= 1 && c <= nv => c - 1,
        _ => return None,
    };
    Some(
        (0..sim.atoms.nlocal)
            .map(|i| rows.get(&sim.atoms.tag[i]).map_or(0.0, |r| r[k]))
            .collect(),
    )
}
