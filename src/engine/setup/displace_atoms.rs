//! The `displace_atoms group move|ramp|random|rotate ... [units box|lattice]` command: moves a
//! group's atoms, then remaps them into the periodic box (image flags follow).

use super::random::RanPark;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::domain::Bound;
use crate::engine::{illegal, parse_f64, parse_i64, CmdEntry, NumOrVar, Sim};
use crate::input::boundary::CommandCtx;

fn cmd_displace_atoms(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Displace_atoms command before simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("displace_atoms", "expected group and style"));
    }
    let bit = sim.find_group(&args[0])?;
    let style = args[1].as_str();
    let nparams = match style {
        "move" => 3,
        "ramp" => 6,
        "random" => 4,
        "rotate" => 7,
        w => return Err(CmdError::at(format!("Unknown displace_atoms style {w}"), w)),
    };
    if args.len() < 2 + nparams {
        return Err(illegal("displace_atoms", "missing argument(s)"));
    }
    let p = &args[2..2 + nparams];
    let mut scale_lattice = true;
    let mut i = 2 + nparams;
    while i < args.len() {
        match (args[i].as_str(), args.get(i + 1).map(|s| s.as_str())) {
            ("units", Some("box")) => scale_lattice = false,
            ("units", Some("lattice")) => scale_lattice = true,
            ("units", Some(w)) => {
                return Err(CmdError::at(format!("Illegal displace_atoms units {w}"), w))
            }
            (kw, _) => {
                return Err(CmdError::at(
                    format!("Unknown displace_atoms keyword: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    let sc = if scale_lattice {
        sim.domain.lattice_scale()
    } else {
        [1.0; 3]
    };
    sim.atoms.clear_ghosts();
    sim.print("Displacing atoms ...\n");
    let n = sim.atoms.nlocal;
    let dim = sim.domain.dimension;
    match style {
        "move" => {
            for d in 0..3 {
                let w = &p[d];
                let nv = NumOrVar::parse(w)?;
                match nv {
                    NumOrVar::Num(v) => {
                        for a in 0..n {
                            if sim.atoms.mask[a] & bit != 0 {
                                sim.atoms.x[a][d] += sc[d] * v;
                            }
                        }
                    }
                    NumOrVar::Var(name) => {
                        use crate::input::variables::VarStyle;
                        let st = sim.var_style(&name).ok_or_else(|| {
                            CmdError::at(
                                format!("Variable {name} for displace_atoms does not exist"),
                                w,
                            )
                        })?;
                        if matches!(st, VarStyle::Atom) {
                            let vals = sim.eval_atom(&name)?;
                            for a in 0..n {
                                if sim.atoms.mask[a] & bit != 0 {
                                    sim.atoms.x[a][d] += sc[d] * vals[a];
                                }
                            }
                        } else {
                            let v = sim.eval_equal(&name)?;
                            for a in 0..n {
                                if sim.atoms.mask[a] & bit != 0 {
                                    sim.atoms.x[a][d] += sc[d] * v;
                                }
                            }
                        }
                    }
                }
            }
        }
        "ramp" => {
            let dd = axis(&p[0])?;
            let dlo = sc[dd] * parse_f64(&p[1])?;
            let dhi = sc[dd] * parse_f64(&p[2])?;
            let cd = axis(&p[3])?;
            let clo = sc[cd] * parse_f64(&p[4])?;
            let chi = sc[cd] * parse_f64(&p[5])?;
            for a in 0..n {
                if sim.atoms.mask[a] & bit != 0 {
                    let f = ((sim.atoms.x[a][cd] - clo) / (chi - clo)).clamp(0.0, 1.0);
                    sim.atoms.x[a][dd] += dlo + f * (dhi - dlo);
                }
            }
        }
        "random" => {
            let dx = [
                sc[0] * parse_f64(&p[0])?,
                sc[1] * parse_f64(&p[1])?,
                sc[2] * parse_f64(&p[2])?,
            ];
            let seed = parse_i64(&p[3])?;
            if seed <= 0 {
                return Err(CmdError::at("Illegal displace_atoms random seed", &p[3]));
            }
            let seed = seed as i32;
            let mut rng = RanPark::new(seed);
            for a in 0..n {
                if sim.atoms.mask[a] & bit != 0 {
                    rng.reset(seed, sim.atoms.x[a]);
                    for d in 0..3 {
                        sim.atoms.x[a][d] += dx[d] * 2.0 * (rng.uniform() - 0.5);
                    }
                }
            }
        }
        _ => {
            let pt = [
                sc[0] * parse_f64(&p[0])?,
                sc[1] * parse_f64(&p[1])?,
                sc[2] * parse_f64(&p[2])?,
            ];
            let r = [parse_f64(&p[3])?, parse_f64(&p[4])?, parse_f64(&p[5])?];
            let theta = parse_f64(&p[6])?.to_radians();
            if dim == 2 && (r[0] != 0.0 || r[1] != 0.0) {
                return Err(CmdError::new("Invalid displace_atoms rotate axis for 2d"));
            }
            let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            if len == 0.0 {
                return Err(CmdError::new(
                    "Zero length rotation vector with displace_atoms",
                ));
            }
            let u = [r[0] / len, r[1] / len, r[2] / len];
            let (s, c) = theta.sin_cos();
            for a in 0..n {
                if sim.atoms.mask[a] & bit == 0 {
                    continue;
                }
                let x = sim.domain.unmap(sim.atoms.x[a], sim.atoms.image[a]);
                let d = [x[0] - pt[0], x[1] - pt[1], x[2] - pt[2]];
                let ddotr = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
                let a0 = [
                    pt[0] + ddotr * u[0],
                    pt[1] + ddotr * u[1],
                    pt[2] + ddotr * u[2],
                ];
                let b = [x[0] - a0[0], x[1] - a0[1], x[2] - a0[2]];
                let cx = [
                    u[1] * b[2] - u[2] * b[1],
                    u[2] * b[0] - u[0] * b[2],
                    u[0] * b[1] - u[1] * b[0],
                ];
                let mut xn = [0.0; 3];
                for k in 0..3 {
                    xn[k] = a0[k] + c * b[k] + s * cx[k];
                }
                if dim == 2 {
                    xn[2] = x[2];
                }
                sim.atoms.x[a] = xn;
                sim.atoms.image[a] = [0; 3];
            }
        }
    }
    // back into the periodic box (remap: atoms may have moved far)
    let dom = sim.domain.clone();
    for a in 0..n {
        let mut x = sim.atoms.x[a];
        let mut img = sim.atoms.image[a];
        dom.remap(&mut x, &mut img);
        sim.atoms.x[a] = x;
        sim.atoms.image[a] = img;
    }
    sim.domain.reset_box(&sim.atoms);
    let lost = (0..n)
        .filter(|&a| {
            (0..3).any(|d| {
                !sim.domain.periodic(d)
                    && sim.domain.boundary[d].contains(&Bound::Fixed)
                    && (sim.atoms.x[a][d] < sim.domain.boxlo[d]
                        || sim.atoms.x[a][d] > sim.domain.boxhi[d])
            })
        })
        .count();
    if lost > 0 {
        return Err(CmdError::new(format!(
            "Lost atoms via displace_atoms: original {n} current {}",
            n - lost
        )));
    }
    sim.atoms_changed();
    Ok(())
}

fn axis(w: &str) -> CmdResult<usize> {
    match w {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(CmdError::at(
            format!("Illegal dimension {w}: expected x, y or z"),
            w,
        )),
    }
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "displace_atoms",
    run: cmd_displace_atoms,
    doc: "displace_atoms g move|ramp|random|rotate ... [units box|lattice]",
}];
