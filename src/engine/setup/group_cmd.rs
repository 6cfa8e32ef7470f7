//! The `group` command: type, id, molecule (lists with a:b[:c] ranges or a logical operator),
//! region, variable, subtract, union, intersect, include molecule, delete, clear, empty,
//! dynamic, static. Prints "N atoms in group NAME" as LAMMPS does.

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::setup::group_dynamic::FixGroupDynamic;
use crate::engine::{illegal, parse_i64, parse_usize, CmdEntry, Sim};
use crate::input::boundary::CommandCtx;
use crate::input::variables::VarStyle;

fn count(sim: &Sim, bit: u32) -> usize {
    sim.atoms.mask[..sim.atoms.nlocal]
        .iter()
        .filter(|&&m| m & bit != 0)
        .count()
}

/// Parse `a`, `a:b` or `a:b:c` into (lo, hi, stride).
fn range(w: &str) -> CmdResult<(i64, i64, i64)> {
    let p: Vec<&str> = w.split(':').collect();
    let num = |s: &str| parse_i64(s);
    match p.len() {
        1 => {
            let v = num(p[0])?;
            Ok((v, v, 1))
        }
        2 => Ok((num(p[0])?, num(p[1])?, 1)),
        3 => {
            let s = num(p[2])?;
            if s <= 0 {
                return Err(CmdError::at("Illegal range increment value", w));
            }
            Ok((num(p[0])?, num(p[1])?, s))
        }
        _ => Err(CmdError::at(format!("Illegal range string {w}"), w)),
    }
}

fn remove_dynamic_fix(sim: &mut Sim, name: &str) {
    let fid = format!("GROUP_{name}");
    if let Some(k) = sim.find_fix(&fid) {
        sim.fixes.remove(k);
    }
}

fn cmd_group(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Group command before simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("group", "expected ID and style"));
    }
    let name = args[0].as_str();
    let style = args[1].as_str();
    if style == "delete" {
        let g = sim.groups.find(name).ok_or_else(|| {
            CmdError::at(format!("Could not find group delete group ID {name}"), name)
        })?;
        if g == 0 {
            return Err(CmdError::new("Cannot delete group all"));
        }
        let bit = 1u32 << g;
        if sim
            .fixes
            .iter()
            .flatten()
            .any(|f| f.groupbit() == bit && f.style() != "GROUP")
        {
            return Err(CmdError::new(format!(
                "Cannot delete group {name} currently used by a fix"
            )));
        }
        remove_dynamic_fix(sim, name);
        for m in sim.atoms.mask.iter_mut() {
            *m &= !bit;
        }
        sim.groups.delete(g);
        return Ok(());
    }
    if style == "clear" {
        let bit = sim.find_group(name)?;
        if bit == 1 {
            return Err(CmdError::new("Cannot clear group all"));
        }
        for m in sim.atoms.mask.iter_mut() {
            *m &= !bit;
        }
        return Ok(());
    }
    if !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
        return Err(CmdError::at(
            "Group ID must be alphanumeric or underscore characters",
            name,
        ));
    }
    let g = sim
        .groups
        .find_or_create(name)
        .map_err(|e| CmdError::new(format!("{e} (LAMMPS allows 32 including all)")))?;
    let bit = 1u32 << g;
    if g == 0 && style != "static" {
        return Err(CmdError::new("Cannot assign atoms to group all"));
    }
    let n = sim.atoms.nlocal;
    let rest = &args[2..];
    let mut add = vec![false; n];
    match style {
        "empty" => {}
        "region" => {
            if rest.is_empty() {
                return Err(illegal("group", "region needs a region ID"));
            }
            for r in rest {
                let k = sim
                    .find_region(r)
                    .ok_or_else(|| CmdError::at(format!("Group region {r} does not exist"), r))?;
                sim.region_prematch(k)?;
                for (i, a) in add.iter_mut().enumerate() {
                    if crate::engine::system::region::inside(
                        &sim.regions,
                        &sim.regions[k],
                        sim.atoms.x[i],
                    ) {
                        *a = true;
                    }
                }
            }
        }
        "type" | "id" | "molecule" => {
            if rest.is_empty() {
                return Err(illegal("group", &format!("{style} needs values")));
            }
            if style == "molecule" && !sim.atoms.style.molecular {
                return Err(CmdError::new(
                    "Group molecule command requires atom attribute molecule",
                ));
            }
            let val = |sim: &Sim, i: usize| -> i64 {
                match style {
                    "type" => sim.atoms.typ[i] as i64,
                    "id" => sim.atoms.tag[i],
                    _ => sim.atoms.molecule[i],
                }
            };
            let ops = ["<", ">", "<=", ">=", "==", "!=", "<>"];
            if ops.contains(&rest[0].as_str()) {
                let op = rest[0].as_str();
                let want = if op == "<>" { 3 } else { 2 };
                if rest.len() != want {
                    return Err(illegal(
                        "group",
                        &format!("operator {op} needs {} value(s)", want - 1),
                    ));
                }
                let b1 = parse_i64(&rest[1])?;
                let b2 = if op == "<>" { parse_i64(&rest[2])? } else { 0 };
                for (i, a) in add.iter_mut().enumerate() {
                    let v = val(sim, i);
                    *a = match op {
                        "<" => v < b1,
                        ">" => v > b1,
                        "<=" => v <= b1,
                        ">=" => v >= b1,
                        "==" => v == b1,
                        "!=" => v != b1,
                        _ => v >= b1 && v <= b2,
                    };
                }
            } else {
                let rs: Vec<(i64, i64, i64)> =
                    rest.iter().map(|w| range(w)).collect::<CmdResult<_>>()?;
                for (i, a) in add.iter_mut().enumerate() {
                    let v = val(sim, i);
                    if rs
                        .iter()
                        .any(|&(lo, hi, s)| v >= lo && v <= hi && (v - lo) % s == 0)
                    {
                        *a = true;
                    }
                }
            }
        }
        "variable" => {
            if rest.len() != 1 {
                return Err(illegal("group", "variable needs one variable name"));
            }
            let v = &rest[0];
            match sim.var_style(v) {
                None => {
                    return Err(CmdError::at(
                        format!("Variable name {v} for group does not exist"),
                        v,
                    ))
                }
                Some(VarStyle::Atom) => {}
                Some(_) => {
                    return Err(CmdError::at(
                        format!("Variable {v} for group is invalid style"),
                        v,
                    ))
                }
            }
            let vals = sim.eval_atom(v)?;
            for (i, a) in add.iter_mut().enumerate() {
                *a = vals[i] != 0.0;
            }
        }
        "subtract" | "union" | "intersect" => {
            let min = if style == "union" { 1 } else { 2 };
            if rest.len() < min {
                return Err(illegal(
                    "group",
                    &format!("{style} needs at least {min} group IDs"),
                ));
            }
            let bits: Vec<u32> = rest
                .iter()
                .map(|w| {
                    sim.groups.bit(w).ok_or_else(|| {
                        CmdError::at(format!("Group ID {w} does not exist"), w.as_str())
                    })
                })
                .collect::<CmdResult<_>>()?;
            for (i, a) in add.iter_mut().enumerate() {
                let m = sim.atoms.mask[i];
                *a = match style {
                    "subtract" => m & bits[0] != 0 && bits[1..].iter().all(|b| m & b == 0),
                    "union" => bits.iter().any(|b| m & b != 0),
                    _ => bits.iter().all(|b| m & b != 0),
                };
            }
        }
        "include" => {
            if rest.len() != 1 || rest[0] != "molecule" {
                return Err(illegal("group", "expected: include molecule"));
            }
            if !sim.atoms.style.molecular {
                return Err(CmdError::new(
                    "Group include molecule command requires atom attribute molecule",
                ));
            }
            let mols: std::collections::HashSet<i64> = (0..n)
                .filter(|&i| sim.atoms.mask[i] & bit != 0 && sim.atoms.molecule[i] != 0)
                .map(|i| sim.atoms.molecule[i])
                .collect();
            for (i, a) in add.iter_mut().enumerate() {
                *a = mols.contains(&sim.atoms.molecule[i]);
            }
        }
        "dynamic" => {
            if rest.is_empty() {
                return Err(illegal("group", "dynamic needs a parent group"));
            }
            let parentbit = sim.find_group(&rest[0])?;
            if parentbit == bit {
                return Err(CmdError::new(
                    "Group dynamic parent group cannot be dynamic group itself",
                ));
            }
            let mut region = None;
            let mut var = None;
            let mut every = 1u64;
            let mut k = 1;
            while k < rest.len() {
                let kw = rest[k].as_str();
                let v = rest.get(k + 1).ok_or_else(|| {
                    CmdError::at(
                        format!("Illegal group dynamic command: missing value after {kw}"),
                        kw,
                    )
                })?;
                match kw {
                    "region" => {
                        if sim.find_region(v).is_none() {
                            return Err(CmdError::at(
                                format!("Region {v} for dynamic group {name} does not exist"),
                                v,
                            ));
                        }
                        region = Some(v.clone());
                    }
                    "var" => {
                        if sim.var_style(v).is_none() {
                            return Err(CmdError::at(
                                format!("Variable '{v}' for dynamic group {name} does not exist"),
                                v,
                            ));
                        }
                        var = Some(v.clone());
                    }
                    "every" => {
                        every = parse_usize(v)? as u64;
                        if every == 0 {
                            return Err(CmdError::at("Illegal group dynamic every value", v));
                        }
                    }
                    "property" => {
                        return Err(CmdError::at(
                            "group dynamic property is not supported by dmp",
                            kw,
                        ));
                    }
                    _ => {
                        return Err(CmdError::at(
                            format!("Unknown group dynamic keyword: {kw}"),
                            kw,
                        ))
                    }
                }
                k += 2;
            }
            remove_dynamic_fix(sim, name);
            let pg = sim.groups.find(&rest[0]).unwrap_or(0);
            sim.groups.dynamic[g] = Some(crate::engine::system::group::DynamicGroup {
                parent: pg,
                region: region.clone(),
                variable: var.clone(),
                property: None,
                every,
            });
            sim.fixes.push(Some(Box::new(FixGroupDynamic {
                id: format!("GROUP_{name}"),
                name: name.to_string(),
                gbit: bit,
                parentbit,
                region,
                var,
                every,
            })));
            sim.print(&format!("dynamic group {name} defined\n"));
            return Ok(());
        }
        "static" => {
            if g == 0 {
                return Err(CmdError::new("Cannot make group all static"));
            }
            remove_dynamic_fix(sim, name);
            sim.groups.dynamic[g] = None;
        }
        _ => {
            let known = [
                "type",
                "id",
                "molecule",
                "region",
                "variable",
                "subtract",
                "union",
                "intersect",
                "include",
                "delete",
                "clear",
                "empty",
                "dynamic",
                "static",
            ];
            let e = CmdError::at(format!("Unknown group command style: {style}"), style);
            return Err(match crate::api::suggest(style, known) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            });
        }
    }
    if style != "static" && sim.groups.dynamic[g].is_some() {
        return Err(CmdError::new(format!(
            "Cannot add atoms to dynamic group {name}; use 'group {name} static' first"
        )));
    }
    for (i, a) in add.iter().enumerate() {
        if *a {
            sim.atoms.mask[i] |= bit;
        }
    }
    crate::engine::system::comm::forward_type_mask(&mut sim.atoms);
    let c = count(sim, bit);
    sim.print(&format!("{c} atoms in group {name}\n"));
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "group",
    run: cmd_group,
    doc: "group ID type|id|molecule|region|variable|subtract|union|intersect|include molecule|delete|clear|empty|dynamic|static ...",
}];

#[cfg(test)]
mod tests {
    use super::range;

    #[test]
    fn ranges() {
        assert_eq!(range("1:20:3").unwrap(), (1, 20, 3));
        assert_eq!(range("5").unwrap(), (5, 5, 1));
        assert!(range("1:2:0").is_err());
    }
}
