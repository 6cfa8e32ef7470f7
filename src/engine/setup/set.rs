//! `set atom|type|mol|group|region ID keyword value ...`: per-atom properties (type,
//! type/fraction, x y z vx vy vz, image, mol, sph/rho sph/e sph/cv and the USER-SPH meso names).
//! Values are constants or atom-style variables `v_name`.

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::setup::random::RanPark;
use crate::engine::{illegal, parse_f64, parse_i64, CmdEntry, NumOrVar, Sim};
use crate::input::boundary::CommandCtx;
use crate::input::variables::VarStyle;

/// Expand an ID bound `n`, `*`, `n*`, `*m`, `n*m` within 1..=nmax, with lmp's checks
/// (utils::bounds): IDs start at 1, and the range must be ordered and inside 1..=nmax.
pub fn id_bounds(w: &str, nmax: i64) -> CmdResult<(i64, i64)> {
    let bad = || CmdError::at(format!("Invalid range string: {w}"), w);
    let (lo, hi) = match w.split_once('*') {
        None => {
            let v = w.parse::<i64>().map_err(|_| bad())?;
            (v, v)
        }
        Some((a, b)) => {
            let lo = if a.is_empty() {
                1
            } else {
                a.parse::<i64>().map_err(|_| bad())?
            };
            let hi = if b.is_empty() {
                nmax
            } else {
                b.parse::<i64>().map_err(|_| bad())?
            };
            (lo, hi)
        }
    };
    if lo <= 0 || hi <= 0 {
        return Err(bad());
    }
    let out =
        |n: i64, top: i64| CmdError::at(format!("Numeric index {n} is out of bounds (1-{top})"), w);
    if hi > nmax {
        return Err(out(hi, nmax));
    }
    if lo > hi {
        return Err(out(lo, hi));
    }
    Ok((lo, hi))
}

/// Which owned atoms a `set` style selects.
fn select(sim: &mut Sim, style: &str, id: &str) -> CmdResult<Vec<bool>> {
    let n = sim.atoms.nlocal;
    Ok(match style {
        "atom" => {
            // lmp bounds atom IDs by MAXTAGINT only: an ID that no atom has selects nothing
            let (lo, hi) = id_bounds(id, i64::MAX)?;
            (0..n)
                .map(|i| (lo..=hi).contains(&sim.atoms.tag[i]))
                .collect()
        }
        "type" => {
            let (lo, hi) = id_bounds(id, sim.atoms.ntypes as i64)?;
            (0..n)
                .map(|i| (lo..=hi).contains(&(sim.atoms.typ[i] as i64)))
                .collect()
        }
        "mol" => {
            if !sim.atoms.style.molecular {
                return Err(CmdError::new("Cannot use set mol with no molecule IDs"));
            }
            let (lo, hi) = id_bounds(id, i64::MAX)?;
            (0..n)
                .map(|i| (lo..=hi).contains(&sim.atoms.molecule[i]))
                .collect()
        }
        "group" => {
            let bit = sim.find_group(id)?;
            (0..n).map(|i| sim.atoms.mask[i] & bit != 0).collect()
        }
        "region" => {
            let k = sim
                .find_region(id)
                .ok_or_else(|| CmdError::at(format!("Set region ID {id} does not exist"), id))?;
            sim.region_prematch(k)?;
            (0..n)
                .map(|i| {
                    crate::engine::system::region::inside(
                        &sim.regions,
                        &sim.regions[k],
                        sim.atoms.x[i],
                    )
                })
                .collect()
        }
        w => return Err(CmdError::at(format!("Unknown set command style: {w}"), w)),
    })
}

/// A per-atom value: constant or atom-style variable (equal-style rejected as LAMMPS does).
fn values(sim: &mut Sim, w: &str) -> CmdResult<Vec<f64>> {
    match NumOrVar::parse(w)? {
        NumOrVar::Num(v) => Ok(vec![v; sim.atoms.nlocal]),
        NumOrVar::Var(name) => match sim.var_style(&name) {
            None => Err(CmdError::at(
                format!("Variable name {name} for set command does not exist"),
                w,
            )),
            Some(VarStyle::Atom) => sim.eval_atom(&name),
            Some(_) => Err(CmdError::at(
                format!("Variable {w} for set command is invalid style"),
                w,
            )),
        },
    }
}

fn cmd_set(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Set command before simulation box is defined",
        ));
    }
    if sim.atoms.nlocal == 0 && sim.natoms == 0 {
        return Err(CmdError::new("Set command on system without atoms"));
    }
    if args.len() < 4 {
        return Err(illegal("set", "expected style ID keyword value"));
    }
    let sel = select(sim, &args[0], &args[1])?;
    let n = sim.atoms.nlocal;
    sim.print("Setting atom values ...\n");
    let mut i = 2;
    let mut types_changed = false;
    while i < args.len() {
        let kw = args[i].as_str();
        let need = |k: usize| -> CmdResult {
            if i + k >= args.len() {
                Err(CmdError::at(
                    format!("Illegal set {kw} command: missing value(s)"),
                    kw,
                ))
            } else {
                Ok(())
            }
        };
        let mut count = 0usize;
        let sph = sim.atoms.style.sph;
        let sph_key = |k: &str| -> Option<usize> {
            match k {
                "sph/rho" | "meso/rho" | "meso_rho" => Some(0),
                "sph/e" | "meso/e" | "meso_e" => Some(1),
                "sph/cv" | "meso/cv" | "meso_cv" => Some(2),
                _ => None,
            }
        };
        match kw {
            "type" => {
                need(1)?;
                let w = &args[i + 1];
                let vals = values(sim, w)?;
                for a in 0..n {
                    if sel[a] {
                        let t = vals[a] as i64;
                        if t <= 0 || t as usize > sim.atoms.ntypes {
                            return Err(CmdError::at(
                                "Invalid value in set command: atom type out of range",
                                w,
                            ));
                        }
                        sim.atoms.typ[a] = t as usize;
                        count += 1;
                    }
                }
                types_changed = true;
                i += 2;
            }
            "type/fraction" => {
                need(3)?;
                let t = parse_i64(&args[i + 1])?;
                if t <= 0 || t as usize > sim.atoms.ntypes {
                    return Err(CmdError::at(
                        "Invalid type value in set command",
                        &args[i + 1],
                    ));
                }
                let frac = parse_f64(&args[i + 2])?;
                if !(0.0..=1.0).contains(&frac) {
                    return Err(CmdError::at(
                        "Invalid fraction value in set command",
                        &args[i + 2],
                    ));
                }
                let seed = parse_i64(&args[i + 3])?;
                if seed <= 0 || seed > i32::MAX as i64 {
                    return Err(CmdError::at(
                        "Invalid random number seed in set command",
                        &args[i + 3],
                    ));
                }
                let seed = seed as i32;
                let mut rng = RanPark::new(seed);
                for a in 0..n {
                    if sel[a] {
                        rng.reset(seed, sim.atoms.x[a]);
                        if rng.uniform() >= frac {
                            continue;
                        }
                        sim.atoms.typ[a] = t as usize;
                        count += 1;
                    }
                }
                types_changed = true;
                i += 4;
            }
            "x" | "y" | "z" | "vx" | "vy" | "vz" => {
                need(1)?;
                let vals = values(sim, &args[i + 1])?;
                let d = match kw {
                    "x" | "vx" => 0,
                    "y" | "vy" => 1,
                    _ => 2,
                };
                let vel = kw.starts_with('v');
                for a in 0..n {
                    if sel[a] {
                        if vel {
                            sim.atoms.v[a][d] = vals[a];
                        } else {
                            sim.atoms.x[a][d] = vals[a];
                        }
                        count += 1;
                    }
                }
                i += 2;
            }
            "image" => {
                need(3)?;
                let mut im: [Option<i32>; 3] = [None; 3];
                for d in 0..3 {
                    let w = &args[i + 1 + d];
                    if w != "NULL" {
                        let v = parse_i64(w)? as i32;
                        if v != 0 && !sim.domain.periodic(d) {
                            return Err(CmdError::at(
                                "Cannot set non-zero image flag for non-periodic dimension",
                                w,
                            ));
                        }
                        im[d] = Some(v);
                    }
                }
                for a in 0..n {
                    if sel[a] {
                        for d in 0..3 {
                            if let Some(v) = im[d] {
                                sim.atoms.image[a][d] = v;
                            }
                        }
                        count += 1;
                    }
                }
                i += 4;
            }
            "mol" => {
                need(1)?;
                if !sim.atoms.style.molecular {
                    return Err(CmdError::new(format!(
                        "Cannot set attribute mol for atom style {}",
                        sim.atoms.style.name
                    )));
                }
                let vals = values(sim, &args[i + 1])?;
                for a in 0..n {
                    if sel[a] {
                        if vals[a] < 0.0 {
                            return Err(CmdError::at("Invalid value in set command", &args[i + 1]));
                        }
                        sim.atoms.molecule[a] = vals[a] as i64;
                        count += 1;
                    }
                }
                i += 2;
            }
            k if sph_key(k).is_some() => {
                need(1)?;
                if !sph {
                    return Err(CmdError::new(format!(
                        "Cannot set attribute {k} for atom style {}",
                        sim.atoms.style.name
                    )));
                }
                let which = sph_key(k).unwrap_or(0);
                let vals = values(sim, &args[i + 1])?;
                for a in 0..n {
                    if sel[a] {
                        match which {
                            0 => sim.atoms.rho[a] = vals[a],
                            1 => sim.atoms.esph[a] = vals[a],
                            _ => sim.atoms.cv[a] = vals[a],
                        }
                        count += 1;
                    }
                }
                i += 2;
            }
            "mass" | "density" | "density/disc" | "diameter" | "charge" | "quat" | "omega"
            | "angmom" | "dipole" | "spin" | "temperature" | "volume" | "radius/electron"
            | "shape" | "length" | "tri" | "theta" | "bond" | "angle" | "dihedral" | "improper"
            | "edpd/temp" | "edpd/cv" | "cc" | "smd/mass/density" | "smd/contact/radius"
            | "dpd/theta" | "epsilon" => {
                return Err(CmdError::at(
                    format!(
                        "Cannot set attribute {kw} for atom style {}",
                        if sim.atoms.style.name.is_empty() {
                            "atomic"
                        } else {
                            &sim.atoms.style.name
                        }
                    ),
                    kw,
                ));
            }
            _ => {
                let known = [
                    "type",
                    "type/fraction",
                    "x",
                    "y",
                    "z",
                    "vx",
                    "vy",
                    "vz",
                    "image",
                    "mol",
                    "sph/rho",
                    "sph/e",
                    "sph/cv",
                ];
                let e = CmdError::at(format!("Unknown set command keyword: {kw}"), kw);
                return Err(match crate::api::suggest(kw, known) {
                    Some(s) => e.hint(format!("did you mean '{s}'?")),
                    None => e,
                });
            }
        }
        sim.print(&format!("  {count} settings made for {kw}\n"));
    }
    if types_changed {
        crate::engine::system::comm::forward_type_mask(&mut sim.atoms);
        sim.atoms_changed();
    }
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "set",
    run: cmd_set,
    doc: "set atom|type|mol|group|region ID type|type/fraction|x|y|z|vx|vy|vz|image|mol|sph/rho|sph/e|sph/cv value ...",
}];

#[cfg(test)]
mod tests {
    use super::id_bounds;

    #[test]
    fn bounds() {
        assert_eq!(id_bounds("3", 10).unwrap(), (3, 3));
        assert_eq!(id_bounds("*", 10).unwrap(), (1, 10));
        assert_eq!(id_bounds("2*", 10).unwrap(), (2, 10));
        assert_eq!(id_bounds("*4", 10).unwrap(), (1, 4));
        assert!(id_bounds("x", 10).is_err());
        // lmp: IDs start at 1; ranges must be ordered and within 1..=nmax
        assert!(id_bounds("0", 10).is_err());
        assert!(id_bounds("0*3", 10).is_err());
        assert!(id_bounds("11", 10).is_err());
        assert!(id_bounds("3*2", 10).is_err());
    }
}
