//! The `velocity` command: set, ramp, zero linear|angular, scale, create (LAMMPS's RanPark
//! streams for loop all/local/geom, momentum removal, scaling to T with the group
//! temperature's DOF = dim·N − dim − fix DOF).

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::setup::random::RanPark;
use crate::engine::system::atoms::V3;
use crate::engine::{illegal, parse_f64, parse_i64, CmdEntry, NumOrVar, Sim};
use crate::input::boundary::CommandCtx;
use crate::input::variables::VarStyle;

fn group_atoms(sim: &Sim, bit: u32) -> Vec<usize> {
    (0..sim.atoms.nlocal)
        .filter(|&i| sim.atoms.mask[i] & bit != 0)
        .collect()
}

/// Temperature of the group as `compute temp` reports it.
pub fn group_temperature(sim: &Sim, bit: u32) -> CmdResult<f64> {
    let idx = group_atoms(sim, bit);
    let dim = sim.domain.dimension as f64;
    let mut dof = dim * idx.len() as f64 - dim;
    for f in sim.fixes.iter().flatten() {
        dof -= f.dof(sim, bit);
    }
    let mut t = 0.0;
    for &i in &idx {
        let v = sim.atoms.v[i];
        t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * sim.atoms.mass_of(i);
    }
    if dof < 0.0 && !idx.is_empty() {
        return Err(CmdError::new("Temperature compute degrees of freedom < 0"));
    }
    if dof > 0.0 {
        let tfactor = sim.units.mvv2e / (dof * sim.units.boltz);
        Ok(t * tfactor)
    } else {
        Ok(0.0)
    }
}

fn rescale(sim: &mut Sim, bit: u32, t_old: f64, t_new: f64) {
    if t_old == 0.0 {
        return;
    }
    let f = (t_new / t_old).sqrt();
    for i in group_atoms(sim, bit) {
        for d in 0..3 {
            sim.atoms.v[i][d] *= f;
        }
    }
}

fn zero_momentum(sim: &mut Sim, bit: u32) {
    let idx = group_atoms(sim, bit);
    let mut p = [0.0; 3];
    let mut mt = 0.0;
    for &i in &idx {
        let m = sim.atoms.mass_of(i);
        mt += m;
        for d in 0..3 {
            p[d] += m * sim.atoms.v[i][d];
        }
    }
    if mt <= 0.0 {
        return;
    }
    let vcm = [p[0] / mt, p[1] / mt, p[2] / mt];
    for &i in &idx {
        for d in 0..3 {
            sim.atoms.v[i][d] -= vcm[d];
        }
    }
}

fn zero_rotation(sim: &mut Sim, bit: u32) {
    let idx = group_atoms(sim, bit);
    let mut mt = 0.0;
    let mut xcm = [0.0; 3];
    let xs: Vec<V3> = idx
        .iter()
        .map(|&i| sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i]))
        .collect();
    for (k, &i) in idx.iter().enumerate() {
        let m = sim.atoms.mass_of(i);
        mt += m;
        for d in 0..3 {
            xcm[d] += m * xs[k][d];
        }
    }
    if mt <= 0.0 {
        return;
    }
    for v in &mut xcm {
        *v /= mt;
    }
    use crate::engine::system::inertia;
    let (l, tensor) = inertia::angmom_inertia(&sim.atoms, &idx, &xs, xcm);
    // LAMMPS Group::omega: cofactor inverse, or principal axes for a singular tensor
    let w = inertia::omega(tensor, l);
    inertia::remove_rotation(&mut sim.atoms.v, &idx, &xs, xcm, w);
}

struct Opts {
    dist_gaussian: bool,
    sum: bool,
    mom: bool,
    rot: bool,
    loop_style: &'static str,
    scale_lattice: bool,
}

fn parse_opts(args: &[String]) -> CmdResult<Opts> {
    let mut o = Opts {
        dist_gaussian: false,
        sum: false,
        mom: true,
        rot: false,
        loop_style: "all",
        scale_lattice: true,
    };
    let mut i = 0;
    while i < args.len() {
        let kw = args[i].as_str();
        let v = args
            .get(i + 1)
            .ok_or_else(|| {
                CmdError::at(
                    format!("Illegal velocity command: missing value after {kw}"),
                    kw,
                )
            })?
            .as_str();
        match kw {
            "dist" => {
                o.dist_gaussian = match v {
                    "uniform" => false,
                    "gaussian" => true,
                    _ => return Err(CmdError::at(format!("Illegal velocity dist {v}"), v)),
                }
            }
            "sum" => o.sum = crate::engine::parse_bool(v)?,
            "mom" => o.mom = crate::engine::parse_bool(v)?,
            "rot" => o.rot = crate::engine::parse_bool(v)?,
            "loop" => {
                o.loop_style = match v {
                    "all" => "all",
                    "local" => "local",
                    "geom" => "geom",
                    _ => return Err(CmdError::at(format!("Illegal velocity loop {v}"), v)),
                }
            }
            "units" => {
                o.scale_lattice = match v {
                    "box" => false,
                    "lattice" => true,
                    _ => return Err(CmdError::at(format!("Illegal velocity units {v}"), v)),
                }
            }
            "temp" | "bias" | "rigid" => {
                return Err(CmdError::at(
                    format!("velocity keyword {kw} is not supported by dmp"),
                    kw,
                ));
            }
            _ => return Err(CmdError::at(format!("Unknown velocity keyword: {kw}"), kw)),
        }
        i += 2;
    }
    Ok(o)
}

fn axis(w: &str) -> CmdResult<usize> {
    match w {
        "x" | "vx" => Ok(0),
        "y" | "vy" => Ok(1),
        "z" | "vz" => Ok(2),
        _ => Err(CmdError::at(format!("Illegal velocity dimension {w}"), w)),
    }
}

fn cmd_velocity(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Velocity command before simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("velocity", "expected group and style"));
    }
    // lmp's order: atoms must exist and every type needs a mass (else NaN velocities)
    if sim.atoms.nlocal == 0 {
        return Err(CmdError::new("Velocity command with no atoms existing"));
    }
    sim.atoms.check_mass()?;
    let bit = sim.find_group(&args[0])?;
    let style = args[1].as_str();
    let dim = sim.domain.dimension;
    match style {
        "create" => {
            if args.len() < 4 {
                return Err(illegal("velocity", "create needs T and seed"));
            }
            let t_desired = parse_f64(&args[2])?;
            if t_desired < 0.0 {
                return Err(CmdError::at(
                    "Illegal velocity create temperature",
                    &args[2],
                ));
            }
            let seed = parse_i64(&args[3])?;
            if seed <= 0 || seed > i32::MAX as i64 {
                return Err(CmdError::at("Illegal velocity create seed", &args[3]));
            }
            let seed = seed as i32;
            let o = parse_opts(&args[4..])?;
            let nlocal = sim.atoms.nlocal;
            let vhold: Vec<V3> = sim.atoms.v[..nlocal].to_vec();
            let draw = |rng: &mut RanPark| -> V3 {
                if o.dist_gaussian {
                    [rng.gaussian(), rng.gaussian(), rng.gaussian()]
                } else {
                    [
                        rng.uniform() - 0.5,
                        rng.uniform() - 0.5,
                        rng.uniform() - 0.5,
                    ]
                }
            };
            let assign = |sim: &mut Sim, m: usize, v: V3| {
                let f = 1.0 / sim.atoms.mass_of(m).sqrt();
                sim.atoms.v[m] = [v[0] * f, v[1] * f, if dim == 3 { v[2] * f } else { 0.0 }];
            };
            match o.loop_style {
                "all" => {
                    let natoms = sim.atoms.max_tag().max(sim.atoms.nlocal as i64);
                    let mut rng = RanPark::new(seed);
                    for tag in 1..=natoms {
                        let v = draw(&mut rng);
                        if let Some(m) = sim.atoms.local_of(tag) {
                            if sim.atoms.mask[m] & bit != 0 {
                                assign(sim, m, v);
                            }
                        }
                    }
                }
                "local" => {
                    let mut rng = RanPark::new(seed);
                    for _ in 0..100 {
                        rng.uniform();
                    }
                    for m in 0..nlocal {
                        if sim.atoms.mask[m] & bit != 0 {
                            let v = draw(&mut rng);
                            assign(sim, m, v);
                        }
                    }
                }
                _ => {
                    let mut rng = RanPark::new(seed);
                    for m in 0..nlocal {
                        if sim.atoms.mask[m] & bit != 0 {
                            rng.reset(seed, sim.atoms.x[m]);
                            let v = draw(&mut rng);
                            assign(sim, m, v);
                        }
                    }
                }
            }
            if o.mom {
                zero_momentum(sim, bit);
            }
            if o.rot {
                zero_rotation(sim, bit);
            }
            let t = group_temperature(sim, bit)?;
            rescale(sim, bit, t, t_desired);
            if o.sum {
                for m in 0..nlocal {
                    if sim.atoms.mask[m] & bit != 0 {
                        for d in 0..3 {
                            sim.atoms.v[m][d] += vhold[m][d];
                        }
                    }
                }
            }
        }
        "set" => {
            if args.len() < 5 {
                return Err(illegal("velocity", "set needs vx vy vz"));
            }
            let o = parse_opts(&args[5..])?;
            let sc = if o.scale_lattice {
                sim.domain.lattice_scale()
            } else {
                [1.0; 3]
            };
            let nlocal = sim.atoms.nlocal;
            for d in 0..3 {
                let w = &args[2 + d];
                if w == "NULL" {
                    continue;
                }
                if d == 2 && dim == 2 {
                    if let NumOrVar::Num(v) = NumOrVar::parse(w)? {
                        if v != 0.0 {
                            return Err(CmdError::at(
                                "Cannot set non-zero z velocity for 2d simulation",
                                w,
                            ));
                        }
                    }
                }
                let vals: Vec<f64> = match NumOrVar::parse(w)? {
                    NumOrVar::Num(v) => vec![v * sc[d]; nlocal],
                    NumOrVar::Var(name) => match sim.var_style(&name) {
                        None => {
                            return Err(CmdError::at(
                                format!("Variable {name} for velocity command does not exist"),
                                w,
                            ))
                        }
                        // LAMMPS scales only constant components by the lattice
                        // spacing, never a variable's value.
                        Some(VarStyle::Atom) => sim.eval_atom_group(&name, bit)?,
                        Some(VarStyle::Equal) => vec![sim.eval_equal(&name)?; nlocal],
                        Some(_) => {
                            return Err(CmdError::at(
                                format!("Variable {name} for velocity command is invalid style"),
                                w,
                            ))
                        }
                    },
                };
                for m in 0..nlocal {
                    if sim.atoms.mask[m] & bit != 0 {
                        if o.sum {
                            sim.atoms.v[m][d] += vals[m];
                        } else {
                            sim.atoms.v[m][d] = vals[m];
                        }
                    }
                }
            }
        }
        "ramp" => {
            if args.len() < 8 {
                return Err(illegal("velocity", "ramp needs vdim vlo vhi dim clo chi"));
            }
            let o = parse_opts(&args[8..])?;
            let sc = if o.scale_lattice {
                sim.domain.lattice_scale()
            } else {
                [1.0; 3]
            };
            let vd = axis(&args[2])?;
            let vlo = parse_f64(&args[3])? * sc[vd];
            let vhi = parse_f64(&args[4])? * sc[vd];
            let cd = axis(&args[5])?;
            let clo = parse_f64(&args[6])? * sc[cd];
            let chi = parse_f64(&args[7])? * sc[cd];
            for m in 0..sim.atoms.nlocal {
                if sim.atoms.mask[m] & bit != 0 {
                    let f = ((sim.atoms.x[m][cd] - clo) / (chi - clo)).clamp(0.0, 1.0);
                    let v = vlo + f * (vhi - vlo);
                    if o.sum {
                        sim.atoms.v[m][vd] += v;
                    } else {
                        sim.atoms.v[m][vd] = v;
                    }
                }
            }
        }
        "zero" => {
            if args.len() < 3 {
                return Err(illegal("velocity", "zero needs linear or angular"));
            }
            parse_opts(&args[3..])?;
            match args[2].as_str() {
                "linear" => zero_momentum(sim, bit),
                "angular" => zero_rotation(sim, bit),
                w => return Err(CmdError::at(format!("Illegal velocity zero {w}"), w)),
            }
        }
        "scale" => {
            if args.len() < 3 {
                return Err(illegal("velocity", "scale needs T"));
            }
            let t_new = parse_f64(&args[2])?;
            parse_opts(&args[3..])?;
            let t = group_temperature(sim, bit)?;
            rescale(sim, bit, t, t_new);
        }
        w => return Err(CmdError::at(format!("Unknown velocity style {w}"), w)),
    }
    // ghosts carry v (comm_modify vel yes / SPH vest)
    let nl = sim.atoms.nlocal;
    for g in 0..sim.atoms.ghost_src.len() {
        let s = sim.atoms.ghost_src[g];
        sim.atoms.v[nl + g] = sim.atoms.v[s];
    }
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "velocity",
    run: cmd_velocity,
    doc: "velocity g create T seed [dist] [mom] [rot] [loop] | set vx vy vz | ramp ... | zero linear|angular | scale T",
}];

#[cfg(test)]
mod tests {
    use crate::engine::run_captured as run;

    /// `velocity set` under the default lattice units scales constants by the lattice spacing
    /// but not variables (lmp 22 Jul 2025: atom 2 of `lattice sc 0.5` gets
    /// v = (0.12599210498948732, 0.29999999999999999, 0.25198420997897464)).
    #[test]
    fn set_scales_constants_not_variables() {
        let out = run(
            "units lj\natom_modify map array\nlattice sc 0.5\nregion b block 0 3 0 3 0 3\ncreate_box 1 b\n\
             create_atoms 1 region b\nmass * 1\nvariable vx atom x*0.1\nvariable ve equal 0.3\n\
             velocity all set v_vx v_ve 0.2\n\
             print \"V $(vx[2]:%.17g) $(vy[2]:%.17g) $(vz[2]:%.17g)\"\n",
        );
        assert!(
            out.contains("V 0.12599210498948732 0.29999999999999999 0.25198420997897464"),
            "{out}"
        );
    }
}
