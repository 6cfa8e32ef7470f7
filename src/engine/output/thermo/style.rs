//! The `thermo N|v_name` and `thermo_style one|multi|yaml|custom ...` commands: the output
//! period and the keyword list (custom keywords wildcard-expanded, `c_ID[*]` → `c_ID[1]` …, and
//! checked against existing computes, fixes and variables, as LAMMPS does at thermo_style time).

use super::keywords::header_of;
use super::{words, LostPolicy, Thermo, MULTI, ONE, YAML};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::Sim;
use crate::input::boundary::CommandCtx;

pub(super) fn cmd_thermo(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(CmdError::new("Illegal thermo command: expected 1 argument"));
    }
    if let Some(v) = args[0].strip_prefix("v_") {
        if sim.var_style(v).is_none() {
            return Err(CmdError::at(
                format!("Variable name {v} for thermo every does not exist"),
                &args[0],
            ));
        }
        sim.thermo.every_var = Some(v.to_string());
        sim.thermo.every = 0;
        return Ok(());
    }
    let n = crate::engine::parse_int(&args[0])?;
    if n < 0 {
        return Err(CmdError::at(
            format!("Illegal thermo output frequency {n}"),
            &args[0],
        ));
    }
    sim.thermo.every = n as u64;
    sim.thermo.every_var = None;
    Ok(())
}

pub(super) fn cmd_thermo_style(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    let Some(style) = args.first() else {
        return Err(CmdError::new(
            "Illegal thermo_style command: missing argument(s)",
        ));
    };
    // LAMMPS Output::create_thermo (fuzz campaign seed 2 case 6156: a jump loop whose
    // thermo_style came before the box ran forever in dmp; lmp stops at the thermo_style)
    sim.require_box("Thermo_style")?;
    let kws = match style.as_str() {
        "one" => words(ONE),
        "multi" => words(MULTI),
        "yaml" => words(YAML),
        "custom" => {
            if args.len() < 2 {
                return Err(CmdError::new("Illegal thermo style custom command"));
            }
            // Thermo's constructor expands wildcards (utils::expand_args, mode 0): c_ID[*] and
            // f_ID[*] over a global vector, v_name[i*j] over a vector-style variable, one
            // column per index, named so in the header
            crate::engine::styles::expand::expand_args(sim, &args[1..], false)?
        }
        _ => {
            return Err(CmdError::at(
                format!("Illegal thermo style command: unknown style {style}"),
                style,
            )
            .hint("one, multi, yaml or custom"))
        }
    };
    if style != "custom" && args.len() > 1 {
        return Err(CmdError::new(format!(
            "Illegal thermo_style {style} command: no keywords expected"
        )));
    }
    for kw in &kws {
        check_keyword(sim, kw)?;
    }
    if sim.thermo.modified {
        sim.print(
            "WARNING: New thermo_style command, previous thermo_modify settings will be lost\n",
        );
    }
    let mut t = Thermo::with_style(style, kws);
    t.every = sim.thermo.every;
    t.every_var = sim.thermo.every_var.clone();
    t.norm = sim.thermo.norm;
    t.energy_step = sim.thermo.energy_step;
    sim.thermo = t;
    sim.lost_check = LostPolicy::Error;
    Ok(())
}

/// Validate a custom keyword at thermo_style time (computes must exist, as in LAMMPS).
fn check_keyword(sim: &Sim, kw: &str) -> CmdResult {
    if header_of(kw).is_some() {
        return Ok(());
    }
    if let Some((kind, id, _, j)) = compute::parse_ref2(kw) {
        if kind == 'c' {
            let Some(k) = sim.find_compute(&id) else {
                return Err(CmdError::at(
                    format!("Could not find thermo custom compute ID: {id}"),
                    kw,
                ));
            };
            let cols = sim.computes[k].as_ref().map_or(0, |c| c.array_cols());
            return if cols == 0 {
                Err(CmdError::at(
                    format!("Thermo compute {id} does not compute array"),
                    kw,
                ))
            } else if j == 0 || j > cols {
                Err(CmdError::at(
                    format!("Thermo custom compute {id} array is accessed out-of-range"),
                    kw,
                ))
            } else {
                Ok(())
            };
        }
        let Some(k) = sim.find_fix(&id) else {
            return Err(CmdError::at(
                format!("Could not find thermo custom fix ID: {id}"),
                kw,
            ));
        };
        let cols = sim.fixes[k].as_ref().map_or(0, |f| f.array_cols());
        if cols == 0 {
            return Err(CmdError::at(
                format!("Thermo fix {id} does not compute array"),
                kw,
            ));
        }
        if j == 0 || j > cols {
            return Err(CmdError::at(
                format!("Thermo custom fix {id} array is accessed out-of-range"),
                kw,
            ));
        }
        return Ok(());
    }
    match compute::parse_ref(kw) {
        Some(('c', id, idx)) => {
            let Some(k) = sim.find_compute(&id) else {
                return Err(CmdError::at(
                    format!("Could not find thermo custom compute ID: {id}"),
                    kw,
                ));
            };
            let c = sim.computes[k].as_ref().expect("compute slot");
            match idx {
                None if !c.has_scalar() => Err(CmdError::at(
                    format!("Thermo compute {id} does not compute scalar"),
                    kw,
                )),
                Some(_) if c.vector_len() == 0 => Err(CmdError::at(
                    format!("Thermo compute {id} does not compute vector"),
                    kw,
                )),
                Some(i) if i == 0 || (i > c.vector_len() && !c.vector_variable()) => {
                    Err(CmdError::at(
                        format!("Thermo compute vector {id} is accessed out-of-range"),
                        kw,
                    ))
                }
                _ => Ok(()),
            }
        }
        Some(('f', id, _)) => {
            if sim.find_fix(&id).is_none() {
                return Err(CmdError::at(
                    format!("Could not find thermo custom fix ID: {id}"),
                    kw,
                ));
            }
            Ok(())
        }
        Some(('v', id, _)) => {
            if sim.var_style(&id).is_none() {
                return Err(CmdError::at(
                    format!("Could not find thermo custom variable name: {id}"),
                    kw,
                ));
            }
            Ok(())
        }
        _ => {
            let all = [
                "step", "elapsed", "elaplong", "dt", "time", "cpu", "tpcpu", "spcpu", "atoms",
                "temp", "press", "pe", "ke", "etotal", "enthalpy", "evdwl", "ecoul", "epair",
                "ebond", "emol", "vol", "density", "lx", "ly", "lz", "pxx", "pyy", "pzz", "bonds",
                "nbuild", "ndanger",
            ];
            let e = CmdError::at(
                format!("Unknown keyword '{kw}' in thermo_style custom command"),
                kw,
            );
            Err(match crate::api::suggest(kw, all) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            })
        }
    }
}
