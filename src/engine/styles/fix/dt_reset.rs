//! `fix ID group dt/reset N tmin tmax xmax [units box|lattice] [emax E]` (spec §4.7): every N
//! steps (and once at setup) choose dt so no group atom moves more than xmax; clamp to
//! [tmin, tmax] (NULL = unbounded). When dt changes: the time accumulator is updated, dt set
//! and every fix's `reset_dt` called. Scalar f_ID = last step on which dt changed.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{
    arg, base, base_methods, min_args, parse_units, positive_int, sample_hooks, unknown_keyword,
};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_f64, Sim};

pub struct FixDtReset {
    b: FixBase,
    nevery: u64,
    tmin: Option<f64>,
    tmax: Option<f64>,
    xmax: f64,
    emax: f64,
    laststep: u64,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "dt/reset";
    min_args(args, 4, st, "N tmin tmax xmax [units box|lattice] [emax E]")?;
    let n = positive_int(&args[0], "Illegal fix dt/reset command: N must be > 0")?;
    let bound = |w: &String| -> CmdResult<Option<f64>> {
        if w == "NULL" {
            Ok(None)
        } else {
            let v = parse_f64(w)?;
            if v < 0.0 {
                return Err(CmdError::at(
                    "Illegal fix dt/reset command: tmin/tmax must be >= 0",
                    w,
                ));
            }
            Ok(Some(v))
        }
    };
    let tmin = bound(&args[1])?;
    let tmax = bound(&args[2])?;
    let mut xmax = parse_f64(&args[3])?;
    if xmax <= 0.0 {
        return Err(CmdError::at(
            "Illegal fix dt/reset command: xmax must be > 0",
            &args[3],
        ));
    }
    if let (Some(a), Some(b)) = (tmin, tmax) {
        if a > b {
            return Err(CmdError::at(
                "Illegal fix dt/reset command: tmin > tmax",
                &args[1],
            ));
        }
    }
    let mut lattice = true;
    let mut emax = -1.0;
    let mut i = 4;
    while i < args.len() {
        match args[i].as_str() {
            "units" => {
                lattice = parse_units(args, i, st)?;
                i += 2;
            }
            "emax" => {
                let w = arg(args, i + 1, st, "emax value")?;
                emax = parse_f64(w)?;
                if emax <= 0.0 {
                    return Err(CmdError::at(
                        "Illegal fix dt/reset emax value: must be > 0",
                        w,
                    ));
                }
                i += 2;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    if lattice {
        xmax *= sim.domain.xlattice;
    }
    Ok(Box::new(FixDtReset {
        b: base(sim, id, group, st)?,
        nevery: n as u64,
        tmin,
        tmax,
        xmax,
        emax,
        laststep: sim.ntimestep,
    }))
}

impl FixDtReset {
    /// The dt this fix would choose now (before comparing with the current dt).
    pub fn choose(&self, sim: &Sim) -> f64 {
        const BIG: f64 = 1.0e20;
        let a = &sim.atoms;
        let (ftm2v, mvv2e) = (sim.units.ftm2v, sim.units.mvv2e);
        let mut dtmin = BIG;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let (v, f) = (a.v[i], a.f[i]);
            let massinv = 1.0 / a.mass[a.typ[i]];
            let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            let fsq = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            let mut dtv = BIG;
            let mut dtf = BIG;
            if vsq > 0.0 {
                dtv = self.xmax / vsq.sqrt();
            }
            if fsq > 0.0 {
                dtf = (2.0 * self.xmax / (ftm2v * fsq.sqrt() * massinv)).sqrt();
            }
            let mut dt = dtv.min(dtf);
            if self.emax > 0.0 && fsq * vsq > 0.0 {
                let dte = self.emax / (fsq * vsq).sqrt() / (ftm2v * mvv2e).sqrt();
                dt = dt.min(dte);
            }
            let dtsq = dt * dt;
            let mut delr = 0.0;
            for d in 0..3 {
                let del = dt * v[d] + 0.5 * dtsq * massinv * f[d] * ftm2v;
                delr += del * del;
            }
            let delr = f64::sqrt(delr);
            if delr > self.xmax {
                dt *= self.xmax / delr;
            }
            dtmin = dtmin.min(dt);
        }
        let mut dt = dtmin;
        if let Some(t) = self.tmin {
            dt = dt.max(t);
        }
        if let Some(t) = self.tmax {
            dt = dt.min(t);
        }
        dt
    }
}

impl Fix for FixDtReset {
    base_methods!();
    sample_hooks!(reset);
    fn nevery(&self) -> u64 {
        self.nevery
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.laststep as f64)
    }
}

impl FixDtReset {
    /// FixDtReset::end_of_step (at setup too): a new timestep when it differs, and every
    /// fix's reset_dt.
    fn reset(&mut self, sim: &mut Sim) -> CmdResult {
        let dt = self.choose(sim);
        if dt == sim.dt {
            return Ok(());
        }
        self.laststep = sim.ntimestep;
        sim.atime = sim.time();
        sim.atimestep = sim.ntimestep;
        sim.dt = dt;
        for k in 0..sim.fixes.len() {
            if let Some(Err(e)) = sim.with_fix(k, |f, s| f.reset_dt(s)) {
                return Err(e);
            }
        }
        Ok(())
    }
}
