//! `compute ID group property/atom kw1 kw2 ...`: per-atom properties (a vector for one
//! keyword, an array otherwise); atoms outside the group get 0.
use super::api::Compute;
use super::{atom_prop, atom_prop_needs_sph, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct PropertyAtom {
    pub base: Base,
    pub keys: Vec<String>,
}

const KEYS: &[&str] = &[
    "id", "type", "mass", "mol", "x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "ix", "iy",
    "iz", "vx", "vy", "vz", "fx", "fy", "fz", "rho", "drho", "esph", "desph", "cv", "nbonds",
];

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let base = Base::new(sim, id, "property/atom", group)?;
    if args.is_empty() {
        return Err(CmdError::new(
            "Illegal compute property/atom command: missing argument(s)",
        ));
    }
    for a in args {
        if !KEYS.contains(&a.as_str()) {
            let e = CmdError::at(
                format!("Compute property/atom for atom property that isn't allocated: {a}"),
                a,
            );
            let e = if atom_prop_needs_sph(a) || a == "vest" {
                e
            } else {
                CmdError::at(
                    format!("Invalid keyword {a} for compute property/atom command"),
                    a,
                )
            };
            return Err(match crate::api::suggest(a, KEYS.iter().copied()) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            });
        }
        if atom_prop_needs_sph(a) && !sim.atoms.style.sph {
            return Err(CmdError::at(
                format!("Compute property/atom for atom property that isn't allocated: {a}"),
                a,
            ));
        }
        if (a == "mol" || a == "nbonds") && !sim.atoms.style.molecular {
            return Err(CmdError::at(
                format!("Compute property/atom for atom property that isn't allocated: {a}"),
                a,
            ));
        }
    }
    Ok(Box::new(PropertyAtom {
        base,
        keys: args.to_vec(),
    }))
}

impl Compute for PropertyAtom {
    super::base_methods!(base);
    fn peratom_cols(&self) -> Option<usize> {
        Some(if self.keys.len() == 1 {
            0
        } else {
            self.keys.len()
        })
    }
    fn peratom(&mut self, sim: &mut Sim, col: Option<usize>) -> CmdResult<Vec<f64>> {
        let k = match (col, self.keys.len()) {
            (None, 1) => 0,
            (Some(c), n) if c >= 1 && c <= n && n > 1 => c - 1,
            _ => {
                return Err(CmdError::new(format!(
                    "Compute {} per-atom value is accessed out-of-range",
                    self.base.id
                )))
            }
        };
        let key = &self.keys[k];
        let bit = self.base.groupbit;
        Ok((0..sim.atoms.nlocal)
            .map(|i| {
                if sim.atoms.mask[i] & bit != 0 {
                    atom_prop(sim, key, i).unwrap_or(0.0)
                } else {
                    0.0
                }
            })
            .collect())
    }
}
