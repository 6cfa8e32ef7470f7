//! Time integration of particles: `fix sph`, `fix sph/stationary`, `fix nve` (spec §4.1–4.3).
//!
//! fix sph is the only writer of `vest`: at each run setup vest = v, and in initial_integrate
//! vest = v + dt·f/m (the predicted velocity at t+dt) before v is kicked.

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use rayon::prelude::*;

/// Below this many atoms per task the loops stay on one thread (rayon start-up dominates).
const PAR_MIN: usize = 16_384;

pub struct FixSph {
    b: FixBase,
    dtv: f64,
    dtf: f64,
}

pub fn create_sph(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    if !args.is_empty() {
        return Err(CmdError::at(
            "Illegal fix sph command: it takes no arguments",
            &args[0],
        ));
    }
    if !sim.atoms.style.sph {
        return Err(CmdError::new(
            "Fix sph requires atom attributes energy, density, and velocity estimates (atom_style sph)",
        ));
    }
    Ok(Box::new(FixSph {
        b: base(sim, id, group, "sph")?,
        dtv: sim.dt,
        dtf: 0.5 * sim.dt * sim.units.ftm2v,
    }))
}

impl Fix for FixSph {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE | hook::SETUP_PRE_FORCE
    }
    fn time_integrate(&self) -> bool {
        true
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.reset_dt(sim)
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        self.dtv = sim.dt;
        self.dtf = 0.5 * sim.dt * sim.units.ftm2v;
        Ok(())
    }
    fn setup_pre_force(&mut self, sim: &mut Sim) -> CmdResult {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit != 0 {
                a.vest[i] = a.v[i];
            }
        }
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let (dtf, dtv, bit) = (self.dtf, self.dtv, self.b.groupbit);
        let a = &mut sim.atoms;
        let n = a.nlocal;
        let (mass, typ, mask, f, drho, desph) = (&a.mass, &a.typ, &a.mask, &a.f, &a.drho, &a.desph);
        (
            a.x[..n].par_iter_mut(),
            a.v[..n].par_iter_mut(),
            a.vest[..n].par_iter_mut(),
            a.rho[..n].par_iter_mut(),
            a.esph[..n].par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(PAR_MIN)
            .for_each(|(i, (x, v, vest, rho, esph))| {
                if mask[i] & bit == 0 {
                    return;
                }
                let dtfm = dtf / mass[typ[i]];
                *esph += dtf * desph[i];
                *rho += dtf * drho[i];
                let fi = f[i];
                *vest = [
                    v[0] + 2.0 * dtfm * fi[0],
                    v[1] + 2.0 * dtfm * fi[1],
                    v[2] + 2.0 * dtfm * fi[2],
                ];
                for d in 0..3 {
                    v[d] += dtfm * fi[d];
                    x[d] += dtv * v[d];
                }
            });
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let (dtf, bit) = (self.dtf, self.b.groupbit);
        let a = &mut sim.atoms;
        let n = a.nlocal;
        let (mass, typ, mask, f, drho, desph) = (&a.mass, &a.typ, &a.mask, &a.f, &a.drho, &a.desph);
        (
            a.v[..n].par_iter_mut(),
            a.rho[..n].par_iter_mut(),
            a.esph[..n].par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(PAR_MIN)
            .for_each(|(i, (v, rho, esph))| {
                if mask[i] & bit == 0 {
                    return;
                }
                let dtfm = dtf / mass[typ[i]];
                let fi = f[i];
                for d in 0..3 {
                    v[d] += dtfm * fi[d];
                }
                *esph += dtf * desph[i];
                *rho += dtf * drho[i];
            });
        Ok(())
    }
}

pub struct FixSphStationary {
    b: FixBase,
    dtf: f64,
}

pub fn create_sph_stationary(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    if !args.is_empty() {
        return Err(CmdError::at(
            "Illegal fix sph/stationary command: it takes no arguments",
            &args[0],
        ));
    }
    if !sim.atoms.style.sph {
        return Err(CmdError::new(
            "Fix sph/stationary requires atom attributes energy and density (atom_style sph)",
        ));
    }
    Ok(Box::new(FixSphStationary {
        b: base(sim, id, group, "sph/stationary")?,
        dtf: 0.5 * sim.dt * sim.units.ftm2v,
    }))
}

impl FixSphStationary {
    fn half(&self, sim: &mut Sim) {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit != 0 {
                a.esph[i] += self.dtf * a.desph[i];
                a.rho[i] += self.dtf * a.drho[i];
            }
        }
    }
}

impl Fix for FixSphStationary {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.reset_dt(sim)
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        self.dtf = 0.5 * sim.dt * sim.units.ftm2v;
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        self.half(sim);
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        self.half(sim);
        Ok(())
    }
}

pub struct FixNve {
    b: FixBase,
    dtv: f64,
    dtf: f64,
}

pub fn create_nve(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    if !args.is_empty() {
        return Err(CmdError::at(
            "Illegal fix nve command: it takes no arguments",
            &args[0],
        ));
    }
    Ok(Box::new(FixNve {
        b: base(sim, id, group, "nve")?,
        dtv: sim.dt,
        dtf: 0.5 * sim.dt * sim.units.ftm2v,
    }))
}

impl Fix for FixNve {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE
    }
    fn time_integrate(&self) -> bool {
        true
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.reset_dt(sim)
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        self.dtv = sim.dt;
        self.dtf = 0.5 * sim.dt * sim.units.ftm2v;
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let dtfm = self.dtf / a.mass[a.typ[i]];
            let f = a.f[i];
            for d in 0..3 {
                a.v[i][d] += dtfm * f[d];
                a.x[i][d] += self.dtv * a.v[i][d];
            }
        }
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let dtfm = self.dtf / a.mass[a.typ[i]];
            let f = a.f[i];
            for d in 0..3 {
                a.v[i][d] += dtfm * f[d];
            }
        }
        Ok(())
    }
}
