//! Dump columns and snapshot text: which custom keywords are valid, each column's values and
//! format (LAMMPS DumpCustom::init_style precedence), and the text of one snapshot (the ITEM
//! headers, then one line per selected atom after thresholds and sorting).

use super::{Dump, DumpStyle, Sort, Thresh};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::{self, atom_prop, atom_prop_is_int, parse_ref};
use crate::engine::Sim;
use crate::format::{self, Spec};

/// Whether a custom keyword is valid (per-atom property, element, or a reference).
pub(super) fn check_keyword(sim: &Sim, kw: &str) -> CmdResult {
    if compute::is_atom_prop(kw) || kw == "element" || kw == "proc" || kw == "procp1" {
        return Ok(());
    }
    match parse_ref(kw) {
        Some(('c', id, idx)) => {
            let k = sim.find_compute(&id).ok_or_else(|| {
                CmdError::at(format!("Could not find dump custom compute ID {id}"), kw)
            })?;
            let c = sim.computes[k].as_ref().expect("compute slot");
            match (c.peratom_cols(), idx) {
                (None, _) => Err(CmdError::at(
                    format!("Dump custom compute {id} does not compute per-atom info"),
                    kw,
                )),
                (Some(0), Some(_)) => Err(CmdError::at(
                    format!("Dump custom compute {id} does not calculate per-atom array"),
                    kw,
                )),
                (Some(n), None) if n > 0 => Err(CmdError::at(
                    format!("Dump custom compute {id} does not calculate per-atom vector"),
                    kw,
                )),
                (Some(n), Some(i)) if n > 0 && (i == 0 || i > n) => Err(CmdError::at(
                    format!("Dump custom compute {id} vector is accessed out-of-range"),
                    kw,
                )),
                _ => Ok(()),
            }
        }
        Some(('f', id, _)) => {
            if sim.find_fix(&id).is_none() {
                return Err(CmdError::at(
                    format!("Could not find dump custom fix ID {id}"),
                    kw,
                ));
            }
            Ok(())
        }
        Some(('v', id, _)) => {
            if sim.var_style(&id).is_none() {
                return Err(CmdError::at(
                    format!("Could not find dump custom variable name {id}"),
                    kw,
                ));
            }
            Ok(())
        }
        _ => {
            let names = [
                "id", "mol", "type", "element", "mass", "x", "y", "z", "xs", "ys", "zs", "xu",
                "yu", "zu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "rho", "esph",
                "cv",
            ];
            let e = CmdError::at(format!("Invalid attribute {kw} in dump custom command"), kw);
            Err(match crate::api::suggest(kw, names) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            })
        }
    }
}

fn is_int_col(style: DumpStyle, kw: &str) -> bool {
    let _ = style;
    atom_prop_is_int(kw) || kw == "proc" || kw == "procp1"
}

/// Values of one column for all owned atoms.
fn column_values(sim: &mut Sim, kw: &str, groupbit: u32) -> CmdResult<Vec<f64>> {
    let n = sim.atoms.nlocal;
    if kw == "element" {
        return Ok((0..n).map(|i| sim.atoms.typ[i] as f64).collect());
    }
    if kw == "proc" {
        return Ok(vec![0.0; n]);
    }
    if kw == "procp1" {
        return Ok(vec![1.0; n]);
    }
    if compute::is_atom_prop(kw) {
        return Ok((0..n)
            .map(|i| atom_prop(sim, kw, i).unwrap_or(0.0))
            .collect());
    }
    let Some((kind, id, idx)) = parse_ref(kw) else {
        return Err(CmdError::at(
            format!("Invalid attribute {kw} in dump custom command"),
            kw,
        ));
    };
    let v = compute::peratom_ref(sim, kind, &id, idx, "dump custom", groupbit)?;
    if v.len() < n {
        return Err(CmdError::at(
            format!("dump custom: {kw} returned too few per-atom values"),
            kw,
        ));
    }
    Ok(v)
}

/// Format spec per column (LAMMPS DumpCustom::init_style precedence).
fn column_formats(d: &Dump, cols: &[String]) -> CmdResult<Vec<Spec>> {
    let line: Vec<String> = d
        .format_line
        .as_deref()
        .map(|l| l.split_whitespace().map(String::from).collect())
        .unwrap_or_default();
    let mut out = Vec::new();
    for (i, kw) in cols.iter().enumerate() {
        let int = is_int_col(d.style, kw);
        let f = if kw == "element" {
            "%s".to_string()
        } else if let Some(c) = d.format_col.get(i).cloned().flatten() {
            c
        } else if int {
            d.format_int
                .clone()
                .or_else(|| line.get(i).cloned())
                .unwrap_or_else(|| "%d".into())
        } else {
            d.format_float
                .clone()
                .or_else(|| line.get(i).cloned())
                .unwrap_or_else(|| "%g".into())
        };
        if f == "%s" {
            out.push(format::parse("%g").map_err(CmdError::new)?);
            continue;
        }
        out.push(
            format::parse(&f)
                .map_err(|e| CmdError::new(format!("Invalid dump_modify format '{f}': {e}")))?,
        );
    }
    Ok(out)
}

fn thresh_pass(t: &Thresh, v: f64) -> bool {
    t.op.holds(v, t.value)
}

/// The text of one snapshot of dump `d` at the current step.
/// The columns of a snapshot, their values for every owned atom, and the atoms written (group,
/// thresholds and sort applied), in order.
pub(super) fn select(
    sim: &mut Sim,
    d: &Dump,
) -> CmdResult<(Vec<String>, Vec<Vec<f64>>, Vec<usize>)> {
    let cols = d.columns();
    let mut vals: Vec<Vec<f64>> = Vec::with_capacity(cols.len());
    // each distinct attribute once per snapshot, columns first, then thresholds (LAMMPS
    // evaluates each distinct variable once: random() draws once per atom per snapshot)
    for (c, kw) in cols.iter().enumerate() {
        let v = match cols[..c].iter().position(|k| k == kw) {
            Some(p) => vals[p].clone(),
            None => column_values(sim, kw, d.groupbit)?,
        };
        vals.push(v);
    }
    let n = sim.atoms.nlocal;
    let mut sel: Vec<usize> = (0..n)
        .filter(|&i| sim.atoms.mask[i] & d.groupbit != 0)
        .collect();
    for t in &d.thresh {
        let tv = match cols.iter().position(|k| *k == t.key) {
            Some(p) => vals[p].clone(),
            None => column_values(sim, &t.key, d.groupbit)?,
        };
        sel.retain(|&i| thresh_pass(t, tv[i]));
    }
    match d.sort {
        Sort::Off => {}
        Sort::Id => sel.sort_by_key(|&i| sim.atoms.tag[i]),
        Sort::Col(c, desc) => {
            let v = &vals[c];
            sel.sort_by(|&a, &b| {
                let o = v[a].partial_cmp(&v[b]).unwrap_or(std::cmp::Ordering::Equal);
                if desc {
                    o.reverse()
                } else {
                    o
                }
            });
        }
    }
    Ok((cols, vals, sel))
}

pub(super) fn snapshot(sim: &mut Sim, d: &mut Dump) -> CmdResult<String> {
    let (cols, vals, sel) = select(sim, d)?;
    let specs = column_formats(d, &cols)?;
    let mut s = String::with_capacity(64 * (sel.len() + 10));
    if d.units && !d.units_written {
        s += &format!("ITEM: UNITS\n{}\n", sim.units.name);
        d.units_written = true;
    }
    if d.time {
        s += &format!("ITEM: TIME\n{}\n", format::fmt_g(sim.time(), 16));
    }
    let b = &sim.domain;
    let e = |v: f64| format::sprintf("%-1.16e", v).unwrap_or_else(|_| v.to_string());
    s += &format!(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {}\n{} {}\n{} {}\n{} {}\n",
        sim.ntimestep,
        sel.len(),
        b.boundary_string(),
        e(b.boxlo[0]),
        e(b.boxhi[0]),
        e(b.boxlo[1]),
        e(b.boxhi[1]),
        e(b.boxlo[2]),
        e(b.boxhi[2])
    );
    let names: Vec<String> = cols
        .iter()
        .enumerate()
        .map(|(i, c)| {
            d.colname
                .get(i)
                .cloned()
                .flatten()
                .unwrap_or_else(|| c.clone())
        })
        .collect();
    s += &format!("ITEM: ATOMS {}\n", names.join(" "));
    for &i in &sel {
        for (k, kw) in cols.iter().enumerate() {
            if k > 0 {
                s.push(' ');
            }
            if kw == "element" {
                let t = sim.atoms.typ[i];
                s += d.element.get(t.wrapping_sub(1)).map_or("C", |x| x.as_str());
            } else {
                s += &format::apply(&specs[k], vals[k][i]);
            }
        }
        s.push('\n');
    }
    Ok(s)
}
