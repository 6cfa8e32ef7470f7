//! `fix ID group move linear|wiggle|rotate|variable ... [units box|lattice]` (spec §4.5).
//!
//! Prescribed motion from the unwrapped positions x0 stored at fix creation and the time
//! since the creation step. NULL components get ordinary NVE. vest is never touched (the SPH
//! fluid sees a moving wall at rest, spec §4.4). Changing the timestep is an error.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{
    base, base_methods, illegal, parse_units, remap_near, unknown_keyword, unwrapped_by_tag,
    verlet_steps, x0_restart_methods, Evaluated, Val,
};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::vec3::cross;
use crate::engine::{parse_f64, Sim};
use std::collections::HashMap;

#[derive(Debug, Clone)]
enum Motion {
    /// velocity per component (None = NULL)
    Linear([Option<f64>; 3]),
    Wiggle([Option<f64>; 3], f64),
    Rotate(V3, V3, f64),
    /// displacement vars, velocity vars
    Variable([Val; 3], [Val; 3]),
}

pub struct FixMove {
    b: FixBase,
    motion: Motion,
    x0: HashMap<i64, V3>,
    /// the step the motion started (LAMMPS bigint; stored in restart files)
    time_origin: i64,
    dtv: f64,
    dtf: f64,
}

fn opt(w: &str) -> CmdResult<Option<f64>> {
    if w == "NULL" {
        Ok(None)
    } else {
        Ok(Some(parse_f64(w)?))
    }
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "move";
    if args.is_empty() {
        return Err(illegal(
            st,
            "expected: fix ID group move linear|wiggle|rotate|variable args",
            None,
        ));
    }
    let nargs = match args[0].as_str() {
        "linear" => 3,
        "wiggle" => 4,
        "rotate" => 7,
        "variable" => 6,
        w => {
            return Err(CmdError::at(
                format!("Illegal fix move command: unknown style {w}"),
                &args[0],
            )
            .hint("styles: linear, wiggle, rotate, variable"))
        }
    };
    if args.len() < 1 + nargs {
        return Err(illegal(
            st,
            &format!("style {} needs {nargs} values", args[0]),
            args.last(),
        ));
    }
    let v = &args[1..1 + nargs];
    let mut lattice = true;
    let mut i = 1 + nargs;
    while i < args.len() {
        match args[i].as_str() {
            "units" => {
                lattice = parse_units(args, i, st)?;
                i += 2;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    let s = super::common::units_scale(sim, lattice);
    let dim2 = sim.domain.dimension == 2;
    let motion = match args[0].as_str() {
        "linear" => {
            let mut vel = [opt(&v[0])?, opt(&v[1])?, opt(&v[2])?];
            if dim2 && vel[2].is_some_and(|z| z != 0.0) {
                return Err(CmdError::at(
                    "Fix move cannot set linear z motion for 2d problem",
                    &v[2],
                ));
            }
            for d in 0..3 {
                vel[d] = vel[d].map(|x| x * s[d]);
            }
            Motion::Linear(vel)
        }
        "wiggle" => {
            let mut amp = [opt(&v[0])?, opt(&v[1])?, opt(&v[2])?];
            let period = parse_f64(&v[3])?;
            if period <= 0.0 {
                return Err(CmdError::at(
                    "Illegal fix move command: period must be > 0",
                    &v[3],
                ));
            }
            if dim2 && amp[2].is_some_and(|z| z != 0.0) {
                return Err(CmdError::at(
                    "Fix move cannot set wiggle z motion for 2d problem",
                    &v[2],
                ));
            }
            for d in 0..3 {
                amp[d] = amp[d].map(|x| x * s[d]);
            }
            Motion::Wiggle(amp, period)
        }
        "rotate" => {
            let mut p = [0.0; 3];
            let mut r = [0.0; 3];
            for d in 0..3 {
                p[d] = parse_f64(&v[d])? * s[d];
                r[d] = parse_f64(&v[3 + d])?;
            }
            let period = parse_f64(&v[6])?;
            if period <= 0.0 {
                return Err(CmdError::at(
                    "Illegal fix move command: period must be > 0",
                    &v[6],
                ));
            }
            let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            if len == 0.0 {
                return Err(CmdError::at(
                    "Zero length rotation vector with fix move",
                    &v[3],
                ));
            }
            if dim2 && (r[0] != 0.0 || r[1] != 0.0) {
                return Err(CmdError::at(
                    "Fix move cannot rotate around non z-axis for 2d problem",
                    &v[3],
                ));
            }
            Motion::Rotate(p, [r[0] / len, r[1] / len, r[2] / len], period)
        }
        _ => {
            let pv = |w: &String| -> CmdResult<Val> {
                if w == "NULL" {
                    Ok(Val::Null)
                } else if w.starts_with("v_") {
                    Val::parse(w, false)
                } else {
                    Err(CmdError::at(
                        "Illegal fix move command: variable style values are v_name or NULL",
                        w,
                    ))
                }
            };
            let dis = [pv(&v[0])?, pv(&v[1])?, pv(&v[2])?];
            let vel = [pv(&v[3])?, pv(&v[4])?, pv(&v[5])?];
            if dim2 && (!dis[2].is_null() || !vel[2].is_null()) {
                return Err(CmdError::at(
                    "Fix move cannot define z or vz variable for 2d problem",
                    &v[2],
                ));
            }
            Motion::Variable(dis, vel)
        }
    };
    let b = base(sim, id, group, st)?;
    let x0 = unwrapped_by_tag(sim, b.groupbit);
    let (dtv, dtf) = verlet_steps(sim);
    Ok(Box::new(FixMove {
        b,
        motion,
        x0,
        time_origin: sim.ntimestep as i64,
        dtv,
        dtf,
    }))
}

impl FixMove {
    /// Which components are prescribed (no NVE in final_integrate).
    fn prescribed(&self) -> [bool; 3] {
        match &self.motion {
            Motion::Linear(v) => [v[0].is_some(), v[1].is_some(), v[2].is_some()],
            Motion::Wiggle(a, _) => [a[0].is_some(), a[1].is_some(), a[2].is_some()],
            Motion::Rotate(..) => [true; 3],
            Motion::Variable(d, v) => [0, 1, 2].map(|k| !d[k].is_null() || !v[k].is_null()),
        }
    }
}

impl Fix for FixMove {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.x0, map);
    }
    base_methods!();
    fn evaluates_variables(&self) -> bool {
        matches!(self.motion, Motion::Variable(..))
    }
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE
    }
    // LAMMPS stores the time origin and the original unwrapped positions
    fn restart_global(&self) -> Option<Vec<f64>> {
        Some(vec![self.time_origin as f64])
    }
    fn restore_global(&mut self, state: &[f64]) {
        if let Some(&t) = state.first() {
            self.time_origin = t as i64;
        }
    }
    x0_restart_methods!();
    fn time_integrate(&self) -> bool {
        true
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        (self.dtv, self.dtf) = verlet_steps(sim);
        if let Motion::Variable(d, v) = &mut self.motion {
            for x in d.iter_mut().chain(v.iter_mut()) {
                x.init(sim, "move", true)?;
            }
        }
        Ok(())
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        // LAMMPS's `timestep` only calls reset_dt once a run has been done
        if sim.first_run {
            return Ok(());
        }
        Err(CmdError::new(
            "Resetting timestep size is not allowed with fix move",
        ))
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let delta = (sim.ntimestep as i64 - self.time_origin) as f64 * sim.dt;
        let (dtv, dtf) = (self.dtv, self.dtf);
        let bit = self.b.groupbit;
        let evals = match &self.motion {
            Motion::Variable(d, v) => {
                let mut e = Vec::with_capacity(6);
                for x in d.iter().chain(v.iter()) {
                    e.push(x.eval(sim, bit)?);
                }
                Some(e)
            }
            _ => None,
        };
        for i in 0..sim.atoms.nlocal {
            if sim.atoms.mask[i] & bit == 0 {
                continue;
            }
            let Some(x0) = self.x0.get(&sim.atoms.tag[i]).copied() else {
                continue;
            };
            let a = &mut sim.atoms;
            let xold = a.x[i];
            let dtfm = dtf / a.mass[a.typ[i]];
            let nve = |a: &mut crate::engine::system::atoms::Atoms, d: usize| {
                a.v[i][d] += dtfm * a.f[i][d];
                a.x[i][d] += dtv * a.v[i][d];
            };
            match &self.motion {
                Motion::Linear(vel) => {
                    for d in 0..3 {
                        match vel[d] {
                            Some(vd) => {
                                a.v[i][d] = vd;
                                a.x[i][d] = x0[d] + vd * delta;
                            }
                            None => nve(a, d),
                        }
                    }
                }
                Motion::Wiggle(amp, period) => {
                    let omega = 2.0 * std::f64::consts::PI / period;
                    let (sine, cosine) = (omega * delta).sin_cos();
                    for d in 0..3 {
                        match amp[d] {
                            Some(ad) => {
                                a.x[i][d] = x0[d] + ad * sine;
                                a.v[i][d] = ad * omega * cosine;
                            }
                            None => nve(a, d),
                        }
                    }
                }
                Motion::Rotate(p, r, period) => {
                    let omega = 2.0 * std::f64::consts::PI / period;
                    let (sine, cosine) = (omega * delta).sin_cos();
                    let dd = [x0[0] - p[0], x0[1] - p[1], x0[2] - p[2]];
                    let ddotr = dd[0] * r[0] + dd[1] * r[1] + dd[2] * r[2];
                    let c = [ddotr * r[0], ddotr * r[1], ddotr * r[2]];
                    let av = [dd[0] - c[0], dd[1] - c[1], dd[2] - c[2]];
                    let bv = cross(*r, av);
                    let disp = [0, 1, 2].map(|k| av[k] * cosine + bv[k] * sine);
                    let rv = cross(*r, disp);
                    for d in 0..3 {
                        a.x[i][d] = p[d] + c[d] + disp[d];
                        a.v[i][d] = omega * rv[d];
                    }
                }
                Motion::Variable(..) => {
                    let e: &[Evaluated] = evals.as_deref().unwrap_or(&[]);
                    for d in 0..3 {
                        let (dx, vx) = (e[d].get(i), e[3 + d].get(i));
                        match (dx, vx) {
                            (Some(dx), Some(vx)) => {
                                a.v[i][d] = vx;
                                a.x[i][d] = x0[d] + dx;
                            }
                            (Some(dx), None) => a.x[i][d] = x0[d] + dx,
                            (None, Some(vx)) => {
                                a.v[i][d] = vx;
                                a.x[i][d] += dtv * vx;
                            }
                            (None, None) => nve(a, d),
                        }
                    }
                }
            }
            let mut xn = sim.atoms.x[i];
            remap_near(sim, &mut xn, xold);
            sim.atoms.x[i] = xn;
        }
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let pres = self.prescribed();
        if pres == [true; 3] {
            return Ok(());
        }
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let dtfm = self.dtf / a.mass[a.typ[i]];
            for d in 0..3 {
                if !pres[d] {
                    a.v[i][d] += dtfm * a.f[i][d];
                }
            }
        }
        Ok(())
    }
}
