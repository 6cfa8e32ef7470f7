//! A compute's or fix's whole global vector for formulas (`sum(c_ID)`, `v_name` vector-style
//! formulas over `c_ID` / `f_ID`): LAMMPS reads `compute->vector` / `fix->compute_vector(i)`
//! element by element.

use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

/// `kind` 'c' or 'f'; None when no compute or fix has that ID. `index` (a column of a global
/// array) is not supported.
pub fn global_vector(
    sim: &mut Sim,
    kind: char,
    id: &str,
    index: Option<usize>,
) -> Option<CmdResult<Vec<f64>>> {
    let what = if kind == 'c' { "compute" } else { "fix" };
    if index.is_some() {
        return Some(Err(CmdError::at(
            format!(
                "a column of a global array ({kind}_{id}[i]) as a vector is not supported by dmp"
            ),
            id,
        )));
    }
    let mismatched = || {
        CmdError::at(
            format!("Mismatched {what} in variable formula: {kind}_{id} has no global vector"),
            id,
        )
    };
    if kind == 'c' {
        let k = sim.find_compute(id)?;
        let r = sim.with_compute(k, |c, s| {
            let n = c.vector_len();
            if n == 0 {
                return Err(mismatched());
            }
            (1..=n)
                .map(|i| c.vector(s, i))
                .collect::<CmdResult<Vec<f64>>>()
        });
        Some(r.unwrap_or_else(|| Err(CmdError::new(format!("compute {id} refers to itself")))))
    } else {
        let k = sim.find_fix(id)?;
        let r = sim.with_fix(k, |f, s| {
            let n = f.vector_len();
            if n == 0 {
                return Err(mismatched());
            }
            (1..=n)
                .map(|i| f.vector(s, i).ok_or_else(mismatched))
                .collect::<CmdResult<Vec<f64>>>()
        });
        Some(r.unwrap_or_else(|| Err(CmdError::new(format!("fix {id} refers to itself")))))
    }
}
