//! `fix ID group ave/time Nevery Nrepeat Nfreq values... [keywords]` (mode scalar): global
//! values (c_ID, c_ID[i], f_ID, f_ID[i], v_name) sampled every Nevery steps, Nrepeat samples
//! averaged and output every Nfreq steps to f_ID (one value) / f_ID[i] (several) and to an
//! optional file in LAMMPS's format ("# Time-averaged data for fix ID", "# TimeStep ...").
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::atom_input::parse_ref;
use super::common::{arg, base, base_methods, illegal, min_args, sample_hooks, unknown_keyword};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::engine::{parse_i64, Sim};
use std::io::Write;

#[derive(Debug, Clone)]
pub(crate) enum Ref {
    Compute(String, Option<usize>),
    Fix(String, Option<usize>),
    Var(String),
}

/// Parse one value word (`c_`, `f_`, `v_`) and check that what it names exists.
pub(crate) fn parse_value(sim: &Sim, w: &str, st: &str) -> CmdResult<Ref> {
    if let Some(r) = w.strip_prefix("c_") {
        let (id, k) = parse_ref(r)?;
        if sim.find_compute(&id).is_none() {
            return Err(CmdError::at(
                format!("Compute ID {id} for fix {st} does not exist"),
                w,
            ));
        }
        Ok(Ref::Compute(id, k))
    } else if let Some(r) = w.strip_prefix("f_") {
        let (id, k) = parse_ref(r)?;
        if sim.find_fix(&id).is_none() {
            return Err(CmdError::at(
                format!("Fix ID {id} for fix {st} does not exist"),
                w,
            ));
        }
        Ok(Ref::Fix(id, k))
    } else if let Some(r) = w.strip_prefix("v_") {
        if sim.var_style(r).is_none() {
            return Err(CmdError::at(
                format!("Variable name {r} for fix {st} does not exist"),
                w,
            ));
        }
        Ok(Ref::Var(r.to_string()))
    } else {
        Err(CmdError::at(format!("Invalid fix {st} argument: {w}"), w)
            .hint("values are c_ID, c_ID[i], f_ID, f_ID[i] or v_name"))
    }
}

/// Whether a value is extensive, as LAMMPS's FixAveTime constructor sets extscalar/extlist:
/// c_ID the compute's extscalar, c_ID[i] its extvector (or extlist), f_ID and f_ID[i] likewise,
/// v_name not.
pub(crate) fn ref_extensive(sim: &Sim, r: &Ref) -> bool {
    match r {
        Ref::Compute(id, k) => sim
            .find_compute(id)
            .and_then(|c| sim.computes[c].as_ref())
            .is_some_and(|c| match k {
                None => c.extensive(),
                Some(i) => c.vector_extensive(*i),
            }),
        Ref::Fix(id, k) => sim
            .find_fix(id)
            .and_then(|f| sim.fixes[f].as_ref())
            .is_some_and(|f| match k {
                None => f.extensive(),
                Some(i) => f.vector_extensive(*i),
            }),
        Ref::Var(_) => false,
    }
}

/// The `ave` keyword of fix ave/time and ave/chunk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Ave {
    One,
    Running,
    Window,
}

impl Ave {
    pub(crate) fn parse(w: &str) -> Option<Ave> {
        match w {
            "one" => Some(Ave::One),
            "running" => Some(Ave::Running),
            "window" => Some(Ave::Window),
            _ => None,
        }
    }
}

pub struct FixAveTime {
    b: FixBase,
    nevery: u64,
    nrepeat: u64,
    nfreq: u64,
    values: Vec<Ref>,
    /// Each value's extensivity (LAMMPS extscalar / extlist): its compute's or fix's, a
    /// variable's none.
    ext: Vec<bool>,
    off: Vec<bool>,
    ave: Ave,
    nwindow: usize,
    startstep: u64,
    format: String,
    file: Option<std::fs::File>,
    path: String,
    samp: Sampling,
    vector: Vec<f64>,
    total: Vec<f64>,
    window: Vec<Vec<f64>>,
}

/// The sampling state that fix ave/time (both modes) and fix ave/chunk share: LAMMPS's nvalid
/// (the next sample's step), nvalid_last, irepeat, and the average's norm (ave/chunk's
/// normcount) with `ave window`'s slot and whether the window has filled (ave/chunk's
/// window_limit).
#[derive(Debug, Default, Clone)]
pub(crate) struct Sampling {
    pub nvalid: u64,
    pub nvalid_last: Option<u64>,
    pub irepeat: u64,
    pub norm: usize,
    pub iwindow: usize,
    pub window_full: bool,
}

impl Sampling {
    /// `epoch_done` of this state's irepeat and nvalid.
    pub fn epoch_done(&mut self, step: u64, freq: (u64, u64, u64)) -> bool {
        epoch_done(step, freq, &mut self.irepeat, &mut self.nvalid)
    }
    /// `ave window`'s bookkeeping once a sample has gone into slot `iwindow`: the next slot
    /// (cycling through `nwindow`), whether the window has filled, and how many samples it
    /// holds now (the norm).
    pub fn window_advance(&mut self, nwindow: usize) {
        self.iwindow += 1;
        if self.iwindow == nwindow {
            self.iwindow = 0;
            self.window_full = true;
        }
        self.norm = if self.window_full {
            nwindow
        } else {
            self.iwindow
        };
    }
    /// Whether `step` is the next sampling step `nvalid` of a fix ave/time (either mode),
    /// marking it taken; a step before the last one taken or past `nvalid` is LAMMPS's error.
    pub fn sample_due(&mut self, step: u64) -> CmdResult<bool> {
        if self.nvalid_last.is_some_and(|l| step < l) || step > self.nvalid {
            return Err(CmdError::new("Invalid timestep reset for fix ave/time"));
        }
        if step != self.nvalid {
            return Ok(false);
        }
        self.nvalid_last = Some(self.nvalid);
        Ok(true)
    }
}

/// Count the sample taken at `step` (LAMMPS's irepeat / nvalid bookkeeping of fix ave/time,
/// ave/atom, ave/chunk): true when it completes the Nrepeat samples of an epoch (the next
/// epoch's first sample is then scheduled), false when the next sample is Nevery later.
/// `freq` is (Nevery, Nrepeat, Nfreq).
pub(crate) fn epoch_done(
    step: u64,
    freq: (u64, u64, u64),
    irepeat: &mut u64,
    nvalid: &mut u64,
) -> bool {
    let (nevery, nrepeat, nfreq) = freq;
    *irepeat += 1;
    if *irepeat < nrepeat {
        *nvalid += nevery;
        return false;
    }
    *irepeat = 0;
    *nvalid = step + nfreq - (nrepeat - 1) * nevery;
    true
}

/// Next step on which a sample is due (LAMMPS FixAveTime::nextvalid).
pub(crate) fn nextvalid(step: u64, nevery: u64, nrepeat: u64, nfreq: u64, start: u64) -> u64 {
    let mut nvalid = (step / nfreq) * nfreq + nfreq;
    while nvalid < start {
        nvalid += nfreq;
    }
    if nvalid - nfreq == step && nrepeat == 1 {
        nvalid = step;
    } else {
        nvalid -= (nrepeat - 1) * nevery;
    }
    if nvalid < step {
        nvalid += nfreq;
    }
    nvalid
}

/// Parse and check `Nevery Nrepeat Nfreq`.
pub(crate) fn parse_freq(args: &[String], st: &str) -> CmdResult<(u64, u64, u64)> {
    let mut v = [0u64; 3];
    for k in 0..3 {
        let n = parse_i64(&args[k])?;
        if n <= 0 {
            let what = ["nevery", "nrepeat", "nfreq"][k];
            return Err(CmdError::at(
                format!("Illegal fix {st} {what} value: {n}; must be > 0"),
                &args[k],
            ));
        }
        v[k] = n as u64;
    }
    let (ne, nr, nf) = (v[0], v[1], v[2]);
    if nf % ne != 0 {
        return Err(CmdError::at(
            format!("Illegal fix {st} nfreq value: {nf}; must be a multiple of nevery {ne}"),
            &args[2],
        ));
    }
    if nr * ne > nf {
        return Err(CmdError::at(
            format!("Illegal fix {st} nrepeat value: {nr}; nrepeat*nevery must be <= nfreq {nf}"),
            &args[1],
        ));
    }
    Ok((ne, nr, nf))
}

/// The keywords of fix ave/time (LAMMPS FixAveTime::options), read before the values are
/// expanded (the mode decides how `c_ID[*]` expands).
pub(crate) struct Opts {
    pub ave: Ave,
    pub nwindow: usize,
    pub startstep: u64,
    pub vector: bool,
    pub off: Vec<(i64, String)>,
    pub format: String,
    pub titles: [Option<String>; 3],
    pub path: Option<(String, bool)>,
}

fn options(args: &[String], mut i: usize) -> CmdResult<Opts> {
    let st = "ave/time";
    let mut o = Opts {
        ave: Ave::One,
        nwindow: 0,
        startstep: 0,
        vector: false,
        off: Vec::new(),
        format: " %g".into(),
        titles: [None, None, None],
        path: None,
    };
    while i < args.len() {
        let kw = args[i].as_str();
        match kw {
            "file" | "append" => {
                o.path = Some((arg(args, i + 1, st, "file name")?.clone(), kw == "append"));
                i += 2;
            }
            "ave" => {
                let w = arg(args, i + 1, st, "ave value")?;
                o.ave = Ave::parse(w).ok_or_else(|| {
                    CmdError::at(format!("Unknown fix ave/time ave keyword {w}"), w)
                })?;
                i += 2;
                if o.ave == Ave::Window {
                    let m = parse_i64(arg(args, i, st, "window size")?)?;
                    if m <= 0 {
                        return Err(CmdError::at(
                            "Illegal fix ave/time ave window value",
                            &args[i],
                        ));
                    }
                    o.nwindow = m as usize;
                    i += 1;
                }
            }
            "start" => {
                let s = parse_i64(arg(args, i + 1, st, "start value")?)?;
                o.startstep = s.max(0) as u64;
                i += 2;
            }
            "off" => {
                let w = arg(args, i + 1, st, "off column")?;
                o.off.push((parse_i64(w)?, w.clone()));
                i += 2;
            }
            "mode" => {
                let w = arg(args, i + 1, st, "mode value")?;
                o.vector = match w.as_str() {
                    "scalar" => false,
                    "vector" => true,
                    _ => return Err(CmdError::at(format!("Unknown fix ave/time mode {w}"), w)),
                };
                i += 2;
            }
            "format" => {
                o.format = arg(args, i + 1, st, "format string")?.clone();
                crate::format::parse(o.format.trim()).map_err(|e| CmdError::at(e, &args[i + 1]))?;
                i += 2;
            }
            "title1" | "title2" | "title3" => {
                let k = (kw.as_bytes()[5] - b'1') as usize;
                o.titles[k] = Some(arg(args, i + 1, st, "title text")?.clone());
                i += 2;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    Ok(o)
}

/// Open the file of `file`/`append` and write the header lines (title1, title2, and in mode
/// vector title3) as LAMMPS does.
pub(crate) fn open_file(
    o: &Opts,
    id: &str,
    names: &[String],
) -> CmdResult<Option<(std::fs::File, String)>> {
    let Some((p, append)) = &o.path else {
        return Ok(None);
    };
    let mut fp = crate::output::create_file(p, *append)
        .map_err(|e| CmdError::new(format!("Cannot open fix ave/time file {p}: {e}")))?;
    let mut head = match &o.titles[0] {
        Some(t) => format!("{t}\n"),
        None => format!("# Time-averaged data for fix {id}\n"),
    };
    match (&o.titles[1], o.vector) {
        (Some(t), _) => head.push_str(&format!("{t}\n")),
        (None, false) => head.push_str(&format!("# TimeStep {}\n", names.join(" "))),
        (None, true) => head.push_str("# TimeStep Number-of-rows\n"),
    }
    if o.vector {
        match &o.titles[2] {
            Some(t) => head.push_str(&format!("{t}\n")),
            None => head.push_str(&format!("# Row {}\n", names.join(" "))),
        }
    }
    fp.write_all(head.as_bytes())
        .and_then(|_| fp.flush())
        .map_err(|e| CmdError::new(format!("Error writing fix ave/time file {p}: {e}")))?;
    Ok(Some((fp, p.clone())))
}

/// One sample of `format` (LAMMPS's fprintf of " %g" or the user's format).
pub(crate) fn fmt_value(format: &str, v: f64) -> String {
    if format == " %g" {
        format!(" {}", crate::format::fmt_g(v, 6))
    } else {
        crate::format::sprintf(format, v).unwrap_or_else(|_| format!(" {v}"))
    }
}

/// What `fix ave/time` parses in either mode: the fix base, (Nevery, Nrepeat, Nfreq), the
/// values with their `off` flags and (expanded) words, and the keywords.
pub(crate) struct Parsed {
    pub b: FixBase,
    pub freq: (u64, u64, u64),
    pub values: Vec<Ref>,
    pub off: Vec<bool>,
    pub names: Vec<String>,
    pub o: Opts,
}

/// Parse `fix ID group ave/time ...` (ave_time_vec::create then builds the fix of its mode).
pub(crate) fn parse(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Parsed> {
    let st = "ave/time";
    min_args(args, 4, st, "Nevery Nrepeat Nfreq value ...")?;
    let (nevery, nrepeat, nfreq) = parse_freq(args, st)?;
    let mut i = 3;
    while i < args.len() && ["c_", "f_", "v_"].iter().any(|p| args[i].starts_with(p)) {
        i += 1;
    }
    if i == 3 {
        return Err(illegal(st, "no values to average", args.get(3)));
    }
    let o = options(args, i)?;
    let names = crate::engine::styles::expand::expand_args(sim, &args[3..i], o.vector)?;
    let mut values = Vec::new();
    for w in &names {
        // LAMMPS's ArgInfo: one [index], a positive integer (an unexpanded [*] is not)
        let idx = w.find('[').map(|p| &w[p..]);
        if idx.is_some_and(|t| {
            let inner = t.strip_prefix('[').and_then(|t| t.strip_suffix(']'));
            !inner.is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        }) {
            return Err(CmdError::at(
                format!("Invalid fix ave/time argument: {w}"),
                w,
            ));
        }
        values.push(parse_value(sim, w, st)?);
    }
    let nv = values.len();
    let mut off = vec![false; nv];
    for (c, w) in &o.off {
        if *c < 1 || *c as usize > nv {
            return Err(CmdError::at(
                format!("Invalid fix ave/time off column: {c}"),
                w,
            ));
        }
        off[*c as usize - 1] = true;
    }
    if o.ave == Ave::Window {
        crate::engine::system::alloc_guard(
            (o.nwindow as u64).saturating_mul(nv as u64 + 1),
            8,
            "fix ave/time: window values",
        )?;
    }
    let b = base(sim, id, group, st)?;
    let freq = (nevery, nrepeat, nfreq);
    Ok(Parsed {
        b,
        freq,
        values,
        off,
        names,
        o,
    })
}

/// The mode-scalar fix of what `parse` read.
pub(crate) fn create_scalar(sim: &mut Sim, p: Parsed) -> CmdResult<Box<dyn Fix>> {
    let Parsed {
        b,
        freq: (nevery, nrepeat, nfreq),
        values,
        off,
        names,
        o,
    } = p;
    let nv = values.len();
    let file = open_file(&o, &b.id, &names)?;
    let ext = values.iter().map(|r| ref_extensive(sim, r)).collect();
    let mut f = FixAveTime {
        b,
        nevery,
        nrepeat,
        nfreq,
        values,
        ext,
        off,
        ave: o.ave,
        nwindow: o.nwindow,
        startstep: o.startstep,
        format: o.format,
        file: None,
        path: String::new(),
        samp: Sampling::default(),
        vector: vec![0.0; nv],
        total: vec![0.0; nv],
        window: Vec::new(),
    };
    if let Some((fp, p)) = file {
        f.file = Some(fp);
        f.path = p;
    }
    if f.ave == Ave::Window {
        f.window = vec![vec![0.0; nv]; f.nwindow];
    }
    f.samp.nvalid = nextvalid(sim.ntimestep, nevery, nrepeat, nfreq, f.startstep);
    Ok(Box::new(f))
}

pub(crate) fn eval_ref(sim: &mut Sim, r: &Ref) -> CmdResult<f64> {
    match r {
        Ref::Compute(id, k) => sim.compute_global(id, *k),
        Ref::Fix(id, k) => sim.fix_global(id, *k),
        Ref::Var(name) => sim.eval_equal(name),
    }
}

impl FixAveTime {
    fn fmt(&self, v: f64) -> String {
        fmt_value(&self.format, v)
    }
    fn sample(&mut self, sim: &mut Sim) -> CmdResult {
        let step = sim.ntimestep;
        if !self.samp.sample_due(step)? {
            return Ok(());
        }
        if self.samp.irepeat == 0 {
            self.vector.iter_mut().for_each(|v| *v = 0.0);
        }
        for k in 0..self.values.len() {
            let r = self.values[k].clone();
            let v = eval_ref(sim, &r)?;
            if self.off[k] {
                self.vector[k] = v;
            } else {
                self.vector[k] += v;
            }
        }
        let freq = (self.nevery, self.nrepeat, self.nfreq);
        if !self.samp.epoch_done(step, freq) {
            return Ok(());
        }
        for k in 0..self.vector.len() {
            if !self.off[k] {
                self.vector[k] /= self.nrepeat as f64;
            }
        }
        match self.ave {
            Ave::One => {
                self.total.clone_from(&self.vector);
                self.samp.norm = 1;
            }
            Ave::Running => {
                for k in 0..self.total.len() {
                    self.total[k] += self.vector[k];
                }
                self.samp.norm += 1;
                for k in 0..self.total.len() {
                    if self.off[k] {
                        self.total[k] = self.vector[k] * self.samp.norm as f64;
                    }
                }
            }
            Ave::Window => {
                for k in 0..self.total.len() {
                    self.total[k] += self.vector[k];
                    if self.samp.window_full {
                        self.total[k] -= self.window[self.samp.iwindow][k];
                    }
                }
                self.window[self.samp.iwindow].clone_from(&self.vector);
                self.samp.window_advance(self.nwindow);
                for k in 0..self.total.len() {
                    if self.off[k] {
                        self.total[k] = self.vector[k] * self.samp.norm as f64;
                    }
                }
            }
        }
        if self.file.is_some() {
            let mut line = step.to_string();
            for k in 0..self.total.len() {
                line.push_str(&self.fmt(self.total[k] / self.samp.norm as f64));
            }
            if let Some(fp) = &mut self.file {
                writeln!(fp, "{line}")
                    .and_then(|_| fp.flush())
                    .map_err(|e| {
                        CmdError::new(format!(
                            "Error writing fix ave/time file {}: {e}",
                            self.path
                        ))
                    })?;
            }
        }
        Ok(())
    }
    fn value(&self, k: usize) -> f64 {
        if self.samp.norm > 0 {
            self.total[k] / self.samp.norm as f64
        } else {
            0.0
        }
    }
}

impl Fix for FixAveTime {
    base_methods!();
    sample_hooks!(sample);
    fn global_freq(&self) -> u64 {
        self.nfreq
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        (self.values.len() == 1).then(|| self.value(0))
    }
    fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
        (self.values.len() > 1 && i >= 1 && i <= self.values.len()).then(|| self.value(i - 1))
    }
    fn vector_len(&self) -> usize {
        if self.values.len() > 1 {
            self.values.len()
        } else {
            0
        }
    }
    fn extensive(&self) -> bool {
        self.values.len() == 1 && self.ext[0]
    }
    fn vector_extensive(&self, i: usize) -> bool {
        self.ext.get(i.wrapping_sub(1)).copied().unwrap_or(false)
    }
    /// extvector -1 (LAMMPS: per-value extlist; a single value's fix keeps the default -1)
    fn vector_ext_uniform(&self) -> Option<bool> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::{nextvalid, Sampling};

    /// ave window 3: the slot cycles 1, 2, 0, 1 and the norm grows to 3 and stays.
    #[test]
    fn window_advance_fills_then_cycles() {
        let mut s = Sampling::default();
        let norms: Vec<usize> = (0..5)
            .map(|_| {
                s.window_advance(3);
                s.norm
            })
            .collect();
        assert_eq!(norms, [1, 2, 3, 3, 3]);
        assert_eq!((s.iwindow, s.window_full), (2, true));
    }

    #[test]
    fn nextvalid_like_lammps() {
        // Nevery 2 Nrepeat 2 Nfreq 4 from step 0: first sample at 2 (output at 4)
        assert_eq!(nextvalid(0, 2, 2, 4, 0), 2);
        // Nrepeat 1 on a multiple of Nfreq: sample now
        assert_eq!(nextvalid(0, 1, 1, 2, 0), 0);
        assert_eq!(nextvalid(5, 1, 1, 2, 0), 6);
        // start keyword
        assert_eq!(nextvalid(0, 1, 1, 10, 25), 30);
    }
}
