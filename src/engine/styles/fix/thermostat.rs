//! Velocity-rescaling thermostats (LAMMPS FixTempRescale, FixTempBerendsen), and what they
//! share with fix langevin: the target temperature ramp (a constant Tstart → Tstop over the
//! run, or an equal-style `v_name`) and the `ID_temp` compute each creates.
//!
//! - `fix ID group temp/rescale N Tstart Tstop window fraction`: every N steps, if
//!   |T − T_target| > window, velocities are scaled so that T moves `fraction` of the way.
//! - `fix ID group temp/berendsen Tstart Tstop Tdamp`: every step, v *= sqrt(1 + dt/Tdamp
//!   (T_target/T − 1)).
//!
//! f_ID is the cumulative energy removed (extensive).
#![allow(clippy::needless_range_loop)]

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::{parse_f64, parse_i64, Sim};

/// Tstart: a constant or an equal-style variable.
#[derive(Clone, Debug)]
pub enum Tstart {
    Const(f64),
    Var(String),
}

impl Tstart {
    pub fn parse(w: &str) -> CmdResult<Tstart> {
        Ok(match w.strip_prefix("v_") {
            Some(v) => Tstart::Var(v.to_string()),
            None => Tstart::Const(parse_f64(w)?),
        })
    }
    pub fn check(&self, sim: &Sim, style: &str) -> CmdResult {
        if let Tstart::Var(name) = self {
            super::common::check_equal_var(sim, name, style)?;
        }
        Ok(())
    }
    /// t_target at this step: t_start + delta (t_stop − t_start), delta the fraction of the
    /// run done (LAMMPS's update->beginstep/endstep); or the variable's value (>= 0).
    pub fn target(&self, sim: &mut Sim, t_stop: f64, style: &str) -> CmdResult<f64> {
        match self {
            Tstart::Const(t_start) => {
                let mut delta = sim.ntimestep as f64 - sim.beginstep as f64;
                if delta != 0.0 {
                    delta /= sim.endstep as f64 - sim.beginstep as f64;
                }
                Ok(t_start + delta * (t_stop - t_start))
            }
            Tstart::Var(name) => {
                let t = sim.eval_equal(name)?;
                if t < 0.0 {
                    return Err(CmdError::new(format!(
                        "Fix {style} variable returned negative temperature"
                    )));
                }
                Ok(t)
            }
        }
    }
}

/// Creates `compute ID_temp group temp` as LAMMPS's thermostats do; returns its ID.
pub fn add_temp_compute(sim: &mut Sim, id: &str, group: &str) -> CmdResult<String> {
    let cid = format!("{id}_temp");
    let c = compute::temp::create(sim, &cid, group, &[])?;
    sim.computes_init.remove(&cid);
    match sim.find_compute(&cid) {
        Some(k) => sim.computes[k] = Some(c),
        None => sim.computes.push(Some(c)),
    }
    Ok(cid)
}

/// The current temperature and dof of compute `cid`.
pub fn temperature(sim: &mut Sim, cid: &str, style: &str) -> CmdResult<(f64, f64)> {
    let k = sim.find_compute(cid).ok_or_else(|| {
        CmdError::new(format!(
            "Temperature ID {cid} for fix {style} does not exist"
        ))
    })?;
    let r = sim
        .with_compute(k, |c, s| c.scalar(s).map(|t| (t, c.dof().unwrap_or(0.0))))
        .expect("compute present")?;
    Ok(r)
}

/// `fix_modify temp ID`: use compute ID for the temperature (checked at init).
pub fn modify_temp(args: &[String], cid: &mut String) -> CmdResult<bool> {
    if args.first().map(String::as_str) != Some("temp") {
        return Ok(false);
    }
    let w = args
        .get(1)
        .ok_or_else(|| CmdError::new("Illegal fix_modify command: missing argument(s)"))?;
    *cid = w.clone();
    Ok(true)
}

#[derive(Clone, Copy)]
enum Kind {
    Rescale { window: f64, fraction: f64 },
    Berendsen { t_period: f64 },
}

pub struct FixThermostat {
    b: FixBase,
    kind: Kind,
    nevery: u64,
    t_start: Tstart,
    t_stop: f64,
    id_temp: String,
    energy: f64,
}

pub fn create_rescale(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    let st = "temp/rescale";
    if args.len() < 5 {
        return Err(CmdError::new(
            "Illegal fix temp/rescale command: missing argument(s)",
        ));
    }
    let n = parse_i64(&args[0])?;
    if n <= 0 {
        return Err(CmdError::at(
            format!("Invalid fix temp/rescale every argument: {n}"),
            &args[0],
        ));
    }
    let t_start = Tstart::parse(&args[1])?;
    let t_stop = parse_f64(&args[2])?;
    let window = parse_f64(&args[3])?;
    let fraction = parse_f64(&args[4])?;
    if let Some(w) = args.get(5) {
        return Err(CmdError::at("Illegal fix temp/rescale command", w));
    }
    let b = base(sim, id, group, st)?;
    let id_temp = add_temp_compute(sim, id, group)?;
    Ok(Box::new(FixThermostat {
        b,
        kind: Kind::Rescale { window, fraction },
        nevery: n as u64,
        t_start,
        t_stop,
        id_temp,
        energy: 0.0,
    }))
}

pub fn create_berendsen(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    let st = "temp/berendsen";
    if args.len() != 3 {
        return Err(CmdError::new(
            "Illegal fix temp/berendsen command: expected Tstart Tstop Tdamp",
        ));
    }
    let t_start = Tstart::parse(&args[0])?;
    let t_stop = parse_f64(&args[1])?;
    let t_period = parse_f64(&args[2])?;
    if t_period <= 0.0 {
        return Err(CmdError::at(
            "Fix temp/berendsen Tdamp period must be > 0.0",
            &args[2],
        ));
    }
    let b = base(sim, id, group, st)?;
    let id_temp = add_temp_compute(sim, id, group)?;
    Ok(Box::new(FixThermostat {
        b,
        kind: Kind::Berendsen { t_period },
        nevery: 1,
        t_start,
        t_stop,
        id_temp,
        energy: 0.0,
    }))
}

impl Fix for FixThermostat {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::END_OF_STEP
    }
    fn nevery(&self) -> u64 {
        self.nevery
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        let st = self.b.style.clone();
        self.t_start.check(sim, &st)?;
        if sim.find_compute(&self.id_temp).is_none() {
            return Err(CmdError::new(format!(
                "Temperature ID {} for fix {st} does not exist",
                self.id_temp
            )));
        }
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        let st = self.b.style.clone();
        let (t_current, tdof) = temperature(sim, &self.id_temp, &st)?;
        if tdof < 1.0 {
            return Ok(());
        }
        if t_current == 0.0 {
            return Err(CmdError::new(format!(
                "Computed temperature for fix {st} cannot be 0.0"
            )));
        }
        let t_target = self.t_start.target(sim, self.t_stop, &st)?;
        let efactor = 0.5 * sim.units.boltz * tdof;
        let factor = match self.kind {
            Kind::Rescale { window, fraction } => {
                if (t_current - t_target).abs() <= window {
                    return Ok(());
                }
                let t_target = t_current - fraction * (t_current - t_target);
                self.energy += (t_current - t_target) * efactor;
                (t_target / t_current).sqrt()
            }
            Kind::Berendsen { t_period } => {
                let lamda = (1.0 + sim.dt / t_period * (t_target / t_current - 1.0)).sqrt();
                self.energy += t_current * (1.0 - lamda * lamda) * efactor;
                lamda
            }
        };
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit != 0 {
                for d in 0..3 {
                    a.v[i][d] *= factor;
                }
            }
        }
        Ok(())
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.energy)
    }
    fn extensive(&self) -> bool {
        true
    }
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        modify_temp(args, &mut self.id_temp)
    }
    // LAMMPS stores the cumulative energy
    fn restart_global(&self) -> Option<Vec<f64>> {
        Some(vec![self.energy])
    }
    fn restore_global(&mut self, state: &[f64]) {
        if let Some(&e) = state.first() {
            self.energy = e;
        }
    }
}
