//! The `region ID style args [side in|out] [units lattice|box] [move ..] [rotate ..] [open f]`
//! command: parses the deck's words (lattice scaling, INF/EDGE bounds, keywords) into a `system::region::Region`,
//! whose geometry (inside test, extent) lives in `system/region.rs`.

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::system::region::{extent_of, other_dims, Axial, Motion, Region, Shape};
use crate::engine::{illegal, parse_f64, parse_usize, CmdEntry, Sim};
use crate::input::boundary::CommandCtx;

/// LAMMPS `BIG` for INF bounds.
const BIG: f64 = 1.0e20;

pub static STYLES: &[(&str, &str)] = &[
    ("block", "block xlo xhi ylo yhi zlo zhi (INF, -INF, EDGE)"),
    ("sphere", "sphere x y z R"),
    ("cylinder", "cylinder x|y|z c1 c2 R lo hi"),
    ("cone", "cone x|y|z c1 c2 radlo radhi lo hi"),
    ("plane", "plane px py pz nx ny nz (inside = normal side)"),
    ("union", "union N reg1 reg2 ..."),
    ("intersect", "intersect N reg1 reg2 ..."),
    ("delete", "region ID delete"),
];

fn nargs_err(style: &str) -> CmdError {
    CmdError::new(format!(
        "Illegal region {style} command: missing argument(s)"
    ))
}

/// Parse a bound word: INF/-INF/EDGE need a box; numbers are scaled.
fn bound(sim: &Sim, w: &str, d: usize, hi: bool, scale: f64) -> CmdResult<f64> {
    match w {
        "INF" | "-INF" | "EDGE" => {
            if !sim.domain.box_exist {
                return Err(CmdError::at(
                    "Cannot use region INF or EDGE when box does not exist",
                    w,
                ));
            }
            // INF means "unbounded on this side" (LAMMPS: -BIG for a lo bound, BIG for hi)
            Ok(match w {
                "INF" | "-INF" => {
                    if hi {
                        BIG
                    } else {
                        -BIG
                    }
                }
                _ => {
                    if hi {
                        sim.domain.boxhi[d]
                    } else {
                        sim.domain.boxlo[d]
                    }
                }
            })
        }
        _ => Ok(scale * parse_f64(w)?),
    }
}

fn axis_of(w: &str) -> CmdResult<usize> {
    match w {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(CmdError::at(
            format!("Illegal region axis {w}: expected x, y or z"),
            w,
        )),
    }
}

pub fn cmd_region(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 2 {
        return Err(illegal("region", "expected ID and style"));
    }
    let id = args[0].clone();
    let style = args[1].as_str();
    if style == "delete" {
        let k = sim
            .find_region(&id)
            .ok_or_else(|| CmdError::at(format!("Delete region {id} does not exist"), &id))?;
        sim.regions.remove(k);
        return Ok(());
    }
    if sim.find_region(&id).is_some() {
        return Err(CmdError::at(format!("Reuse of region ID {id}"), &id));
    }
    if !id.chars().all(|c| c.is_alphanumeric() || c == '_') {
        return Err(CmdError::at(
            "Region ID must be alphanumeric or underscore characters",
            &id,
        ));
    }
    let nparams = match style {
        "block" | "cylinder" | "plane" => 6,
        "sphere" => 4,
        "cone" => 7,
        "union" | "intersect" => {
            let n = parse_usize(args.get(2).ok_or_else(|| nargs_err(style))?)?;
            if n < 1 {
                return Err(CmdError::new(format!(
                    "Illegal region {style} command: N must be >= 1"
                )));
            }
            n + 1
        }
        _ => {
            return Err(crate::input::unsupported::unsupported_style(
                "region",
                style,
                STYLES.iter().map(|(n, _)| *n),
            ));
        }
    };
    if args.len() < 2 + nparams {
        return Err(nargs_err(style));
    }
    let p = &args[2..2 + nparams];
    // keywords
    let mut side_in = true;
    let mut lattice_units = true;
    let mut open = false;
    let mut motion = Motion::default();
    let mut dynamic = false;
    let mut point = [0.0; 3];
    let mut i = 2 + nparams;
    while i < args.len() {
        let kw = args[i].as_str();
        let val = args.get(i + 1).map(|s| s.as_str());
        let missing = || {
            CmdError::at(
                format!("Illegal region {kw} command: missing argument(s)"),
                kw,
            )
        };
        match (kw, val) {
            ("move", _) => {
                if i + 4 > args.len() {
                    return Err(missing());
                }
                for d in 0..3 {
                    let w = &args[i + 1 + d];
                    if w != "NULL" {
                        let v = w.strip_prefix("v_").ok_or_else(|| {
                            CmdError::at(
                                format!(
                                    "Illegal region move {} displacement variable: {w}",
                                    ["x", "y", "z"][d]
                                ),
                                w,
                            )
                        })?;
                        motion.mvar[d] = Some(v.to_string());
                    }
                }
                motion.moveflag = true;
                dynamic = true;
                i += 4;
                continue;
            }
            ("rotate", _) => {
                if i + 8 > args.len() {
                    return Err(missing());
                }
                let w = &args[i + 1];
                let v = w
                    .strip_prefix("v_")
                    .ok_or_else(|| CmdError::at("Illegal region command", w))?;
                let mut axis = [0.0; 3];
                for d in 0..3 {
                    point[d] = parse_f64(&args[i + 2 + d])?;
                    axis[d] = parse_f64(&args[i + 5 + d])?;
                }
                motion.rot = Some((v.to_string(), [0.0; 3], axis));
                dynamic = true;
                i += 8;
                continue;
            }
            (_, None) => {
                return Err(CmdError::at(
                    format!("Illegal region {kw} command: missing argument(s)"),
                    kw,
                ))
            }
            ("side", Some("in")) => side_in = true,
            ("side", Some("out")) => side_in = false,
            ("side", Some(v)) => return Err(CmdError::at(format!("Illegal region side: {v}"), v)),
            ("units", Some("box")) => lattice_units = false,
            ("units", Some("lattice")) => lattice_units = true,
            ("units", Some(v)) => {
                return Err(CmdError::at(format!("Illegal region units: {v}"), v))
            }
            ("open", Some(v)) => {
                let f = parse_usize(v)?;
                if !(1..=6).contains(&f) {
                    return Err(CmdError::at(
                        format!("Illegal region open face index: {f}"),
                        v,
                    ));
                }
                open = true;
            }
            (_, Some(_)) => {
                return Err(CmdError::at(
                    format!("Illegal region command argument: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    if dynamic && matches!(style, "union" | "intersect") {
        return Err(CmdError::new("Region union or intersect cannot be dynamic"));
    }
    let sc = if lattice_units {
        sim.domain.lattice_scale()
    } else {
        [1.0; 3]
    };
    if let Some((_, p, axis)) = motion.rot.as_mut() {
        for d in 0..3 {
            p[d] = point[d] * sc[d];
        }
        let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if len == 0.0 {
            return Err(CmdError::new("Region cannot have 0 length rotation vector"));
        }
        for a in axis.iter_mut() {
            *a /= len;
        }
    }
    let shape = match style {
        "block" => {
            let mut lo = [0.0; 3];
            let mut hi = [0.0; 3];
            for d in 0..3 {
                lo[d] = bound(sim, &p[2 * d], d, false, sc[d])?;
                hi[d] = bound(sim, &p[2 * d + 1], d, true, sc[d])?;
                if lo[d] > hi[d] {
                    return Err(CmdError::new("Illegal region block command: lo > hi"));
                }
            }
            Shape::Block { lo, hi }
        }
        "sphere" => {
            let c = [
                sc[0] * parse_f64(&p[0])?,
                sc[1] * parse_f64(&p[1])?,
                sc[2] * parse_f64(&p[2])?,
            ];
            let r = sc[0] * parse_f64(&p[3])?;
            if r < 0.0 {
                return Err(CmdError::at("Illegal region sphere radius", &p[3]));
            }
            Shape::Sphere { c, r }
        }
        "cylinder" | "cone" => {
            let axis = axis_of(&p[0])?;
            let (a, b) = other_dims(axis);
            let c1 = sc[a] * parse_f64(&p[1])?;
            let c2 = sc[b] * parse_f64(&p[2])?;
            let nr = if style == "cone" { 2 } else { 1 };
            let mut rs = [0.0; 2];
            for k in 0..nr {
                rs[k] = sc[a] * parse_f64(&p[3 + k])?;
                if rs[k] < 0.0 {
                    return Err(CmdError::at(
                        format!("Illegal region {style} radius"),
                        &p[3 + k],
                    ));
                }
            }
            let lo = bound(sim, &p[3 + nr], axis, false, sc[axis])?;
            let hi = bound(sim, &p[4 + nr], axis, true, sc[axis])?;
            if lo > hi {
                return Err(CmdError::new(format!(
                    "Illegal region {style} command: lo > hi"
                )));
            }
            let ax = Axial {
                axis,
                c1,
                c2,
                lo,
                hi,
            };
            if style == "cone" {
                if lo == hi || lo <= -BIG || hi >= BIG {
                    return Err(CmdError::new(
                        "Illegal region cone command: lo and hi must be finite and differ",
                    ));
                }
                Shape::Cone {
                    ax,
                    rlo: rs[0],
                    rhi: rs[1],
                }
            } else {
                Shape::Cylinder { ax, r: rs[0] }
            }
        }
        "plane" => {
            let pp = [
                sc[0] * parse_f64(&p[0])?,
                sc[1] * parse_f64(&p[1])?,
                sc[2] * parse_f64(&p[2])?,
            ];
            let mut n = [
                sc[0] * parse_f64(&p[3])?,
                sc[1] * parse_f64(&p[4])?,
                sc[2] * parse_f64(&p[5])?,
            ];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if len == 0.0 {
                return Err(CmdError::new("Illegal region plane normal vector"));
            }
            for v in &mut n {
                *v /= len;
            }
            Shape::Plane { p: pp, n }
        }
        _ => {
            let ids: Vec<String> = p[1..].to_vec();
            for s in &ids {
                if sim.find_region(s).is_none() {
                    return Err(CmdError::at(
                        format!("Region {style} region ID {s} does not exist"),
                        s,
                    ));
                }
            }
            if style == "union" {
                Shape::Union(ids)
            } else {
                Shape::Intersect(ids)
            }
        }
    };
    // a dynamic region has no fixed bounding box (create_atoms scans the whole box for it)
    let extent = if side_in && !dynamic {
        extent_of(&sim.regions, &shape)
    } else {
        None
    };
    sim.regions.push(Region {
        id,
        style: style.to_string(),
        shape,
        inside: side_in,
        extent,
        open,
        motion: dynamic.then(|| Box::new(motion)),
    });
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "region",
    run: cmd_region,
    doc: "region ID block|sphere|cylinder|cone|plane|union|intersect args [side in|out] [units lattice|box] [move v_x v_y v_z] [rotate v_theta Px Py Pz Rx Ry Rz] [open f]",
}];
