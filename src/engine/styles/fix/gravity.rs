//! `fix ID group gravity mag vector x y z | chute angle | spherical phi theta` (spec §8).
//!
//! Acceleration g = mag·unit(direction) (in 2D only x and y); each step f += m·g for group
//! atoms; scalar f_ID = −Σ m g·x (wrapped x, as LAMMPS). Any value may be `v_name`.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{base, base_methods, force_hooks, illegal, min_args};
use crate::api::CmdResult;
use crate::engine::{NumOrVar, Sim};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Style {
    Chute,
    Spherical,
    Vector,
}

pub struct FixGravity {
    b: FixBase,
    style: Style,
    mag: NumOrVar,
    /// chute: [vert]; spherical: [phi, theta]; vector: [x, y, z]
    dir: Vec<NumOrVar>,
    acc: [f64; 3],
    egrav: f64,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "gravity";
    min_args(args, 2, st, "mag style args")?;
    let mag = NumOrVar::parse(&args[0])?;
    let (style, n) = match args[1].as_str() {
        "chute" => (Style::Chute, 1),
        "spherical" => (Style::Spherical, 2),
        "vector" => (Style::Vector, 3),
        w => {
            return Err(crate::api::CmdError::at(
                format!("Illegal fix gravity command: unknown style {w}"),
                &args[1],
            )
            .hint("styles: chute, spherical, vector"))
        }
    };
    if args.len() != 2 + n {
        return Err(illegal(
            st,
            &format!("style {} needs {} value(s)", args[1], n),
            args.last(),
        ));
    }
    let dir = args[2..2 + n]
        .iter()
        .map(|w| NumOrVar::parse(w))
        .collect::<CmdResult<Vec<_>>>()?;
    let mut f = FixGravity {
        b: base(sim, id, group, st)?,
        style,
        mag,
        dir,
        acc: [0.0; 3],
        egrav: 0.0,
    };
    if style == Style::Vector && sim.domain.dimension == 2 {
        if let NumOrVar::Num(z) = f.dir[2] {
            if z != 0.0 {
                return Err(crate::api::CmdError::at(
                    "Gravity z component must be 0.0 for 2d simulation",
                    &args[4],
                ));
            }
        }
    }
    f.set_acceleration(sim)?;
    Ok(Box::new(f))
}

fn value(sim: &mut Sim, v: &NumOrVar) -> CmdResult<f64> {
    match v {
        NumOrVar::Num(x) => Ok(*x),
        NumOrVar::Var(name) => sim.eval_equal(name),
    }
}

impl FixGravity {
    fn has_vars(&self) -> bool {
        matches!(self.mag, NumOrVar::Var(_))
            || self.dir.iter().any(|d| matches!(d, NumOrVar::Var(_)))
    }
    fn set_acceleration(&mut self, sim: &mut Sim) -> CmdResult {
        let mag = value(sim, &self.mag)?;
        let d: Vec<f64> = self
            .dir
            .iter()
            .map(|v| value(sim, v))
            .collect::<CmdResult<_>>()?;
        let dim3 = sim.domain.dimension == 3;
        let deg = std::f64::consts::PI / 180.0;
        let g = match self.style {
            Style::Chute | Style::Spherical => {
                let (phi, theta) = if self.style == Style::Chute {
                    (0.0, 180.0 - d[0])
                } else {
                    (d[0], d[1])
                };
                if dim3 {
                    [
                        (theta * deg).sin() * (phi * deg).cos(),
                        (theta * deg).sin() * (phi * deg).sin(),
                        (theta * deg).cos(),
                    ]
                } else {
                    [(theta * deg).sin(), (theta * deg).cos(), 0.0]
                }
            }
            Style::Vector => {
                if dim3 {
                    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    [d[0] / l, d[1] / l, d[2] / l]
                } else {
                    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
                    [d[0] / l, d[1] / l, 0.0]
                }
            }
        };
        self.acc = [mag * g[0], mag * g[1], mag * g[2]];
        Ok(())
    }
}

impl Fix for FixGravity {
    base_methods!();
    fn evaluates_variables(&self) -> bool {
        self.has_vars()
    }
    force_hooks!();
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        for v in std::iter::once(&self.mag).chain(self.dir.iter()) {
            if let NumOrVar::Var(name) = v {
                match sim.var_style(name) {
                    None => {
                        return Err(crate::api::CmdError::new(format!(
                            "Variable {name} for fix gravity does not exist"
                        )))
                    }
                    Some(crate::input::variables::VarStyle::Equal) => {}
                    Some(_) => {
                        return Err(crate::api::CmdError::new(format!(
                            "Variable {name} for fix gravity is invalid style"
                        )))
                    }
                }
            }
        }
        self.set_acceleration(sim)
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        if self.has_vars() {
            self.set_acceleration(sim)?;
        }
        let a = &mut sim.atoms;
        let (g, bit) = (self.acc, self.b.groupbit);
        self.egrav = 0.0;
        let n = a.nlocal;
        let (mass, typ, mask) = (&a.mass, &a.typ[..n], &a.mask[..n]);
        let forces = |mask: &[u32], typ: &[usize], f: &mut [[f64; 3]]| {
            for l in 0..f.len() {
                if mask[l] & bit != 0 {
                    let m = mass[typ[l]];
                    for d in 0..3 {
                        f[l][d] += m * g[d];
                    }
                }
            }
        };
        if sim.nthreads > 1 && n >= crate::engine::system::PAR_ATOMS {
            use rayon::prelude::*;
            // per atom, no reduction: any split gives the same bits
            const C: usize = 4096;
            (
                mask.par_chunks(C),
                typ.par_chunks(C),
                a.f[..n].par_chunks_mut(C),
            )
                .into_par_iter()
                .for_each(|(mask, typ, f)| forces(mask, typ, f));
        } else {
            forces(mask, typ, &mut a.f[..n]);
        }
        // the energy in one serial sum, in atom order
        for i in 0..n {
            if mask[i] & bit != 0 {
                let (m, x) = (mass[typ[i]], a.x[i]);
                self.egrav -= m * (g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
            }
        }
        Ok(())
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.egrav)
    }
    fn extensive(&self) -> bool {
        true
    }
    super::common::energy_methods!(egrav, virial: false);
}
