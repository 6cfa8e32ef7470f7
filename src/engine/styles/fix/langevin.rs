//! `fix ID group langevin Tstart Tstop damp seed [scale type ratio] [zero yes|no]
//! [tally yes|no]` (LAMMPS FixLangevin, its one-processor random stream): every atom of the
//! group gets a drag −m v/damp and a random force sqrt(24 kB T m/(damp dt)) (u − 1/2) per
//! component, u from a Marsaglia stream seeded with `seed` (+ rank 0), three draws per atom in
//! index order, at setup and every step. `zero yes` removes the mean random force over the
//! group; `tally yes` makes f_ID the cumulative energy given to the reservoir (extensive).
//! gjf, omega and angmom (and a temperature bias) are not supported by dmp.
#![allow(clippy::needless_range_loop)]

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods};
use super::thermostat::Tstart;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::{parse_bool, parse_f64, parse_i64, Sim};
use crate::input::variables::RanMars;

pub struct FixLangevin {
    b: FixBase,
    t_start: Tstart,
    t_stop: f64,
    t_period: f64,
    ratio: Vec<f64>,
    zero: bool,
    tally: bool,
    random: RanMars,
    gfactor1: Vec<f64>,
    gfactor2: Vec<f64>,
    /// per-atom Langevin force of the last post_force (tally)
    flangevin: Vec<V3>,
    energy: f64,
    energy_onestep: f64,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "langevin";
    if args.len() < 4 {
        return Err(CmdError::new(
            "Illegal fix langevin command: missing argument(s)",
        ));
    }
    let t_start = Tstart::parse(&args[0])?;
    let t_stop = parse_f64(&args[1])?;
    let t_period = parse_f64(&args[2])?;
    let seed = parse_i64(&args[3])?;
    if t_period <= 0.0 {
        return Err(CmdError::at("Fix langevin period must be > 0.0", &args[2]));
    }
    if seed <= 0 {
        return Err(CmdError::at(
            format!("Illegal fix langevin command: seed {seed} must be > 0"),
            &args[3],
        ));
    }
    if seed > 900_000_000 {
        return Err(CmdError::at(
            "Invalid seed for Marsaglia random # generator",
            &args[3],
        ));
    }
    let nt = sim.atoms.ntypes;
    let mut ratio = vec![1.0; nt + 1];
    let (mut zero, mut tally) = (false, false);
    let mut i = 4;
    while i < args.len() {
        let kw = args[i].as_str();
        let val = |k: usize| {
            args.get(k).ok_or_else(|| {
                CmdError::at(
                    format!("Illegal fix langevin {kw} command: missing argument(s)"),
                    kw,
                )
            })
        };
        match kw {
            "scale" => {
                let tw = val(i + 1)?;
                let rw = val(i + 2)?;
                let t = parse_i64(tw)?;
                if t <= 0 || t as usize > nt {
                    return Err(CmdError::at(
                        format!("Atom type {t} is out of range for fix langevin scale"),
                        tw,
                    ));
                }
                ratio[t as usize] = parse_f64(rw)?;
                i += 3;
            }
            "zero" => {
                zero = parse_bool(val(i + 1)?)?;
                i += 2;
            }
            "tally" => {
                tally = parse_bool(val(i + 1)?)?;
                i += 2;
            }
            "gjf" | "omega" | "angmom" => {
                let v = val(i + 1)?;
                if v != "no" {
                    return Err(CmdError::at(
                        format!("fix langevin {kw} {v} is not supported by dmp"),
                        kw,
                    ));
                }
                i += 2;
            }
            _ => {
                return Err(CmdError::at(
                    format!("Unknown fix langevin keyword: {kw}"),
                    kw,
                ))
            }
        }
    }
    Ok(Box::new(FixLangevin {
        b: base(sim, id, group, st)?,
        t_start,
        t_stop,
        t_period,
        ratio,
        zero,
        tally,
        random: RanMars::new(seed as i32),
        gfactor1: Vec::new(),
        gfactor2: Vec::new(),
        flangevin: Vec::new(),
        energy: 0.0,
        energy_onestep: 0.0,
    }))
}

impl FixLangevin {
    /// gfactor2 (FixLangevin::init and reset_dt)
    fn set_gfactor2(&mut self, sim: &Sim) {
        let u = &sim.units;
        for t in 1..self.gfactor2.len() {
            let m = sim.atoms.mass.get(t).copied().unwrap_or(0.0);
            self.gfactor2[t] =
                m.sqrt() * (24.0 * u.boltz / self.t_period / sim.dt / u.mvv2e).sqrt() / u.ftm2v;
            self.gfactor2[t] *= 1.0 / self.ratio[t].sqrt();
        }
    }
}

impl FixLangevin {
    /// energy_onestep = Σ flangevin·v over the group (LAMMPS FixLangevin::end_of_step).
    fn tally_onestep(&mut self, sim: &Sim) {
        let a = &sim.atoms;
        self.energy_onestep = 0.0;
        for i in 0..a.nlocal.min(self.flangevin.len()) {
            if a.mask[i] & self.b.groupbit != 0 {
                let (f, v) = (self.flangevin[i], a.v[i]);
                self.energy_onestep += f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
            }
        }
    }
}

impl Fix for FixLangevin {
    base_methods!();
    fn hooks(&self) -> u32 {
        let h = hook::POST_FORCE | hook::SETUP;
        if self.tally {
            h | hook::END_OF_STEP
        } else {
            h
        }
    }
    fn evaluates_variables(&self) -> bool {
        matches!(self.t_start, Tstart::Var(_))
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.t_start.check(sim, "langevin")?;
        let nt = sim.atoms.ntypes;
        self.gfactor1 = vec![0.0; nt + 1];
        self.gfactor2 = vec![0.0; nt + 1];
        for t in 1..=nt {
            let m = sim.atoms.mass.get(t).copied().unwrap_or(0.0);
            self.gfactor1[t] = -m / self.t_period / sim.units.ftm2v;
            self.gfactor1[t] *= 1.0 / self.ratio[t];
        }
        self.set_gfactor2(sim);
        Ok(())
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        if !self.gfactor2.is_empty() {
            self.set_gfactor2(sim);
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        self.post_force(sim)
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let t_target = self.t_start.target(sim, self.t_stop, "langevin")?;
        let tsqrt = t_target.sqrt();
        let bit = self.b.groupbit;
        let a = &mut sim.atoms;
        let n = a.nlocal;
        let mut fsum = [0.0; 3];
        let count = (0..n).filter(|&i| a.mask[i] & bit != 0).count();
        if self.zero && count == 0 {
            return Err(CmdError::new("Cannot zero Langevin force of 0 atoms"));
        }
        if self.tally {
            self.flangevin.clear();
            self.flangevin.resize(n, [0.0; 3]);
        }
        for i in 0..n {
            if a.mask[i] & bit == 0 {
                continue;
            }
            let t = a.typ[i];
            let gamma1 = self.gfactor1[t];
            let gamma2 = self.gfactor2[t] * tsqrt;
            let fran = [
                gamma2 * (self.random.uniform() - 0.5),
                gamma2 * (self.random.uniform() - 0.5),
                gamma2 * (self.random.uniform() - 0.5),
            ];
            let v = a.v[i];
            let fdrag = [gamma1 * v[0], gamma1 * v[1], gamma1 * v[2]];
            for d in 0..3 {
                a.f[i][d] += fdrag[d] + fran[d];
            }
            if self.tally {
                for d in 0..3 {
                    self.flangevin[i][d] = fdrag[d] + fran[d];
                }
            }
            if self.zero {
                for d in 0..3 {
                    fsum[d] += fran[d];
                }
            }
        }
        if self.zero {
            let c = count as f64;
            let fs = [fsum[0] / c, fsum[1] / c, fsum[2] / c];
            for i in 0..n {
                if a.mask[i] & bit != 0 {
                    for d in 0..3 {
                        a.f[i][d] -= fs[d];
                    }
                    if self.tally {
                        for d in 0..3 {
                            self.flangevin[i][d] -= fs[d];
                        }
                    }
                }
            }
        }
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        if !self.tally {
            return Ok(());
        }
        self.tally_onestep(sim);
        self.energy += self.energy_onestep * sim.dt;
        Ok(())
    }
    fn scalar(&mut self, sim: &mut Sim) -> Option<f64> {
        if !self.tally || self.flangevin.is_empty() {
            return Some(0.0);
        }
        if sim.ntimestep == sim.beginstep {
            // the very first energy transfer to the reservoir
            self.tally_onestep(sim);
            self.energy = 0.5 * self.energy_onestep * sim.dt;
        }
        // the mid-step energy back at the previous full step
        let energy_me = self.energy - 0.5 * self.energy_onestep * sim.dt;
        Some(-energy_me)
    }
    fn extensive(&self) -> bool {
        true
    }
    fn atoms_changed(&mut self, _sim: &Sim) {
        self.flangevin.clear();
    }
}
