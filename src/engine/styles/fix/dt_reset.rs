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
use crate::engine::styles::pair::real::f64x4;
use crate::engine::{parse_f64, Sim};
use rayon::prelude::*;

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
        let (xmax, emax, groupbit) = (self.xmax, self.emax, self.b.groupbit);
        // LAMMPS FixDtReset::end_of_step, atom by atom
        let one = |i: usize| -> f64 {
            if a.mask[i] & groupbit == 0 {
                return BIG;
            }
            let (v, f) = (a.v[i], a.f[i]);
            let massinv = 1.0 / a.mass[a.typ[i]];
            let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            let fsq = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            let mut dtv = BIG;
            let mut dtf = BIG;
            if vsq > 0.0 {
                dtv = xmax / vsq.sqrt();
            }
            if fsq > 0.0 {
                dtf = (2.0 * xmax / (ftm2v * fsq.sqrt() * massinv)).sqrt();
            }
            let mut dt = dtv.min(dtf);
            if emax > 0.0 && fsq * vsq > 0.0 {
                let dte = emax / (fsq * vsq).sqrt() / (ftm2v * mvv2e).sqrt();
                dt = dt.min(dte);
            }
            let dtsq = dt * dt;
            let mut delr = 0.0;
            for d in 0..3 {
                let del = dt * v[d] + 0.5 * dtsq * massinv * f[d] * ftm2v;
                delr += del * del;
            }
            let delr = f64::sqrt(delr);
            if delr > xmax {
                dt *= xmax / delr;
            }
            dt
        };
        // the same operations on four atoms at once (each lane has the bits of `one`; a
        // quad with a NaN anywhere is redone atom by atom, whose `min` treats NaN as LAMMPS's
        // MIN does not either way); the minimum does not depend on the order, so the chunks
        // may run on any threads
        let quad = |i: usize| -> f64 {
            let s = f64x4::splat;
            let (av, af) = (&a.v[i..i + 4], &a.f[i..i + 4]);
            let col = |x: &[[f64; 3]], d: usize| f64x4::from([x[0][d], x[1][d], x[2][d], x[3][d]]);
            let v = [col(av, 0), col(av, 1), col(av, 2)];
            let f = [col(af, 0), col(af, 1), col(af, 2)];
            let m = |k: usize| a.mass[a.typ[i + k]];
            let massinv = s(1.0) / f64x4::from([m(0), m(1), m(2), m(3)]);
            let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            let fsq = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            let big = s(BIG);
            let dtv = vsq.simd_gt(s(0.0)).select(s(xmax) / vsq.sqrt(), big);
            let dtf = fsq.simd_gt(s(0.0)).select(
                (s(2.0 * xmax) / (s(ftm2v) * fsq.sqrt() * massinv)).sqrt(),
                big,
            );
            let mut dt = dtv.simd_lt(dtf).select(dtv, dtf);
            if emax > 0.0 {
                let fv = fsq * vsq;
                let dte = s(emax) / fv.sqrt() / s((ftm2v * mvv2e).sqrt());
                dt = (fv.simd_gt(s(0.0)) & dte.simd_lt(dt)).select(dte, dt);
            }
            let dtsq = dt * dt;
            let mut delr = s(0.0);
            for d in 0..3 {
                let del = dt * v[d] + s(0.5) * dtsq * massinv * f[d] * s(ftm2v);
                delr += del * del;
            }
            let delr = delr.sqrt();
            dt = delr.simd_gt(s(xmax)).select(dt * (s(xmax) / delr), dt);
            let mut out = BIG;
            for (m, d) in dt.to_array().into_iter().enumerate() {
                let k = i + m;
                let d = if a.mask[k] & groupbit == 0 {
                    BIG
                } else if d.is_nan() {
                    one(k)
                } else {
                    d
                };
                out = out.min(d);
            }
            out
        };
        const C: usize = 4096;
        let n = a.nlocal;
        let chunk = |c0: usize| -> f64 {
            let c1 = (c0 + C).min(n);
            let mut m = BIG;
            let mut i = c0;
            while i + 4 <= c1 {
                m = m.min(quad(i));
                i += 4;
            }
            for k in i..c1 {
                m = m.min(one(k));
            }
            m
        };
        let chunks = n.div_ceil(C);
        let dtmin = if chunks > 1 && rayon::current_num_threads() > 1 {
            (0..chunks)
                .into_par_iter()
                .map(|c| chunk(c * C))
                .reduce(|| BIG, f64::min)
        } else {
            (0..chunks).map(|c| chunk(c * C)).fold(BIG, f64::min)
        };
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
    /// v, f and the masses only (LAMMPS FixDtReset::end_of_step)
    fn reads_virial(&self) -> bool {
        false
    }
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
