//! The `dump_modify` command: sort, first, every, format, append, pad, thresh, colname,
//! element, scale, image, units and time of an existing dump (also `write_dump ... modify`).

use super::snapshot::check_keyword;
use super::{Dump, Sort, Thresh};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_bool, parse_f64, parse_i64, Sim};
use crate::input::boundary::CommandCtx;
use crate::input::expr::Cmp;

/// Column index for `dump_modify format N|keyword` / `colname` / `sort N`.
fn column_of(d: &Dump, w: &str) -> Option<usize> {
    let cols = d.columns();
    if let Ok(i) = w.parse::<i64>() {
        let n = cols.len() as i64;
        let i = if i < 0 { n + i + 1 } else { i };
        return (i >= 1 && i <= n).then(|| (i - 1) as usize);
    }
    cols.iter().position(|c| c == w)
}

pub(super) fn modify(sim: &mut Sim, d: &mut Dump, args: &[String]) -> CmdResult {
    let mut k = 0;
    let need = |k: usize, n: usize, what: &str| -> CmdResult {
        if k + n > args.len() {
            Err(CmdError::new(format!(
                "Illegal dump_modify {what} command: missing argument(s)"
            )))
        } else {
            Ok(())
        }
    };
    while k < args.len() {
        let key = args[k].as_str();
        match key {
            "sort" => {
                need(k, 2, key)?;
                d.sort = match args[k + 1].as_str() {
                    "off" => Sort::Off,
                    "id" => Sort::Id,
                    w => {
                        let n = parse_i64(w)?;
                        if n == 0 || n.unsigned_abs() as usize > d.columns().len() {
                            return Err(CmdError::at(
                                format!("Invalid dump_modify sort column {w}"),
                                w,
                            ));
                        }
                        Sort::Col(n.unsigned_abs() as usize - 1, n < 0)
                    }
                };
                k += 2;
            }
            "first" => {
                need(k, 2, key)?;
                d.first = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "every" => {
                need(k, 2, key)?;
                let n = parse_i64(&args[k + 1])?;
                if n <= 0 {
                    return Err(CmdError::at(
                        "Illegal dump_modify every value: must be > 0",
                        &args[k + 1],
                    ));
                }
                d.every = n as u64;
                k += 2;
            }
            "append" => {
                need(k, 2, key)?;
                d.append = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "pad" => {
                need(k, 2, key)?;
                d.pad = crate::engine::parse_usize(&args[k + 1])?;
                k += 2;
            }
            "scale" => {
                need(k, 2, key)?;
                d.scale = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "image" => {
                need(k, 2, key)?;
                d.image = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "units" => {
                need(k, 2, key)?;
                d.units = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "time" => {
                need(k, 2, key)?;
                d.time = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "flush" => {
                need(k, 2, key)?;
                parse_bool(&args[k + 1])?;
                k += 2;
            }
            "element" => {
                let nt = sim.atoms.ntypes;
                need(k, 1 + nt, key)?;
                d.element = args[k + 1..k + 1 + nt].to_vec();
                k += 1 + nt;
            }
            "colname" => {
                need(k, 2, key)?;
                if args[k + 1] == "default" {
                    d.colname.iter_mut().for_each(|c| *c = None);
                    k += 2;
                    continue;
                }
                need(k, 3, key)?;
                let c = column_of(d, &args[k + 1]).ok_or_else(|| {
                    CmdError::at(
                        format!("Incorrect dump_modify column ID {}", args[k + 1]),
                        &args[k + 1],
                    )
                })?;
                d.colname[c] = Some(args[k + 2].clone());
                k += 3;
            }
            "thresh" => {
                need(k, 2, key)?;
                if args[k + 1] == "none" {
                    d.thresh.clear();
                    k += 2;
                    continue;
                }
                need(k, 4, key)?;
                let tk = args[k + 1].clone();
                check_keyword(sim, &tk)?;
                let o = args[k + 2].as_str();
                let op = Cmp::parse(o).ok_or_else(|| {
                    CmdError::at(format!("Invalid dump_modify thresh operator {o}"), o)
                })?;
                let value = parse_f64(&args[k + 3])?;
                d.thresh.push(Thresh { key: tk, op, value });
                k += 4;
            }
            "format" => {
                need(k, 2, key)?;
                if args[k + 1] == "none" {
                    d.format_line = None;
                    d.format_int = None;
                    d.format_float = None;
                    d.format_col.iter_mut().for_each(|c| *c = None);
                    k += 2;
                    continue;
                }
                need(k, 3, key)?;
                let f = args[k + 2].clone();
                match args[k + 1].as_str() {
                    "line" => d.format_line = Some(f),
                    "int" => d.format_int = Some(f),
                    "float" => d.format_float = Some(f),
                    w => {
                        let c = column_of(d, w).ok_or_else(|| {
                            CmdError::at(format!("Invalid dump_modify format column {w}"), w)
                        })?;
                        d.format_col[c] = Some(f);
                    }
                }
                k += 3;
            }
            o => {
                let names = [
                    "sort", "first", "every", "append", "pad", "scale", "image", "units", "time",
                    "element", "colname", "thresh", "format", "flush",
                ];
                let e = CmdError::at(format!("Unknown dump_modify keyword: {o}"), o);
                return Err(match crate::api::suggest(o, names) {
                    Some(s) => e.hint(format!("did you mean '{s}'?")),
                    None => e,
                });
            }
        }
    }
    Ok(())
}

pub(super) fn cmd_dump_modify(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 2 {
        return Err(CmdError::new(
            "Illegal dump_modify command: missing argument(s)",
        ));
    }
    let k = sim
        .dumps
        .iter()
        .position(|d| d.id == args[0])
        .ok_or_else(|| {
            CmdError::at(
                format!("Could not find dump_modify ID: {}", args[0]),
                &args[0],
            )
        })?;
    let mut d = sim.dumps.remove(k);
    let r = modify(sim, &mut d, &args[1..]);
    sim.dumps.insert(k, d);
    r
}
