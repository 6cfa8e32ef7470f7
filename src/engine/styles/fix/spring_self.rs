//! `fix ID group spring/self K [xyz|xy|xz|yz|x|y|z]` (spec §8): each group atom is tied to
//! its unwrapped position at fix creation: f −= K·dx per enabled dimension; scalar f_ID =
//! ½K Σ dx²; `fix_modify ID energy yes` adds it to pe.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{
    base, base_methods, force_hooks, illegal, unwrapped, unwrapped_by_tag, x0_restart_methods,
};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::{parse_f64, Sim};
use std::collections::HashMap;

pub struct FixSpringSelf {
    b: FixBase,
    k: f64,
    flag: [bool; 3],
    /// x0 by atom tag
    x0: HashMap<i64, V3>,
    espring: f64,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "spring/self";
    if args.is_empty() || args.len() > 2 {
        return Err(illegal(
            st,
            "expected: fix ID group spring/self K [xyz|xy|xz|yz|x|y|z]",
            args.last(),
        ));
    }
    let k = parse_f64(&args[0])?;
    if k <= 0.0 {
        return Err(CmdError::at(
            "Illegal fix spring/self command: K must be > 0",
            &args[0],
        ));
    }
    let flag = match args.get(1).map(String::as_str) {
        None | Some("xyz") => [true, true, true],
        Some("xy") => [true, true, false],
        Some("xz") => [true, false, true],
        Some("yz") => [false, true, true],
        Some("x") => [true, false, false],
        Some("y") => [false, true, false],
        Some("z") => [false, false, true],
        Some(w) => {
            return Err(CmdError::at(
                format!("Illegal fix spring/self command: unknown dimension {w}"),
                &args[1],
            )
            .hint("use xyz, xy, xz, yz, x, y or z"))
        }
    };
    let b = base(sim, id, group, st)?;
    let x0 = unwrapped_by_tag(sim, b.groupbit);
    Ok(Box::new(FixSpringSelf {
        b,
        k,
        flag,
        x0,
        espring: 0.0,
    }))
}

impl Fix for FixSpringSelf {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.x0, map);
    }
    base_methods!();
    force_hooks!();
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        self.espring = 0.0;
        for i in 0..sim.atoms.nlocal {
            if sim.atoms.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let Some(x0) = self.x0.get(&sim.atoms.tag[i]).copied() else {
                continue;
            };
            let u = unwrapped(sim, i);
            let mut dsq = 0.0;
            for d in 0..3 {
                if self.flag[d] {
                    let dx = u[d] - x0[d];
                    sim.atoms.f[i][d] -= self.k * dx;
                    dsq += dx * dx;
                }
            }
            self.espring += self.k * dsq;
        }
        self.espring *= 0.5;
        Ok(())
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.espring)
    }
    fn extensive(&self) -> bool {
        true
    }
    super::common::energy_methods!(espring, virial: false);
    // LAMMPS stores the original unwrapped positions
    x0_restart_methods!();
}
