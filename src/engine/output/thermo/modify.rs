//! The `thermo_modify` command: temp/press computes, lost-atom policy, norm, flush, line
//! style, column names and formats of the current thermo style.

use super::{LineStyle, LostPolicy, Thermo};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::{parse_bool, Sim};
use crate::input::boundary::CommandCtx;

/// Column index for `thermo_modify format N|keyword` and `colname`.
fn column(th: &Thermo, w: &str) -> Option<usize> {
    let n = th.keywords.len() as i64;
    if let Ok(i) = w.parse::<i64>() {
        let i = if i < 0 { n + i + 1 } else { i };
        return (i >= 1 && i <= n).then(|| (i - 1) as usize);
    }
    th.keywords.iter().position(|k| k == w)
}

pub(super) fn cmd_thermo_modify(
    sim: &mut Sim,
    args: &[String],
    _ctx: &mut CommandCtx,
) -> CmdResult {
    if args.is_empty() {
        return Err(CmdError::new(
            "Illegal thermo_modify command: missing argument(s)",
        ));
    }
    sim.thermo.modified = true;
    let mut k = 0;
    let need = |k: usize, n: usize, what: &str| -> CmdResult {
        if k + n > args.len() {
            Err(CmdError::new(format!(
                "Illegal thermo_modify {what} command: missing argument(s)"
            )))
        } else {
            Ok(())
        }
    };
    while k < args.len() {
        let key = args[k].as_str();
        match key {
            "temp" => {
                need(k, 2, key)?;
                let id = &args[k + 1];
                if !sim.thermo.keywords.iter().any(|w| {
                    matches!(
                        w.as_str(),
                        "temp" | "ke" | "etotal" | "enthalpy" | "econserve"
                    )
                }) {
                    return Err(CmdError::new("Thermo style does not use temp"));
                }
                let Some(ci) = sim.find_compute(id) else {
                    return Err(CmdError::at(
                        format!("Could not find thermo_modify temperature compute {id}"),
                        id,
                    ));
                };
                let c = sim.computes[ci].as_ref().expect("compute slot");
                if c.style() != "temp" {
                    return Err(CmdError::at(
                        format!("Thermo_modify compute {id} does not compute temperature"),
                        id,
                    ));
                }
                if c.groupbit() != 1 {
                    sim.print("WARNING: Temperature for thermo pressure is not for group all\n");
                }
                sim.thermo.temp_id = id.clone();
                // the pressure compute in use follows the new temperature
                compute::ensure_thermo_computes(sim);
                let pid = sim.thermo.press_id.clone();
                if pid == "thermo_press" {
                    if let Some(pk) = sim.find_compute(&pid) {
                        if let Ok(c) = compute::pressure::create(
                            sim,
                            "thermo_press",
                            "all",
                            std::slice::from_ref(id),
                        ) {
                            sim.computes[pk] = Some(c);
                        }
                    }
                }
                k += 2;
            }
            "press" => {
                need(k, 2, key)?;
                let id = &args[k + 1];
                let Some(ci) = sim.find_compute(id) else {
                    return Err(CmdError::at(
                        format!("Could not find thermo_modify pressure compute {id}"),
                        id,
                    ));
                };
                if sim.computes[ci]
                    .as_ref()
                    .is_some_and(|c| c.style() != "pressure")
                {
                    return Err(CmdError::at(
                        format!("Thermo_modify compute {id} does not compute pressure"),
                        id,
                    ));
                }
                sim.thermo.press_id = id.clone();
                k += 2;
            }
            "lost" => {
                need(k, 2, key)?;
                sim.lost_check = match args[k + 1].as_str() {
                    "ignore" => LostPolicy::Ignore,
                    "warn" => LostPolicy::Warn,
                    "error" => LostPolicy::Error,
                    o => {
                        return Err(CmdError::at(
                            format!("Unknown thermo_modify lost argument: {o}"),
                            o,
                        ))
                    }
                };
                k += 2;
            }
            "lost/bond" | "warn" => {
                need(k, 2, key)?;
                k += 2;
            }
            "norm" => {
                need(k, 2, key)?;
                sim.thermo.norm_user = Some(parse_bool(&args[k + 1])?);
                k += 2;
            }
            "flush" => {
                need(k, 2, key)?;
                sim.thermo.flush = parse_bool(&args[k + 1])?;
                k += 2;
            }
            "line" => {
                need(k, 2, key)?;
                sim.thermo.line = match args[k + 1].as_str() {
                    "one" => LineStyle::One,
                    "multi" => LineStyle::Multi,
                    "yaml" => LineStyle::Yaml,
                    o => {
                        return Err(CmdError::at(
                            format!("Unknown thermo_modify line argument: {o}"),
                            o,
                        ))
                    }
                };
                k += 2;
            }
            "colname" => {
                need(k, 2, key)?;
                if args[k + 1] == "default" {
                    sim.thermo.colname.iter_mut().for_each(|c| *c = None);
                    k += 2;
                    continue;
                }
                need(k, 3, key)?;
                let col = column(&sim.thermo, &args[k + 1]).ok_or_else(|| {
                    CmdError::at(
                        format!("Invalid thermo_modify colname argument: {}", args[k + 1]),
                        &args[k + 1],
                    )
                })?;
                sim.thermo.colname[col] = Some(args[k + 2].clone());
                k += 3;
            }
            "format" => {
                need(k, 2, key)?;
                if args[k + 1] == "none" {
                    let th = &mut sim.thermo;
                    th.format_line = None;
                    th.format_int = None;
                    th.format_float = None;
                    th.format_col.iter_mut().for_each(|c| *c = None);
                    k += 2;
                    continue;
                }
                need(k, 3, key)?;
                let f = args[k + 2].clone();
                match args[k + 1].as_str() {
                    "line" => sim.thermo.format_line = Some(f),
                    "int" => {
                        if !f.contains('d') {
                            return Err(CmdError::at(
                                "Thermo_modify int format does not contain a d conversion character",
                                &args[k + 2],
                            ));
                        }
                        sim.thermo.format_int = Some(f)
                    }
                    "float" => sim.thermo.format_float = Some(f),
                    w => {
                        let col = column(&sim.thermo, w).ok_or_else(|| {
                            CmdError::at(format!("Invalid thermo_modify format argument: {w}"), w)
                        })?;
                        sim.thermo.format_col[col] = Some(f);
                    }
                }
                k += 3;
            }
            o => {
                let e = CmdError::at(format!("Unknown thermo_modify keyword: {o}"), o);
                let names = [
                    "temp",
                    "press",
                    "lost",
                    "lost/bond",
                    "warn",
                    "norm",
                    "flush",
                    "line",
                    "colname",
                    "format",
                ];
                return Err(match crate::api::suggest(o, names) {
                    Some(s) => e.hint(format!("did you mean '{s}'?")),
                    None => e,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::output::thermo::words;

    #[test]
    fn column_lookup() {
        let t = Thermo::with_style("custom", words("step temp c_x"));
        assert_eq!(column(&t, "2"), Some(1));
        assert_eq!(column(&t, "-1"), Some(2));
        assert_eq!(column(&t, "c_x"), Some(2));
        assert_eq!(column(&t, "4"), None);
    }
}
