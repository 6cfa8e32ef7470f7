//! `fix ID group viscous gamma [scale type ratio]...`: f −= γ_type·v (a force, spec §8).
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{arg, base, base_methods, force_hooks, illegal, unknown_keyword};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_f64, parse_i64, Sim};

pub struct FixViscous {
    b: FixBase,
    /// γ per type (index 1..=ntypes)
    gamma: Vec<f64>,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "viscous";
    if args.is_empty() {
        return Err(illegal(
            st,
            "expected: fix ID group viscous gamma [scale type ratio]",
            None,
        ));
    }
    let g = parse_f64(&args[0])?;
    let mut gamma = vec![g; sim.atoms.ntypes + 1];
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "scale" => {
                let tw = arg(args, i + 1, st, "scale type")?;
                let rw = arg(args, i + 2, st, "scale ratio")?;
                let t = parse_i64(tw)?;
                if t <= 0 || t as usize > sim.atoms.ntypes {
                    return Err(CmdError::at(
                        format!("Atom type {t} for fix viscous is out of range"),
                        tw,
                    ));
                }
                gamma[t as usize] = g * parse_f64(rw)?;
                i += 3;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    Ok(Box::new(FixViscous {
        b: base(sim, id, group, st)?,
        gamma,
    }))
}

impl Fix for FixViscous {
    base_methods!();
    force_hooks!();
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit != 0 {
                let g = self.gamma.get(a.typ[i]).copied().unwrap_or(0.0);
                for d in 0..3 {
                    a.f[i][d] -= g * a.v[i][d];
                }
            }
        }
        Ok(())
    }
}
