//! Dumps: `dump ID group atom|custom N file kw...`, `dump_modify`, `undump`, `write_dump`.
//!
//! Text snapshots in LAMMPS's layout (ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS),
//! `*` in the file name → one file per snapshot (`dump_modify pad`), `.gz` → gzip. Every
//! snapshot is written completely and flushed, so files stay valid if a run stops later.

use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::{self, atom_prop, atom_prop_is_int, parse_ref};
use crate::engine::{parse_bool, parse_f64, parse_i64, CmdEntry, Sim};
use crate::format::{self, Spec};
use crate::input::boundary::CommandCtx;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DumpStyle {
    Atom,
    Custom,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sort {
    Off,
    Id,
    /// Column index (0-based), descending if true.
    Col(usize, bool),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    Xor,
}

#[derive(Debug, Clone)]
struct Thresh {
    key: String,
    op: Op,
    value: f64,
}

pub struct Dump {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: DumpStyle,
    pub every: u64,
    pub file: String,
    pub multifile: bool,
    pub gz: bool,
    /// Custom keywords (for atom style: derived from scale/image at write time).
    pub keywords: Vec<String>,
    pub sort: Sort,
    pub first: bool,
    pub append: bool,
    pub pad: usize,
    thresh: Vec<Thresh>,
    pub colname: Vec<Option<String>>,
    pub element: Vec<String>,
    pub scale: bool,
    pub image: bool,
    pub units: bool,
    pub time: bool,
    pub format_line: Option<String>,
    pub format_int: Option<String>,
    pub format_float: Option<String>,
    pub format_col: Vec<Option<String>>,
    writer: Option<Box<dyn Write + Send>>,
    pub last_written: Option<u64>,
    units_written: bool,
    pub snapshots: u64,
}

impl Dump {
    pub fn flush(&mut self) {
        if let Some(w) = self.writer.as_mut() {
            let _ = w.flush();
        }
    }
    /// `reset_timestep`: the next-write step must be recomputed.
    pub fn reset_timestep(&mut self) {
        self.last_written = None;
    }

    /// Column keywords as written (atom style derives them from scale/image).
    fn columns(&self) -> Vec<String> {
        match self.style {
            DumpStyle::Custom => self.keywords.clone(),
            DumpStyle::Atom => {
                let mut v: Vec<String> = if self.scale {
                    ["id", "type", "xs", "ys", "zs"]
                } else {
                    ["id", "type", "x", "y", "z"]
                }
                .iter()
                .map(|s| s.to_string())
                .collect();
                if self.image {
                    v.extend(["ix", "iy", "iz"].iter().map(|s| s.to_string()));
                }
                v
            }
        }
    }

    fn file_name(&self, step: u64) -> String {
        if !self.multifile {
            return self.file.clone();
        }
        let s = if self.pad > 0 {
            format!("{:0width$}", step, width = self.pad)
        } else {
            step.to_string()
        };
        self.file.replacen('*', &s, 1)
    }

    fn open(&mut self, step: u64) -> CmdResult {
        let name = self.file_name(step);
        // gzip: each snapshot is its own complete gzip member appended to the file
        let append = (self.append || (self.gz && self.snapshots > 0)) && !self.multifile;
        let f = if append {
            OpenOptions::new().create(true).append(true).open(&name)
        } else {
            File::create(&name)
        }
        .map_err(|e| CmdError::new(format!("Cannot open dump file {name}: {e}")))?;
        self.writer = Some(if self.gz {
            Box::new(flate2::write::GzEncoder::new(
                BufWriter::new(f),
                flate2::Compression::default(),
            ))
        } else {
            Box::new(BufWriter::new(f))
        });
        if self.multifile {
            self.units_written = false;
        }
        Ok(())
    }

    /// Close the current file (multifile snapshots; gzip trailer).
    fn close(&mut self) {
        if let Some(mut w) = self.writer.take() {
            let _ = w.flush();
        }
    }
}

impl Drop for Dump {
    fn drop(&mut self) {
        self.close();
    }
}

fn is_int_col(style: DumpStyle, kw: &str) -> bool {
    let _ = style;
    atom_prop_is_int(kw) || kw == "proc" || kw == "procp1"
}

/// Whether a custom keyword is valid (per-atom property, element, or a reference).
fn check_keyword(sim: &Sim, kw: &str) -> CmdResult {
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
    match t.op {
        Op::Lt => v < t.value,
        Op::Le => v <= t.value,
        Op::Gt => v > t.value,
        Op::Ge => v >= t.value,
        Op::Eq => v == t.value,
        Op::Ne => v != t.value,
        Op::Xor => (v == 0.0) != (t.value == 0.0),
    }
}

/// The text of one snapshot of dump `d` at the current step.
fn snapshot(sim: &mut Sim, d: &mut Dump) -> CmdResult<String> {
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

/// Write one snapshot of dump k now.
fn write_one(sim: &mut Sim, k: usize) -> CmdResult {
    let mut d = sim.dumps.remove(k);
    let r = (|| -> CmdResult {
        let text = snapshot(sim, &mut d)?;
        if d.multifile || d.gz || d.writer.is_none() {
            d.close();
            d.open(sim.ntimestep)?;
            if d.multifile {
                d.units_written = false;
            }
        }
        let w = d.writer.as_mut().expect("dump writer");
        let io =
            |e: std::io::Error| CmdError::new(format!("Error writing dump file {}: {e}", d.file));
        w.write_all(text.as_bytes()).map_err(io)?;
        w.flush().map_err(io)?;
        Ok(())
    })();
    if r.is_ok() {
        if d.multifile || d.gz {
            d.close();
        }
        d.last_written = Some(sim.ntimestep);
        d.snapshots += 1;
    }
    sim.dumps.insert(k, d);
    r
}

/// Run setup: write dumps due at the current step.
pub fn setup(sim: &mut Sim) -> CmdResult {
    for k in 0..sim.dumps.len() {
        let d = &sim.dumps[k];
        let s = sim.ntimestep;
        let due =
            (d.every > 0 && s.is_multiple_of(d.every)) || (d.first && d.last_written.is_none());
        if due && d.last_written != Some(s) {
            write_one(sim, k)?;
        }
    }
    Ok(())
}

/// After a step: write dumps due at this step.
pub fn step(sim: &mut Sim) -> CmdResult {
    let s = sim.ntimestep;
    for k in 0..sim.dumps.len() {
        let d = &sim.dumps[k];
        if d.every > 0 && s.is_multiple_of(d.every) && d.last_written != Some(s) {
            write_one(sim, k)?;
        }
    }
    Ok(())
}

fn new_dump(sim: &mut Sim, args: &[String], cmd: &str, with_every: bool) -> CmdResult<Dump> {
    let min = if with_every { 5 } else { 3 };
    if args.len() < min {
        return Err(CmdError::new(format!(
            "Illegal {cmd} command: missing argument(s)"
        )));
    }
    let (id, group, style) = (&args[0], &args[1], &args[2]);
    let groupbit = sim.find_group(group)?;
    let style = match style.as_str() {
        "atom" => DumpStyle::Atom,
        "custom" => DumpStyle::Custom,
        "atom/gz" | "custom/gz" => {
            return Err(CmdError::at(
                format!("dump style {style} is not supported; use a .gz file name"),
                style,
            ))
        }
        o => {
            let e = CmdError::at(format!("Unrecognized dump style '{o}'"), o);
            return Err(match crate::api::suggest(o, STYLES.iter().map(|s| s.0)) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            });
        }
    };
    let (every, file, rest) = if with_every {
        let n = parse_i64(&args[3])?;
        if n <= 0 {
            return Err(CmdError::at(
                "Illegal dump frequency: must be > 0",
                &args[3],
            ));
        }
        (n as u64, args[4].clone(), &args[5..])
    } else {
        (0, args[3].clone(), &args[4..])
    };
    let keywords: Vec<String> = match style {
        DumpStyle::Atom => {
            if !rest.is_empty() && rest[0] != "modify" {
                return Err(CmdError::new(format!(
                    "Illegal {cmd} atom command: too many arguments"
                )));
            }
            Vec::new()
        }
        DumpStyle::Custom => {
            let kw: Vec<String> = rest
                .iter()
                .take_while(|w| *w != "modify")
                .cloned()
                .collect();
            if kw.is_empty() {
                return Err(CmdError::new(format!(
                    "Illegal {cmd} custom command: no per-atom attributes"
                )));
            }
            for k in &kw {
                if compute::atom_prop_needs_sph(k) && !sim.atoms.style.sph {
                    return Err(CmdError::at(
                        format!("Dumping an atom property that isn't allocated: {k}"),
                        k,
                    ));
                }
                check_keyword(sim, k)?;
            }
            kw
        }
    };
    let n = keywords.len().max(8);
    Ok(Dump {
        id: id.clone(),
        group: group.clone(),
        groupbit,
        style,
        every,
        multifile: file.contains('*'),
        gz: file.ends_with(".gz"),
        file,
        keywords,
        sort: Sort::Off,
        first: false,
        append: false,
        pad: 0,
        thresh: Vec::new(),
        colname: vec![None; n],
        element: Vec::new(),
        scale: true,
        image: false,
        units: false,
        time: false,
        format_line: None,
        format_int: None,
        format_float: None,
        format_col: vec![None; n],
        writer: None,
        last_written: None,
        units_written: false,
        snapshots: 0,
    })
}

fn cmd_dump(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    sim.require_box("Dump")?;
    if let Some(id) = args.first() {
        if sim.dumps.iter().any(|d| &d.id == id) {
            return Err(CmdError::at(format!("Reuse of dump ID {id}"), id));
        }
        if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(CmdError::at(
                format!("Dump ID {id} must only have alphanumeric or underscore characters"),
                id,
            ));
        }
    }
    let d = new_dump(sim, args, "dump", true)?;
    if sim.dumps.iter().any(|o| o.file == d.file) {
        return Err(CmdError::at(
            format!("Dump file {} is already in use by another dump", d.file),
            &args[4],
        ));
    }
    sim.dumps.push(d);
    Ok(())
}

fn cmd_undump(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(CmdError::new("Illegal undump command: expected 1 argument"));
    }
    let k = sim
        .dumps
        .iter()
        .position(|d| d.id == args[0])
        .ok_or_else(|| CmdError::at(format!("Could not find undump ID {}", args[0]), &args[0]))?;
    let mut d = sim.dumps.remove(k);
    d.close();
    Ok(())
}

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

fn modify(sim: &mut Sim, d: &mut Dump, args: &[String]) -> CmdResult {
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
                let op = match args[k + 2].as_str() {
                    "<" => Op::Lt,
                    "<=" => Op::Le,
                    ">" => Op::Gt,
                    ">=" => Op::Ge,
                    "==" => Op::Eq,
                    "!=" => Op::Ne,
                    "|^" => Op::Xor,
                    o => {
                        return Err(CmdError::at(
                            format!("Invalid dump_modify thresh operator {o}"),
                            o,
                        ))
                    }
                };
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

fn cmd_dump_modify(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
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
                format!("Could not find dump_modify ID {}", args[0]),
                &args[0],
            )
        })?;
    let mut d = sim.dumps.remove(k);
    let r = modify(sim, &mut d, &args[1..]);
    sim.dumps.insert(k, d);
    r
}

fn cmd_write_dump(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    sim.require_box("Write_dump")?;
    let mut full = vec!["WRITE_DUMP".to_string()];
    full.extend_from_slice(args);
    let mut d = new_dump(sim, &full, "write_dump", false)?;
    if let Some(p) = args.iter().position(|w| w == "modify") {
        modify(sim, &mut d, &args[p + 1..])?;
    }
    d.multifile = d.file.contains('*');
    sim.dumps.push(d);
    let k = sim.dumps.len() - 1;
    let r = write_one(sim, k);
    let mut d = sim.dumps.remove(k);
    d.close();
    r
}

pub static STYLES: &[(&str, &str)] = &[
    (
        "atom",
        "id type xs ys zs (scaled; dump_modify scale no / image yes)",
    ),
    (
        "custom",
        "any per-atom keywords, c_ID, c_ID[i], f_ID, f_ID[i], v_name",
    ),
];

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry { name: "dump", run: cmd_dump, doc: "dump ID group atom|custom N file [keywords]" },
    CmdEntry { name: "undump", run: cmd_undump, doc: "undump ID" },
    CmdEntry {
        name: "dump_modify",
        run: cmd_dump_modify,
        doc: "dump_modify ID sort|first|every|format|append|pad|thresh|colname|element|scale|image|units|time",
    },
    CmdEntry { name: "write_dump", run: cmd_write_dump, doc: "write_dump group atom|custom file [keywords] [modify ...]" },
];
