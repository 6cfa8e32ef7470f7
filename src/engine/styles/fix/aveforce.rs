//! `fix ID group aveforce fx fy fz [region R]`: every group atom gets the group-average
//! force plus the given value in each non-NULL component (constants or equal-style
//! variables). Vector f_ID[1..3] = total group force before averaging.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods, Evaluated, RegionSel, Val};
use crate::api::CmdResult;
use crate::engine::Sim;

pub struct FixAveForce {
    b: FixBase,
    vals: [Val; 3],
    region: RegionSel,
    foriginal: [f64; 3],
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "aveforce";
    let (vals, region) = super::common::parse_xyz_region(sim, st, args)?;
    Ok(Box::new(FixAveForce {
        b: base(sim, id, group, st)?,
        vals,
        region,
        foriginal: [0.0; 3],
    }))
}

impl Fix for FixAveForce {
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
            v.init(sim, "aveforce", false)?;
        }
        self.region.init(sim, "aveforce")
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
        let mut sum = [0.0; 3];
        let mut n = 0usize;
        for i in 0..a.nlocal {
            if sel[i] {
                for d in 0..3 {
                    sum[d] += a.f[i][d];
                }
                n += 1;
            }
        }
        self.foriginal = sum;
        if n == 0 {
            return Ok(());
        }
        let mut fave = [None; 3];
        for d in 0..3 {
            fave[d] = ev[d].get(0).map(|v| sum[d] / n as f64 + v);
        }
        for i in 0..a.nlocal {
            if sel[i] {
                for d in 0..3 {
                    if let Some(v) = fave[d] {
                        a.f[i][d] = v;
                    }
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
