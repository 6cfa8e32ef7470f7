//! `fix ID group wall/reflect face coord ... [units lattice|box]` (LAMMPS FixWallReflect): an
//! atom past a wall after the position update is mirrored back inside and its normal velocity
//! reversed (post_integrate). coord is EDGE, a constant (lattice-scaled with `units lattice`,
//! the default) or `v_name` (an equal-style variable, scaled the same way).
#![allow(clippy::needless_range_loop)]

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods, units_scale};
use super::wall::{check_var, Coord, FACES};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_f64, Sim};

pub struct FixWallReflect {
    b: FixBase,
    /// (face, coord, coord0)
    walls: Vec<(usize, Coord, f64)>,
    scale: [f64; 3],
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "wall/reflect";
    if args.is_empty() {
        return Err(CmdError::new("Illegal fix wall/reflect command"));
    }
    let mut walls: Vec<(usize, Coord, f64)> = Vec::new();
    let mut lattice = true;
    let mut i = 0;
    while i < args.len() {
        let w = args[i].as_str();
        if let Some(which) = FACES.iter().position(|f| *f == w) {
            let Some(cw) = args.get(i + 1) else {
                return Err(CmdError::at("Illegal fix wall/reflect command", w));
            };
            if walls.iter().any(|m| m.0 == which) {
                return Err(CmdError::at(
                    format!("{w} wall defined twice in fix wall/reflect command"),
                    w,
                ));
            }
            let (dim, side) = (which / 2, which % 2);
            let wall = if cw == "EDGE" {
                let c = if side == 0 {
                    sim.domain.boxlo[dim]
                } else {
                    sim.domain.boxhi[dim]
                };
                (which, Coord::Edge, c)
            } else if let Some(v) = cw.strip_prefix("v_") {
                (which, Coord::Var(v.to_string()), 0.0)
            } else {
                let c = parse_f64(cw)?;
                (which, Coord::Const(c), c)
            };
            walls.push(wall);
            i += 2;
        } else if w == "units" {
            lattice = match args.get(i + 1).map(String::as_str) {
                Some("box") => false,
                Some("lattice") => true,
                Some(v) => return Err(CmdError::at("Illegal fix wall/reflect command", v)),
                None => return Err(CmdError::at("Illegal wall/reflect command", w)),
            };
            i += 2;
        } else {
            return Err(CmdError::at("Illegal fix wall/reflect command", w));
        }
    }
    if walls.is_empty() {
        return Err(CmdError::new("Illegal fix wall command"));
    }
    for m in &walls {
        if sim.domain.periodic(m.0 / 2) {
            return Err(CmdError::new(format!(
                "Cannot use fix wall/reflect in periodic dimension {}",
                ["x", "y", "z"][m.0 / 2]
            )));
        }
    }
    for m in &walls {
        if m.0 >= 4 && sim.domain.dimension == 2 {
            return Err(CmdError::new(
                "Cannot use fix wall/reflect zlo/zhi for a 2d simulation",
            ));
        }
    }
    let scale = units_scale(sim, lattice);
    for m in walls.iter_mut() {
        if let Coord::Const(_) = m.1 {
            m.2 *= scale[m.0 / 2];
        }
    }
    Ok(Box::new(FixWallReflect {
        b: base(sim, id, group, st)?,
        walls,
        scale,
    }))
}

impl Fix for FixWallReflect {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::POST_INTEGRATE
    }
    fn evaluates_variables(&self) -> bool {
        self.walls.iter().any(|w| matches!(w.1, Coord::Var(_)))
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        for w in &self.walls {
            check_var(sim, &w.1, "wall/reflect")?;
        }
        Ok(())
    }
    fn post_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        for m in 0..self.walls.len() {
            let (which, ref c, c0) = self.walls[m];
            let coord = match c {
                Coord::Var(name) => {
                    let name = name.clone();
                    sim.eval_equal(&name)? * self.scale[which / 2]
                }
                _ => c0,
            };
            let (dim, side) = (which / 2, which % 2);
            let a = &mut sim.atoms;
            for i in 0..a.nlocal {
                if a.mask[i] & self.b.groupbit == 0 {
                    continue;
                }
                if side == 0 {
                    if a.x[i][dim] < coord {
                        a.x[i][dim] = coord + (coord - a.x[i][dim]);
                        a.v[i][dim] = -a.v[i][dim];
                    }
                } else if a.x[i][dim] > coord {
                    a.x[i][dim] = coord - (a.x[i][dim] - coord);
                    a.v[i][dim] = -a.v[i][dim];
                }
            }
        }
        Ok(())
    }
}
