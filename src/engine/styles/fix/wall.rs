//! `fix ID group wall/harmonic|wall/lj93|wall/lj126 face coord epsilon sigma cutoff ...
//! [units lattice|box] [fld yes|no] [pbc yes|no]` (LAMMPS FixWall and its styles): flat walls
//! at box faces; coord is EDGE, a constant (scaled by the lattice with `units lattice`, the
//! default) or `v_name`; epsilon and sigma constants or `v_name`. f_ID is the wall energy,
//! f_ID[n] the force on wall n (both extensive); `fix_modify energy yes` adds the energy to pe.
#![allow(clippy::needless_range_loop)]

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods, units_scale};
use crate::api::{CmdError, CmdResult};

/// The `Fix` methods a wall fix with `b`, `ewall` (energy first) and `virial` fields shares:
/// extensive values, the energy and virial under `fix_modify energy/virial yes`.
macro_rules! wall_energy_methods {
    () => {
        fn extensive(&self) -> bool {
            true
        }
        $crate::engine::styles::fix::common::energy_methods!(ewall[0], virial: true);
        fn virial(&self) -> Option<[f64; 6]> {
            self.b.virial_flag.then_some(self.virial)
        }
    };
}
use crate::engine::{parse_bool, parse_f64, Sim};
pub(crate) use wall_energy_methods;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum WallKind {
    Harmonic,
    Lj93,
    Lj126,
}

/// A wall position or parameter: a constant or an equal-style variable.
#[derive(Clone, Debug)]
pub enum Coord {
    Edge,
    Const(f64),
    Var(String),
}

struct Wall {
    /// face: 0 xlo, 1 xhi, 2 ylo, ... (LAMMPS XLO..ZHI)
    which: usize,
    coord: Coord,
    coord0: f64,
    eps: Coord,
    sigma: Coord,
    epsilon: f64,
    sigma_v: f64,
    cutoff: f64,
    c: [f64; 4],
    offset: f64,
}

pub struct FixWall {
    b: FixBase,
    kind: WallKind,
    walls: Vec<Wall>,
    scale: [f64; 3],
    fld: bool,
    /// ewall[0] energy, ewall[m+1] force on wall m
    ewall: Vec<f64>,
    /// The wall virial with `fix_modify virial yes` (LAMMPS FixWall: virial_global_flag, off
    /// by default): Σ ±fwall·delta into the wall's dimension.
    virial: [f64; 6],
}

pub const FACES: [&str; 6] = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi"];

fn num_or_var(w: &str) -> CmdResult<Coord> {
    Ok(match w.strip_prefix("v_") {
        Some(v) => Coord::Var(v.to_string()),
        None => Coord::Const(parse_f64(w)?),
    })
}

/// Checks that an equal-style variable behind `c` exists (FixWall::init's messages).
pub fn check_var(sim: &Sim, c: &Coord, style: &str) -> CmdResult {
    if let Coord::Var(name) = c {
        super::common::check_equal_var(sim, name, style)?;
    }
    Ok(())
}

fn create(
    kind: WallKind,
    st: &str,
) -> impl Fn(&mut Sim, &str, &str, &[String]) -> CmdResult<Box<dyn Fix>> + '_ {
    move |sim, id, group, args| {
        let mut walls: Vec<Wall> = Vec::new();
        let (mut lattice, mut fld, mut pbc) = (true, false, false);
        let mut i = 0;
        while i < args.len() {
            let w = args[i].as_str();
            if let Some(which) = FACES.iter().position(|f| *f == w) {
                if i + 5 > args.len() {
                    return Err(CmdError::at(
                        format!("Missing argument for fix {st} command"),
                        w,
                    ));
                }
                if walls.iter().any(|m| m.which == which) {
                    return Err(CmdError::at(
                        format!("{w} wall defined twice in fix {st} command"),
                        w,
                    ));
                }
                let (dim, side) = (which / 2, which % 2);
                let cw = &args[i + 1];
                let (coord, coord0) = if cw == "EDGE" {
                    let c = if side == 0 {
                        sim.domain.boxlo[dim]
                    } else {
                        sim.domain.boxhi[dim]
                    };
                    (Coord::Edge, c)
                } else {
                    match num_or_var(cw)? {
                        Coord::Const(c) => (Coord::Const(c), c),
                        v => (v, 0.0),
                    }
                };
                let eps = num_or_var(&args[i + 2])?;
                let sigma = num_or_var(&args[i + 3])?;
                let cutoff = parse_f64(&args[i + 4])?;
                let value = |c: &Coord| if let Coord::Const(v) = c { *v } else { 0.0 };
                walls.push(Wall {
                    which,
                    epsilon: value(&eps),
                    sigma_v: value(&sigma),
                    coord,
                    coord0,
                    eps,
                    sigma,
                    cutoff,
                    c: [0.0; 4],
                    offset: 0.0,
                });
                i += 5;
            } else {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| CmdError::at(format!("Illegal fix {st} command"), w))?;
                match w {
                    "units" => {
                        lattice = match v.as_str() {
                            "box" => false,
                            "lattice" => true,
                            _ => return Err(CmdError::at(format!("Illegal fix {st} command"), v)),
                        }
                    }
                    "fld" => fld = parse_bool(v)?,
                    "pbc" => pbc = parse_bool(v)?,
                    _ => return Err(CmdError::at(format!("Illegal fix {st} command"), w)),
                }
                i += 2;
            }
        }
        if walls.is_empty() {
            return Err(CmdError::new(format!(
                "Illegal fix {st} command: no walls defined"
            )));
        }
        if fld {
            return Err(CmdError::new(format!(
                "fix {st} fld yes is not supported by dmp"
            )));
        }
        for m in &walls {
            if m.cutoff <= 0.0 {
                return Err(CmdError::new(format!(
                    "Fix {st} cutoff <= 0.0 for {} wall",
                    FACES[m.which]
                )));
            }
        }
        for m in &walls {
            if m.which >= 4 && sim.domain.dimension == 2 {
                return Err(CmdError::new(format!(
                    "Cannot use fix {st} zlo/zhi for a 2d simulation"
                )));
            }
        }
        if !pbc {
            for m in &walls {
                if sim.domain.periodic(m.which / 2) {
                    return Err(CmdError::new(format!(
                        "Cannot use fix {st} in periodic dimension {}",
                        ["x", "y", "z"][m.which / 2]
                    )));
                }
            }
        }
        let scale = units_scale(sim, lattice);
        for m in walls.iter_mut() {
            if let Coord::Const(_) = m.coord {
                m.coord0 *= scale[m.which / 2];
            }
        }
        let n = walls.len();
        Ok(Box::new(FixWall {
            b: base(sim, id, group, st)?,
            kind,
            walls,
            scale,
            fld,
            ewall: vec![0.0; n + 1],
            virial: [0.0; 6],
        }) as Box<dyn Fix>)
    }
}

pub fn create_harmonic(sim: &mut Sim, id: &str, g: &str, a: &[String]) -> CmdResult<Box<dyn Fix>> {
    create(WallKind::Harmonic, "wall/harmonic")(sim, id, g, a)
}
pub fn create_lj93(sim: &mut Sim, id: &str, g: &str, a: &[String]) -> CmdResult<Box<dyn Fix>> {
    create(WallKind::Lj93, "wall/lj93")(sim, id, g, a)
}
pub fn create_lj126(sim: &mut Sim, id: &str, g: &str, a: &[String]) -> CmdResult<Box<dyn Fix>> {
    create(WallKind::Lj126, "wall/lj126")(sim, id, g, a)
}

/// The lj93 / lj126 coefficients and energy offset at the cutoff (FixWallLJ93::precompute,
/// FixWallLJ126::precompute, FixWallRegion::init).
pub fn precompute(kind: WallKind, epsilon: f64, sigma: f64, cutoff: f64) -> ([f64; 4], f64) {
    match kind {
        WallKind::Harmonic => ([0.0; 4], 0.0),
        WallKind::Lj93 => {
            let c = [
                6.0 / 5.0 * epsilon * sigma.powf(9.0),
                3.0 * epsilon * sigma.powf(3.0),
                2.0 / 15.0 * epsilon * sigma.powf(9.0),
                epsilon * sigma.powf(3.0),
            ];
            let rinv = 1.0 / cutoff;
            let r2inv = rinv * rinv;
            let r4inv = r2inv * r2inv;
            (c, c[2] * r4inv * r4inv * rinv - c[3] * r2inv * rinv)
        }
        WallKind::Lj126 => {
            let c = [
                48.0 * epsilon * sigma.powf(12.0),
                24.0 * epsilon * sigma.powf(6.0),
                4.0 * epsilon * sigma.powf(12.0),
                4.0 * epsilon * sigma.powf(6.0),
            ];
            let r2inv = 1.0 / (cutoff * cutoff);
            let r6inv = r2inv * r2inv * r2inv;
            (c, r6inv * (c[2] * r6inv - c[3]))
        }
    }
}

/// Force magnitude (along the wall normal, away from the wall) and energy of one atom at
/// distance `r` from a wall, in LAMMPS's operation order.
#[inline]
pub fn wall_term(
    kind: WallKind,
    r: f64,
    epsilon: f64,
    cutoff: f64,
    c: &[f64; 4],
    offset: f64,
) -> (f64, f64) {
    match kind {
        WallKind::Harmonic => {
            let dr = cutoff - r;
            (2.0 * epsilon * dr, epsilon * dr * dr)
        }
        WallKind::Lj93 => {
            let rinv = 1.0 / r;
            let r2inv = rinv * rinv;
            let r4inv = r2inv * r2inv;
            let r10inv = r4inv * r4inv * r2inv;
            (
                c[0] * r10inv - c[1] * r4inv,
                c[2] * r4inv * r4inv * rinv - c[3] * r2inv * rinv - offset,
            )
        }
        WallKind::Lj126 => {
            let rinv = 1.0 / r;
            let r2inv = rinv * rinv;
            let r6inv = r2inv * r2inv * r2inv;
            (
                r6inv * (c[0] * r6inv - c[1]) * rinv,
                r6inv * (c[2] * r6inv - c[3]) - offset,
            )
        }
    }
}

impl FixWall {
    fn precompute(&mut self, m: usize) {
        let w = &mut self.walls[m];
        let (c, off) = precompute(self.kind, w.epsilon, w.sigma_v, w.cutoff);
        w.c = c;
        w.offset = off;
    }
    fn wall_particle(&mut self, sim: &mut Sim, m: usize, coord: f64, tally: bool) -> CmdResult {
        let w = &self.walls[m];
        let dim = w.which / 2;
        let side = if w.which % 2 == 0 { -1.0 } else { 1.0 };
        let a = &mut sim.atoms;
        let mut onflag = false;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let delta = if side < 0.0 {
                a.x[i][dim] - coord
            } else {
                coord - a.x[i][dim]
            };
            if delta >= w.cutoff {
                continue;
            }
            if delta <= 0.0 {
                onflag = true;
                continue;
            }
            let (f, e) = wall_term(self.kind, delta, w.epsilon, w.cutoff, &w.c, w.offset);
            let fwall = side * f;
            a.f[i][dim] -= fwall;
            self.ewall[0] += e;
            self.ewall[m + 1] += fwall;
            if tally {
                // LAMMPS v_tally(dim, i, vn): the wall force times the distance, signed
                self.virial[dim] += if side < 0.0 {
                    -fwall * delta
                } else {
                    fwall * delta
                };
            }
        }
        if onflag {
            return Err(CmdError::new("Particle on or inside fix wall surface"));
        }
        Ok(())
    }
}

impl Fix for FixWall {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::POST_FORCE | hook::SETUP
    }
    fn evaluates_variables(&self) -> bool {
        self.walls.iter().any(|w| {
            [&w.coord, &w.eps, &w.sigma]
                .iter()
                .any(|c| matches!(c, Coord::Var(_)))
        })
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        let st = self.b.style.clone();
        for w in &self.walls {
            for c in [&w.coord, &w.eps, &w.sigma] {
                check_var(sim, c, &st)?;
            }
        }
        for m in 0..self.walls.len() {
            self.precompute(m);
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        if !self.fld {
            self.post_force(sim)?;
        }
        Ok(())
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        // LAMMPS v_init(vflag): reset and tallied on steps that tally a virial
        let tally = self.b.virial_flag && sim.virial_step == Some(sim.ntimestep);
        if tally {
            self.virial = [0.0; 6];
        }
        self.ewall.iter_mut().for_each(|e| *e = 0.0);
        for m in 0..self.walls.len() {
            let w = &self.walls[m];
            let coord = match &w.coord {
                Coord::Var(name) => sim.eval_equal(name)? * self.scale[w.which / 2],
                _ => w.coord0,
            };
            let varw = matches!(w.eps, Coord::Var(_)) || matches!(w.sigma, Coord::Var(_));
            if varw {
                let (eps, sig) = (w.eps.clone(), w.sigma.clone());
                if let Coord::Var(name) = &eps {
                    let v = sim.eval_equal(name)?;
                    if v < 0.0 {
                        return Err(CmdError::new(
                            "Variable evaluation in fix wall gave bad value",
                        ));
                    }
                    self.walls[m].epsilon = v;
                }
                if let Coord::Var(name) = &sig {
                    let v = sim.eval_equal(name)?;
                    if v < 0.0 {
                        return Err(CmdError::new(
                            "Variable evaluation in fix wall gave bad value",
                        ));
                    }
                    self.walls[m].sigma_v = v;
                }
                self.precompute(m);
            }
            self.wall_particle(sim, m, coord, tally)?;
        }
        Ok(())
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.ewall[0])
    }
    fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
        (1..=self.walls.len()).contains(&i).then(|| self.ewall[i])
    }
    fn vector_len(&self) -> usize {
        self.walls.len()
    }
    wall_energy_methods!();
}
