//! Thermo output: `thermo N`, `thermo_style one|multi|yaml|custom ...`, `thermo_modify ...`.
//! This file owns the thermo state (`Thermo`) and the run hooks (`setup`, `step`); the
//! commands live in `style.rs` (thermo, thermo_style) and `modify.rs` (thermo_modify), the
//! keyword values in `keywords.rs` and the line layout in `format.rs`.
//!
//! Printed at run setup (current step), on multiples of N and on the last step of a run
//! (LAMMPS 22 Jul 2025 layout: one-line ints `%10d`, floats `% -14.8g`, centred headers).
//! Extensive values (pe, ke, etotal, and compute and fix values by their own flags: the
//! scalar's, each vector element's, the array's) are divided by the atom count with
//! `norm yes` (the lj default); variables never are.

mod format;
mod keywords;
mod modify;
mod style;

pub use keywords::keyword_value;

use crate::api::words;
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::{CmdEntry, Sim};
pub use format::{header_text, line_text};
use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LostPolicy {
    Error,
    Warn,
    Ignore,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    One,
    Multi,
    Yaml,
}

const ONE: &str = "step temp epair emol etotal press";
const MULTI: &str = "etotal ke temp pe ebond eangle edihed eimp evdwl ecoul elong press";
const YAML: &str = "step temp ke pe ebond eangle edihed eimp evdwl ecoul elong press";

#[derive(Debug, Clone)]
pub struct Thermo {
    pub every: u64,
    /// `thermo v_name`: the period is an equal-style variable, evaluated for the next step.
    pub every_var: Option<String>,
    /// Effective normalisation (set at run setup from `norm_user` or the unit style).
    pub norm: bool,
    pub norm_user: Option<bool>,
    /// "one", "multi", "yaml" or "custom".
    pub style: String,
    pub keywords: Vec<String>,
    pub line: LineStyle,
    pub modified: bool,
    pub flush: bool,
    pub format_line: Option<String>,
    pub format_int: Option<String>,
    pub format_float: Option<String>,
    pub format_col: Vec<Option<String>>,
    pub colname: Vec<Option<String>>,
    pub temp_id: String,
    pub press_id: String,
    pub lost_before: bool,
    /// Wall clock at run setup (cpu keyword) and the previous (time, cpu, step) for tpcpu/spcpu.
    pub t_setup: Option<Instant>,
    pub last_tp: Option<(f64, f64, u64)>,
    /// Next step with a variable period.
    pub next_var_step: Option<u64>,
    /// An init (lmp->init(): run, write_data, ...) has set up this thermo style's computes
    /// (LAMMPS Thermo::init; a new thermo_style starts without them).
    pub inited: bool,
    /// The last step whose energy was tallied (LAMMPS `update->eflag_global`): the step of the
    /// last thermo line. Kept across thermo_style.
    pub energy_step: Option<u64>,
}

impl Default for Thermo {
    fn default() -> Self {
        Thermo::with_style("one", words(ONE))
    }
}

impl Thermo {
    fn with_style(style: &str, keywords: Vec<String>) -> Thermo {
        let line = match style {
            "multi" => LineStyle::Multi,
            "yaml" => LineStyle::Yaml,
            _ => LineStyle::One,
        };
        let n = keywords.len();
        Thermo {
            every: 0,
            every_var: None,
            norm: true,
            norm_user: None,
            style: style.to_string(),
            keywords,
            line,
            modified: false,
            flush: false,
            format_line: None,
            format_int: None,
            format_float: None,
            format_col: vec![None; n],
            colname: vec![None; n],
            temp_id: "thermo_temp".into(),
            press_id: "thermo_press".into(),
            lost_before: false,
            t_setup: None,
            last_tp: None,
            next_var_step: None,
            inited: false,
            energy_step: None,
        }
    }
}

/// LAMMPS Thermo::lost_check, before every thermo line: atoms lost since the last check
/// (exchange drops atoms outside the box) are an error by default (`thermo_modify lost
/// error`), warned about once (`warn`), or silently accepted (`ignore`); the atom count then
/// becomes the current one.
fn lost_check(sim: &mut Sim) -> CmdResult {
    let now = sim.atoms.nlocal;
    if now == sim.natoms {
        return Ok(());
    }
    match sim.lost_check {
        LostPolicy::Ignore => {}
        LostPolicy::Warn if sim.thermo.lost_before => {}
        LostPolicy::Warn => {
            sim.print(&format!(
                "WARNING: Lost atoms: original {} current {}\n",
                sim.natoms, now
            ));
            sim.thermo.lost_before = true;
        }
        LostPolicy::Error => {
            return Err(CmdError::new(format!(
                "Lost atoms: original {} current {}",
                sim.natoms, now
            )));
        }
    }
    sim.natoms = now;
    Ok(())
}

/// Run setup: print the header and the first line.
pub fn setup(sim: &mut Sim) -> CmdResult {
    sim.thermo.norm = sim.thermo.norm_user.unwrap_or(sim.units.norm);
    compute::ensure_thermo_computes(sim);
    for id in [sim.thermo.temp_id.clone(), sim.thermo.press_id.clone()] {
        if sim.find_compute(&id).is_none() {
            return Err(CmdError::new(format!(
                "Could not find thermo compute with ID {id}"
            )));
        }
    }
    check_fix_freq(sim)?;
    sim.thermo.t_setup = Some(Instant::now());
    sim.thermo.last_tp = Some((sim.time(), 0.0, sim.ntimestep));
    sim.thermo.next_var_step = None;
    let h = header_text(sim);
    sim.print(&h);
    lost_check(sim)?;
    sim.thermo.energy_step = Some(sim.ntimestep);
    let l = line_text(sim, true)?;
    sim.print(&l);
    if sim.ntimestep >= sim.laststep && sim.thermo.line == LineStyle::Yaml {
        sim.print("...\n");
    }
    update_next_var(sim)?;
    Ok(())
}

/// LAMMPS Thermo::init: a fix in a thermo field must produce its value on thermo steps
/// (thermo every N a multiple of the fix's output period).
fn check_fix_freq(sim: &Sim) -> CmdResult {
    let every = sim.thermo.every;
    if sim.thermo.every_var.is_some() || every == 0 {
        return Ok(());
    }
    for kw in &sim.thermo.keywords {
        let id = match (compute::parse_ref2(kw), compute::parse_ref(kw)) {
            (Some(('f', id, _, _)), _) | (None, Some(('f', id, _))) => id,
            _ => continue,
        };
        let freq = sim
            .find_fix(&id)
            .and_then(|k| sim.fixes[k].as_ref())
            .map_or(1, |f| f.global_freq());
        if freq > 0 && every % freq != 0 {
            return Err(CmdError::new(format!(
                "Thermo and fix {id} not computed at compatible times"
            )));
        }
    }
    Ok(())
}

fn update_next_var(sim: &mut Sim) -> CmdResult {
    if let Some(v) = sim.thermo.every_var.clone() {
        let nv = sim.eval_equal(&v)?;
        if nv.is_nan() || (nv as i64) <= sim.ntimestep as i64 {
            return Err(CmdError::new(
                "Thermo every variable returned a bad timestep",
            ));
        }
        sim.thermo.next_var_step = Some(nv as u64);
    }
    Ok(())
}

/// After step `sim.ntimestep`: print a line if due (every N, and the last step of the run).
pub fn step(sim: &mut Sim) -> CmdResult {
    let s = sim.ntimestep;
    let due = if sim.thermo.every_var.is_some() {
        sim.thermo.next_var_step.is_some_and(|n| n == s)
    } else {
        sim.thermo.every > 0 && s.is_multiple_of(sim.thermo.every)
    };
    let last = s == sim.laststep;
    if !(due || last) {
        return Ok(());
    }
    lost_check(sim)?;
    sim.thermo.energy_step = Some(sim.ntimestep);
    let l = line_text(sim, false)?;
    sim.print(&l);
    if last && sim.thermo.line == LineStyle::Yaml {
        sim.print("...\n");
    }
    if due && sim.thermo.every_var.is_some() {
        update_next_var(sim)?;
    }
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "thermo",
        run: style::cmd_thermo,
        doc: "thermo N: print thermo output every N steps (0: first and last)",
    },
    CmdEntry {
        name: "thermo_style",
        run: style::cmd_thermo_style,
        doc: "thermo_style one|multi|yaml|custom keywords...",
    },
    CmdEntry {
        name: "thermo_modify",
        run: modify::cmd_thermo_modify,
        doc: "thermo_modify norm|format|flush|lost|line|colname|temp|press",
    },
];
