//! `fix ID group setforce fx fy fz [region R]` (spec §8): each component a constant, an
//! equal- or atom-style `v_name`, or `NULL` (left unchanged). The vector f_ID[1..3] is the
//! total group force before it was overwritten.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods, Evaluated, RegionSel, Val};
use crate::api::CmdResult;
use crate::engine::Sim;

pub struct FixSetForce {
    b: FixBase,
    vals: [Val; 3],
    region: RegionSel,
    foriginal: [f64; 3],
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "setforce";
    let (vals, region) = super::common::parse_xyz_region(sim, st, args)?;
    Ok(Box::new(FixSetForce {
        b: base(sim, id, group, st)?,
        vals,
        region,
        foriginal: [0.0; 3],
    }))
}

impl Fix for FixSetForce {
    base_methods!();
    fn evaluates_variables(&self) -> bool {
        self.vals.iter().any(|v| matches!(v, Val::Var(..)))
    }
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        super::common::modify_energy(args, &mut self.b, false, false)
    }
    fn hooks(&self) -> u32 {
        hook::POST_FORCE | hook::SETUP
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        for v in &mut self.vals {
            v.init(sim, "setforce", true)?;
        }
        self.region.init(sim, "setforce")
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        self.post_force(sim)
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let bit = self.b.groupbit;
        let ev: Vec<Evaluated> = self
            .vals
            .iter()
            .map(|v| v.eval(sim, bit))
            .collect::<CmdResult<_>>()?;
        let sel = self.region.mask(sim, self.b.groupbit);
        let a = &mut sim.atoms;
        self.foriginal = [0.0; 3];
        for i in 0..a.nlocal {
            if !sel[i] {
                continue;
            }
            for d in 0..3 {
                self.foriginal[d] += a.f[i][d];
                if let Some(v) = ev[d].get(i) {
                    a.f[i][d] = v;
                }
            }
        }
        Ok(())
    }
    fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
        (1..=3).contains(&i).then(|| self.foriginal[i - 1])
    }
    fn vector_len(&self) -> usize {
        3
    }
    fn extensive(&self) -> bool {
        true
    }
}
