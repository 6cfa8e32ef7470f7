//! The per-atom inputs of fix ave/atom and fix store/state: an atom attribute keyword,
//! `c_ID` / `c_ID[k]`, `f_ID` / `f_ID[k]` (per-atom values of a compute or fix), `v_name`
//! (an atom-style variable), checked at the fix's creation and evaluated for the owned atoms.

use super::common::unwrapped;
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_i64, Sim};
use crate::input::variables::VarStyle;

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
/// mol type mass).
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
