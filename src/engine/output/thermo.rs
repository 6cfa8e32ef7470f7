//! Thermo output: `thermo N`, `thermo_style one|multi|yaml|custom ...`, `thermo_modify ...`.
//!
//! Printed at run setup (current step), on multiples of N and on the last step of a run
//! (LAMMPS 22 Jul 2025 layout: one-line ints `%10d`, floats `% -14.8g`, centred headers).
//! Extensive values (pe, ke, etotal, extensive computes and fixes) are divided by the atom
//! count with `norm yes` (the lj default); variables never are.

use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::{parse_bool, CmdEntry, Sim};
use crate::format;
use crate::input::boundary::CommandCtx;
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
}

impl Default for Thermo {
    fn default() -> Self {
        Thermo::with_style("one", words(ONE))
    }
}

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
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
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum VType {
    Int,
    Float,
}

/// Column header and value type of a keyword.
fn header_of(kw: &str) -> Option<(&'static str, VType)> {
    use VType::*;
    Some(match kw {
        "step" => ("Step", Int),
        "elapsed" => ("Elapsed", Int),
        "elaplong" => ("Elaplong", Int),
        "dt" => ("Dt", Float),
        "time" => ("Time", Float),
        "cpu" => ("CPU", Float),
        "tpcpu" => ("T/CPU", Float),
        "spcpu" => ("S/CPU", Float),
        "cpuremain" => ("CPULeft", Float),
        "part" => ("Part", Int),
        "timeremain" => ("TimeoutLeft", Float),
        "atoms" => ("Atoms", Int),
        "temp" => ("Temp", Float),
        "press" => ("Press", Float),
        "pe" => ("PotEng", Float),
        "ke" => ("KinEng", Float),
        "etotal" => ("TotEng", Float),
        "evdwl" => ("E_vdwl", Float),
        "ecoul" => ("E_coul", Float),
        "epair" => ("E_pair", Float),
        "ebond" => ("E_bond", Float),
        "eangle" => ("E_angle", Float),
        "edihed" => ("E_dihed", Float),
        "eimp" => ("E_impro", Float),
        "emol" => ("E_mol", Float),
        "elong" => ("E_long", Float),
        "etail" => ("E_tail", Float),
        "enthalpy" => ("Enthalpy", Float),
        "ecouple" => ("Ecouple", Float),
        "econserve" => ("Econserve", Float),
        "vol" => ("Volume", Float),
        "density" => ("Density", Float),
        "lx" => ("Lx", Float),
        "ly" => ("Ly", Float),
        "lz" => ("Lz", Float),
        "xlo" => ("Xlo", Float),
        "xhi" => ("Xhi", Float),
        "ylo" => ("Ylo", Float),
        "yhi" => ("Yhi", Float),
        "zlo" => ("Zlo", Float),
        "zhi" => ("Zhi", Float),
        "xy" => ("Xy", Float),
        "xz" => ("Xz", Float),
        "yz" => ("Yz", Float),
        "xlat" => ("Xlat", Float),
        "ylat" => ("Ylat", Float),
        "zlat" => ("Zlat", Float),
        "bonds" => ("Bonds", Int),
        "angles" => ("Angles", Int),
        "dihedrals" => ("Diheds", Int),
        "impropers" => ("Impros", Int),
        "pxx" => ("Pxx", Float),
        "pyy" => ("Pyy", Float),
        "pzz" => ("Pzz", Float),
        "pxy" => ("Pxy", Float),
        "pxz" => ("Pxz", Float),
        "pyz" => ("Pyz", Float),
        "fmax" => ("Fmax", Float),
        "fnorm" => ("Fnorm", Float),
        "nbuild" => ("Nbuild", Int),
        "ndanger" => ("Ndanger", Int),
        "cella" => ("Cella", Float),
        "cellb" => ("Cellb", Float),
        "cellc" => ("Cellc", Float),
        "cellalpha" => ("CellAlpha", Float),
        "cellbeta" => ("CellBeta", Float),
        "cellgamma" => ("CellGamma", Float),
        _ => return None,
    })
}

fn natoms(sim: &Sim) -> usize {
    sim.atoms.nlocal
}

/// Temperature and dof of the thermo temperature compute.
fn thermo_temp(sim: &mut Sim) -> CmdResult<(f64, f64)> {
    compute::ensure_thermo_computes(sim);
    let id = sim.thermo.temp_id.clone();
    compute::temp::temp_and_dof(sim, &id)
}

fn press_compute(sim: &mut Sim, index: Option<usize>) -> CmdResult<f64> {
    compute::ensure_thermo_computes(sim);
    let id = sim.thermo.press_id.clone();
    let k = sim
        .find_compute(&id)
        .ok_or_else(|| CmdError::new(format!("Could not find thermo pressure compute {id}")))?;
    sim.with_compute(k, |c, s| match index {
        None => c.scalar(s),
        Some(i) => c.vector(s, i),
    })
    .unwrap_or_else(|| Err(CmdError::new("pressure compute refers to itself")))
}

fn norm_on(sim: &Sim) -> bool {
    sim.thermo.norm_user.unwrap_or(sim.units.norm) && natoms(sim) > 0
}

fn fix_energy(sim: &mut Sim) -> f64 {
    compute::pe::fix_energy(sim)
}

fn volume(sim: &Sim) -> f64 {
    let p = sim.domain.prd();
    if sim.domain.dimension == 2 {
        p[0] * p[1]
    } else {
        p[0] * p[1] * p[2]
    }
}

fn nbonds(sim: &Sim) -> usize {
    let a = &sim.atoms;
    a.bonds.iter().take(a.nlocal).map(|b| b.len()).sum()
}

fn cpu_now(sim: &Sim) -> f64 {
    sim.thermo
        .t_setup
        .map_or(0.0, |t| t.elapsed().as_secs_f64())
}

/// Value of a built-in keyword (normalised as thermo prints it); None if not a keyword.
fn builtin(sim: &mut Sim, kw: &str, first: bool) -> Option<CmdResult<f64>> {
    let norm = norm_on(sim);
    let n = natoms(sim).max(1) as f64;
    let nz = |v: f64| if norm { v / n } else { v };
    let b = &sim.domain;
    let ke_of = |sim: &mut Sim| -> CmdResult<f64> {
        let (t, dof) = thermo_temp(sim)?;
        Ok(t * 0.5 * dof * sim.units.boltz)
    };
    let pe_raw = |sim: &mut Sim| sim.eng_vdwl + sim.eng_bond + fix_energy(sim);
    let v = match kw {
        "step" => sim.ntimestep as f64,
        "elapsed" => sim.ntimestep.saturating_sub(sim.firststep) as f64,
        "elaplong" => sim.ntimestep.saturating_sub(sim.beginstep) as f64,
        "dt" => sim.dt,
        "time" => sim.time(),
        "cpu" => {
            if first {
                0.0
            } else {
                cpu_now(sim)
            }
        }
        "tpcpu" | "spcpu" => {
            let cpu = cpu_now(sim);
            let (t, s) = (sim.time(), sim.ntimestep);
            let r = match sim.thermo.last_tp {
                Some((t0, c0, s0)) if cpu > c0 => {
                    if kw == "tpcpu" {
                        (t - t0) / (cpu - c0)
                    } else {
                        (s - s0) as f64 / (cpu - c0)
                    }
                }
                _ => 0.0,
            };
            if !first {
                sim.thermo.last_tp = Some((t, cpu, s));
            }
            r
        }
        "cpuremain" | "timeremain" => 0.0,
        "part" => 0.0,
        "atoms" => natoms(sim) as f64,
        "temp" => return Some(thermo_temp(sim).map(|x| x.0)),
        "press" => return Some(press_compute(sim, None)),
        "pe" => nz(pe_raw(sim)),
        "ke" => return Some(ke_of(sim).map(nz)),
        "etotal" => {
            let pe = pe_raw(sim);
            return Some(ke_of(sim).map(|k| nz(pe) + nz(k)));
        }
        "enthalpy" => {
            let pe = pe_raw(sim);
            let e = match ke_of(sim) {
                Ok(k) => nz(pe) + nz(k),
                Err(e) => return Some(Err(e)),
            };
            let vol = nz(volume(sim));
            return Some(press_compute(sim, None).map(|p| e + p * vol / sim.units.nktv2p));
        }
        "ecouple" => 0.0,
        "econserve" => {
            let pe = pe_raw(sim);
            return Some(ke_of(sim).map(|k| nz(pe) + nz(k)));
        }
        "evdwl" | "epair" => nz(sim.eng_vdwl),
        "ecoul" | "elong" | "etail" | "eangle" | "edihed" | "eimp" => 0.0,
        "ebond" | "emol" => nz(sim.eng_bond),
        "vol" => volume(sim),
        "density" => {
            let m: f64 = (0..sim.atoms.nlocal).map(|i| compute::mass(sim, i)).sum();
            m / volume(sim)
        }
        "lx" => b.boxhi[0] - b.boxlo[0],
        "ly" => b.boxhi[1] - b.boxlo[1],
        "lz" => b.boxhi[2] - b.boxlo[2],
        "xlo" => b.boxlo[0],
        "xhi" => b.boxhi[0],
        "ylo" => b.boxlo[1],
        "yhi" => b.boxhi[1],
        "zlo" => b.boxlo[2],
        "zhi" => b.boxhi[2],
        "xy" | "xz" | "yz" => 0.0,
        "xlat" => b.xlattice,
        "ylat" => b.ylattice,
        "zlat" => b.zlattice,
        "cella" => b.boxhi[0] - b.boxlo[0],
        "cellb" => b.boxhi[1] - b.boxlo[1],
        "cellc" => b.boxhi[2] - b.boxlo[2],
        "cellalpha" | "cellbeta" | "cellgamma" => 90.0,
        "bonds" => nbonds(sim) as f64,
        "angles" | "dihedrals" | "impropers" => 0.0,
        "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
            let i = ["pxx", "pyy", "pzz", "pxy", "pxz", "pyz"]
                .iter()
                .position(|k| *k == kw)
                .unwrap_or(0)
                + 1;
            return Some(press_compute(sim, Some(i)));
        }
        "fmax" => {
            let a = &sim.atoms;
            (0..a.nlocal)
                .flat_map(|i| a.f[i])
                .fold(0.0f64, |m, f| m.max(f.abs()))
        }
        "fnorm" => {
            let a = &sim.atoms;
            (0..a.nlocal)
                .flat_map(|i| a.f[i])
                .map(|f| f * f)
                .sum::<f64>()
                .sqrt()
        }
        "nbuild" => sim.neighbor.nbuild_run as f64,
        "ndanger" => sim.neighbor.ndanger_run as f64,
        _ => return None,
    };
    Some(Ok(v))
}

/// Value of a thermo keyword for formulas; None if `name` is not a keyword.
pub fn keyword_value(sim: &mut Sim, name: &str) -> Option<CmdResult<f64>> {
    header_of(name)?;
    if !sim.domain.box_exist {
        return Some(Err(CmdError::new(
            "Variable evaluation before simulation box is defined",
        )));
    }
    let uses = |set: &[&str]| {
        sim.thermo
            .keywords
            .iter()
            .any(|k| set.contains(&k.as_str()))
    };
    const T: &[&str] = &["temp", "ke", "etotal", "enthalpy", "econserve"];
    const P: &[&str] = &[
        "press", "enthalpy", "pxx", "pyy", "pzz", "pxy", "pxz", "pyz",
    ];
    const E: &[&str] = &[
        "pe",
        "etotal",
        "evdwl",
        "ecoul",
        "epair",
        "ebond",
        "eangle",
        "edihed",
        "eimp",
        "emol",
        "elong",
        "etail",
        "enthalpy",
        "ecouple",
        "econserve",
    ];
    let need = |what: &str| {
        Some(Err(CmdError::at(
            format!("Thermo keyword {name} in variable requires thermo to use/init {what}"),
            name,
        )))
    };
    if T.contains(&name) && !uses(T) {
        return need("temperature");
    }
    if P.contains(&name) && !uses(P) {
        return need("press");
    }
    if E.contains(&name) && !uses(E) {
        return need("pe");
    }
    builtin(sim, name, false)
}

/// A thermo field value: keyword, c_ID, c_ID[i], f_ID, f_ID[i], v_name.
fn field_value(sim: &mut Sim, kw: &str, first: bool) -> CmdResult<f64> {
    if let Some(r) = builtin(sim, kw, first) {
        return r;
    }
    let norm = norm_on(sim);
    let n = natoms(sim).max(1) as f64;
    let Some((kind, id, idx)) = compute::parse_ref(kw) else {
        return Err(CmdError::at(
            format!("Unknown keyword '{kw}' in thermo_style custom command"),
            kw,
        ));
    };
    match kind {
        'c' => {
            let k = sim.find_compute(&id).ok_or_else(|| {
                CmdError::at(format!("Could not find thermo compute with ID {id}"), kw)
            })?;
            let (v, ext) = sim
                .with_compute(k, |c, s| {
                    let v = match idx {
                        None => c.scalar(s),
                        Some(i) => c.vector(s, i),
                    };
                    (v, c.extensive())
                })
                .ok_or_else(|| CmdError::new(format!("compute {id} refers to itself")))?;
            let v = v?;
            Ok(if norm && ext { v / n } else { v })
        }
        'f' => {
            let k = sim
                .find_fix(&id)
                .ok_or_else(|| CmdError::at(format!("Could not find thermo fix ID {id}"), kw))?;
            let (v, ext) = sim
                .with_fix(k, |f, s| {
                    let v = match idx {
                        None => f.scalar(s),
                        Some(i) => f.vector(s, i),
                    };
                    (v, f.extensive())
                })
                .ok_or_else(|| CmdError::new(format!("fix {id} refers to itself")))?;
            let v = v.ok_or_else(|| {
                CmdError::at(format!("Thermo fix {id} does not compute that value"), kw)
            })?;
            Ok(if norm && ext { v / n } else { v })
        }
        'v' => {
            if idx.is_some() {
                return Err(CmdError::at(
                    format!("Thermo custom vector variable {kw} is not supported by dmp"),
                    kw,
                ));
            }
            sim.eval_equal(&id)
        }
        _ => Err(CmdError::at(
            format!("Unknown keyword '{kw}' in thermo_style custom command"),
            kw,
        )),
    }
}

/// Fields with their types: keywords plus Volume for non-custom styles with a changing box.
fn fields(sim: &Sim) -> Vec<(String, String, VType)> {
    let th = &sim.thermo;
    let mut v: Vec<(String, String, VType)> = th
        .keywords
        .iter()
        .enumerate()
        .map(|(i, kw)| {
            let (h, t) =
                header_of(kw).map_or((kw.clone(), VType::Float), |(h, t)| (h.to_string(), t));
            let h = th.colname.get(i).cloned().flatten().unwrap_or(h);
            (kw.clone(), h, t)
        })
        .collect();
    if th.style != "custom" && sim.domain.nonperiodic_shrink() {
        v.push(("vol".into(), "Volume".into(), VType::Float));
    }
    v
}

/// The per-field formats (LAMMPS Thermo::init).
fn formats(sim: &Sim, f: &[(String, String, VType)]) -> Vec<String> {
    let th = &sim.thermo;
    let line_tokens: Vec<String> = th.format_line.as_deref().map(words).unwrap_or_default();
    let nf = f.len();
    let mut out = Vec::with_capacity(nf);
    for (i, (_, head, t)) in f.iter().enumerate() {
        let mut s = String::new();
        if th.line == LineStyle::Multi && i % 3 == 0 {
            s.push('\n');
        }
        if th.line == LineStyle::Yaml && i == 0 {
            s.push_str("  - [");
        }
        let user_line = line_tokens.get(i).cloned();
        let this = if let Some(c) = th.format_col.get(i).cloned().flatten() {
            c
        } else if *t == VType::Float {
            th.format_float.clone().or(user_line).unwrap_or_else(|| {
                match th.line {
                    LineStyle::One => "% -14.8g",
                    LineStyle::Multi => "%14.4f",
                    LineStyle::Yaml => "%.15g",
                }
                .to_string()
            })
        } else {
            th.format_int.clone().or(user_line).unwrap_or_else(|| {
                match th.line {
                    LineStyle::One => "%10d ",
                    LineStyle::Multi => "%14d",
                    LineStyle::Yaml => "%d",
                }
                .to_string()
            })
        };
        match th.line {
            LineStyle::One => s += &format!("{this} "),
            LineStyle::Yaml => s += &format!("{this}, "),
            LineStyle::Multi => s += &format!("{head:<8} = {this} "),
        }
        out.push(s);
    }
    if let Some(last) = out.last_mut() {
        match th.line {
            LineStyle::One | LineStyle::Multi => {
                last.pop();
            }
            LineStyle::Yaml => last.push(']'),
        }
        last.push('\n');
    }
    out
}

/// Header text (one/yaml; nothing for multi).
pub fn header_text(sim: &Sim) -> String {
    let f = fields(sim);
    match sim.thermo.line {
        LineStyle::Multi => String::new(),
        LineStyle::Yaml => {
            let mut h = String::from("---\nkeywords: [");
            for (_, head, _) in &f {
                h += &format!("'{head}', ");
            }
            h + "]\ndata:\n"
        }
        LineStyle::One => {
            let mut h = String::new();
            for (_, head, t) in &f {
                match t {
                    VType::Float => h += &format!("{head:^14} "),
                    VType::Int => h += &format!("{head:^11} "),
                }
            }
            h.pop();
            h + "\n"
        }
    }
}

/// Format one value with a C format that holds one conversion plus literal text.
fn cfmt(fmt: &str, v: f64) -> CmdResult<String> {
    format::sprintf(fmt, v)
        .map_err(|e| CmdError::new(format!("Invalid thermo format '{fmt}': {e}")))
}

/// The thermo line(s) for the current step.
pub fn line_text(sim: &mut Sim, first: bool) -> CmdResult<String> {
    let f = fields(sim);
    let fm = formats(sim, &f);
    let mut line = String::new();
    if sim.thermo.line == LineStyle::Multi {
        let cpu = if first { 0.0 } else { cpu_now(sim) };
        line += &format!(
            "------------ Step {:>14} ----- CPU = {:>12} (sec) -------------",
            sim.ntimestep,
            format::fmt_g(cpu, 7)
        );
    }
    for (k, (kw, _, t)) in f.iter().enumerate() {
        let v = field_value(sim, kw, first)?;
        let v = if *t == VType::Int { v.trunc() } else { v };
        line += &cfmt(&fm[k], v)?;
    }
    Ok(line)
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
    sim.thermo.t_setup = Some(Instant::now());
    sim.thermo.last_tp = Some((sim.time(), 0.0, sim.ntimestep));
    sim.thermo.next_var_step = None;
    let h = header_text(sim);
    sim.print(&h);
    let l = line_text(sim, true)?;
    sim.print(&l);
    if sim.ntimestep >= sim.laststep && sim.thermo.line == LineStyle::Yaml {
        sim.print("...\n");
    }
    update_next_var(sim)?;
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

fn cmd_thermo(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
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
    let n = crate::engine::parse_i64(&args[0])?;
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

fn cmd_thermo_style(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    let Some(style) = args.first() else {
        return Err(CmdError::new(
            "Illegal thermo_style command: missing argument(s)",
        ));
    };
    let kws = match style.as_str() {
        "one" => words(ONE),
        "multi" => words(MULTI),
        "yaml" => words(YAML),
        "custom" => {
            if args.len() < 2 {
                return Err(CmdError::new("Illegal thermo style custom command"));
            }
            args[1..].to_vec()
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
    sim.thermo = t;
    sim.lost_check = LostPolicy::Error;
    Ok(())
}

/// Validate a custom keyword at thermo_style time (computes must exist, as in LAMMPS).
fn check_keyword(sim: &Sim, kw: &str) -> CmdResult {
    if header_of(kw).is_some() {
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
                Some(i) if i == 0 || i > c.vector_len() => Err(CmdError::at(
                    format!("Thermo compute vector {id} is accessed out-of-range"),
                    kw,
                )),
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

/// Column index for `thermo_modify format N|keyword` and `colname`.
fn column(th: &Thermo, w: &str) -> Option<usize> {
    let n = th.keywords.len() as i64;
    if let Ok(i) = w.parse::<i64>() {
        let i = if i < 0 { n + i + 1 } else { i };
        return (i >= 1 && i <= n).then(|| (i - 1) as usize);
    }
    th.keywords.iter().position(|k| k == w)
}

fn cmd_thermo_modify(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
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

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "thermo",
        run: cmd_thermo,
        doc: "thermo N: print thermo output every N steps (0: first and last)",
    },
    CmdEntry {
        name: "thermo_style",
        run: cmd_thermo_style,
        doc: "thermo_style one|multi|yaml|custom keywords...",
    },
    CmdEntry {
        name: "thermo_modify",
        run: cmd_thermo_modify,
        doc: "thermo_modify norm|format|flush|lost|line|colname|temp|press",
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_one_default() {
        let sim = Sim::new();
        assert_eq!(
            header_text(&sim),
            "   Step          Temp          E_pair         E_mol          TotEng         Press     \n"
        );
    }

    #[test]
    fn column_lookup() {
        let t = Thermo::with_style("custom", words("step temp c_x"));
        assert_eq!(column(&t, "2"), Some(1));
        assert_eq!(column(&t, "-1"), Some(2));
        assert_eq!(column(&t, "c_x"), Some(2));
        assert_eq!(column(&t, "4"), None);
    }
}
