//! `fix ave/time ... mode vector`: every value is a column of rows (a compute's or fix's
//! global vector `c_ID` / `f_ID`, one column of its global array `c_ID[j]` / `f_ID[j]`,
//! or a vector-style variable `v_name`; `c_ID[*]` expands to the array's columns), averaged
//! element by element as LAMMPS's FixAveTime::invoke_vector does. The result is a global
//! vector f_ID[i] (one value) or array f_ID[i][j] (several); the file gets LAMMPS's three
//! comment lines and a "TimeStep Number-of-rows" line before each block of rows.
#![allow(clippy::needless_range_loop)] // rows x columns read best indexed

use super::api::{Fix, FixBase};
use super::ave_time::{fmt_value, nextvalid, open_file, Ave, Ref, Sampling};
use super::common::{base_methods, sample_hooks};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use crate::input::variables::VarStyle;
use std::io::Write;

pub struct FixAveTimeVec {
    b: FixBase,
    freq: (u64, u64, u64),
    values: Vec<Ref>,
    varlen: Vec<bool>,
    off: Vec<bool>,
    ave: Ave,
    nwindow: usize,
    format: String,
    file: Option<(std::fs::File, String)>,
    samp: Sampling,
    nrows: usize,
    /// Rows as of the fix's creation (1 when every column is variable-length): LAMMPS's
    /// size_vector / size_array_rows, which reads of f_ID[i] and f_ID[i][j] are held to (rows
    /// past it read 0, even after the count grew).
    size_rows: usize,
    all_varlen: bool,
    ext: OutExt,
    array: Vec<Vec<f64>>,
    total: Vec<Vec<f64>>,
    window: Vec<Vec<Vec<f64>>>,
}

/// The checks of LAMMPS's constructor for mode vector; the value's variable-length flag.
fn check(sim: &Sim, r: &Ref, nevery: u64) -> CmdResult<bool> {
    let st = "Fix ave/time";
    match r {
        Ref::Compute(id, k) => {
            let c = sim.find_compute(id).and_then(|i| sim.computes[i].as_ref());
            let c = c.ok_or_else(|| {
                CmdError::at(
                    format!("Compute ID {id} for fix ave/time does not exist"),
                    id,
                )
            })?;
            match k {
                None if c.vector_len() == 0 && !c.vector_variable() => Err(CmdError::at(
                    format!("{st} compute {id} does not calculate a vector"),
                    id,
                )),
                None => Ok(c.vector_variable()),
                Some(_) if c.array_cols() == 0 => Err(CmdError::at(
                    format!("{st} compute {id} does not calculate an array"),
                    id,
                )),
                Some(j) if *j > c.array_cols() => Err(CmdError::at(
                    format!("{st} compute {id} array is accessed out-of-range"),
                    id,
                )),
                Some(_) => Ok(c.array_rows_variable()),
            }
        }
        Ref::Fix(id, k) => {
            let f = sim.find_fix(id).and_then(|i| sim.fixes[i].as_ref());
            let f = f.ok_or_else(|| {
                CmdError::at(format!("Fix ID {id} for fix ave/time does not exist"), id)
            })?;
            match k {
                None if f.vector_len() == 0 => {
                    return Err(CmdError::at(
                        format!("{st} fix {id} does not calculate a vector"),
                        id,
                    ))
                }
                Some(_) if f.array_cols() == 0 => {
                    return Err(CmdError::at(
                        format!("{st} fix {id} does not calculate an array"),
                        id,
                    ))
                }
                Some(_) if f.array_rows_variable() => {
                    return Err(CmdError::at(
                        format!("{st} fix {id} array cannot have variable row length"),
                        id,
                    ))
                }
                Some(j) if *j > f.array_cols() => {
                    return Err(CmdError::at(
                        format!("{st} fix {id} array is accessed out-of-range"),
                        id,
                    ))
                }
                _ => {}
            }
            if nevery % f.global_freq() != 0 {
                return Err(CmdError::at(
                    format!("Fix {id} for fix ave/time not computed at compatible time"),
                    id,
                ));
            }
            Ok(false)
        }
        Ref::Var(name) => {
            if let Some((base, _)) = name.split_once('[') {
                return Err(CmdError::at(
                    format!("{st} mode vector variable {base} cannot be indexed"),
                    name,
                ));
            }
            if sim.var_style(name) != Some(VarStyle::Vector) {
                return Err(CmdError::at(
                    format!("{st} variable {name} is not vector-style variable"),
                    name,
                ));
            }
            Ok(true)
        }
    }
}

/// Rows of a value of fixed length (LAMMPS column_length(0)).
fn static_rows(sim: &Sim, r: &Ref) -> usize {
    match r {
        Ref::Compute(id, k) => sim
            .find_compute(id)
            .and_then(|i| sim.computes[i].as_ref())
            .map_or(0, |c| if k.is_none() { c.vector_len() } else { 0 }),
        Ref::Fix(id, k) => sim
            .find_fix(id)
            .and_then(|i| sim.fixes[i].as_ref())
            .map_or(0, |f| {
                if k.is_none() {
                    f.vector_len()
                } else {
                    f.array_rows()
                }
            }),
        Ref::Var(_) => 0,
    }
}

/// The output's extensivity, as LAMMPS's FixAveTime constructor sets it in mode vector: one
/// value gives a vector with the input's extvector (`uniform`; None for -1, and then `rows`
/// is the input's extlist over the rows at creation), several an array whose columns share
/// one extarray.
#[derive(Debug, Clone, Default, PartialEq)]
struct OutExt {
    uniform: Option<bool>,
    rows: Vec<bool>,
    array: bool,
}

/// A value's extensivity as a column: c_ID / f_ID the input's extvector (None for -1, a flag
/// per element), c_ID[j] / f_ID[j] its extarray, a vector-style variable intensive.
fn column_ext(sim: &Sim, r: &Ref) -> Option<bool> {
    match r {
        Ref::Compute(id, k) => {
            let c = sim
                .find_compute(id)
                .and_then(|i| sim.computes[i].as_ref())?;
            match k {
                None => c.vector_ext_uniform(),
                Some(_) => Some(c.array_extensive()),
            }
        }
        Ref::Fix(id, k) => {
            let f = sim.find_fix(id).and_then(|i| sim.fixes[i].as_ref())?;
            match k {
                None => f.vector_ext_uniform(),
                Some(_) => Some(f.array_extensive()),
            }
        }
        Ref::Var(_) => Some(false),
    }
}

/// Element i (1-based) of a value's extlist (an unindexed compute's or fix's vector).
fn element_ext(sim: &Sim, r: &Ref, i: usize) -> bool {
    match r {
        Ref::Compute(id, None) => sim
            .find_compute(id)
            .and_then(|k| sim.computes[k].as_ref())
            .is_some_and(|c| c.vector_extensive(i)),
        Ref::Fix(id, None) => sim
            .find_fix(id)
            .and_then(|k| sim.fixes[k].as_ref())
            .is_some_and(|f| f.vector_extensive(i)),
        _ => false,
    }
}

/// The array's extarray from its columns' flags: every column must have one (no extvector -1)
/// and all must agree.
fn array_ext(cols: &[Option<bool>]) -> CmdResult<bool> {
    let first = cols.first().copied().flatten();
    match first {
        Some(e) if cols.iter().all(|&c| c == Some(e)) => Ok(e),
        _ => Err(CmdError::new(
            "Fix ave/time cannot set output array intensive/extensive from these inputs",
        )),
    }
}

fn out_ext(sim: &Sim, values: &[Ref], nrows: usize) -> CmdResult<OutExt> {
    let cols: Vec<Option<bool>> = values.iter().map(|r| column_ext(sim, r)).collect();
    if let [r] = values {
        // a variable leaves the fix's extvector at -1, its extlist all 0
        let uniform = if matches!(r, Ref::Var(_)) {
            None
        } else {
            cols[0]
        };
        let rows = match uniform {
            None => (1..=nrows).map(|i| element_ext(sim, r, i)).collect(),
            Some(_) => Vec::new(),
        };
        return Ok(OutExt {
            uniform,
            rows,
            array: false,
        });
    }
    Ok(OutExt {
        array: array_ext(&cols)?,
        ..OutExt::default()
    })
}

fn inconsistent() -> CmdError {
    CmdError::new("Fix ave/time columns have inconsistent lengths")
}

/// `fix ID group ave/time ...` in either mode (the registry's create): mode scalar is
/// ave_time.rs's fix, mode vector this file's.
pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let p = super::ave_time::parse(sim, id, group, args)?;
    if !p.o.vector {
        return super::ave_time::create_scalar(sim, p);
    }
    let super::ave_time::Parsed {
        b,
        freq,
        values,
        off,
        names,
        o,
    } = p;
    let mut varlen = Vec::with_capacity(values.len());
    for r in &values {
        varlen.push(check(sim, r, freq.0)?);
    }
    let all_varlen = varlen.iter().all(|&v| v);
    let mut nrows = 1;
    if !all_varlen {
        let mut len = 0;
        for (r, _) in values.iter().zip(&varlen).filter(|(_, &v)| !v) {
            let one = static_rows(sim, r);
            if len == 0 {
                len = one;
            } else if one != len {
                return Err(inconsistent());
            }
        }
        nrows = len;
    }
    let file = open_file(&o, &b.id, &names)?;
    let ext = out_ext(sim, &values, nrows)?;
    let nv = values.len();
    let mut f = FixAveTimeVec {
        b,
        freq,
        values,
        varlen,
        off,
        ave: o.ave,
        nwindow: o.nwindow,
        format: o.format,
        file,
        samp: Sampling::default(),
        nrows,
        size_rows: nrows,
        all_varlen,
        ext,
        array: Vec::new(),
        total: Vec::new(),
        window: Vec::new(),
    };
    f.allocate(nv)?;
    f.samp.nvalid = nextvalid(sim.ntimestep, freq.0, freq.1, freq.2, o.startstep);
    Ok(Box::new(f))
}

/// A vector-style variable's elements now.
fn var_vector(sim: &mut Sim, name: &str) -> CmdResult<Vec<f64>> {
    let mut vars = sim.vars.clone();
    vars.compute_vector(name, sim)
}

impl FixAveTimeVec {
    /// (Re)allocate the Nrows x Nvalues arrays, the running total zeroed (allocate_arrays).
    fn allocate(&mut self, nv: usize) -> CmdResult {
        let cells = (self.nrows as u64).saturating_mul(nv as u64);
        let copies = 2 + if self.ave == Ave::Window {
            self.nwindow as u64
        } else {
            0
        };
        crate::engine::system::alloc_guard(
            cells.saturating_mul(copies),
            8,
            "fix ave/time: vector mode rows",
        )?;
        self.array = vec![vec![0.0; nv]; self.nrows];
        self.total = vec![vec![0.0; nv]; self.nrows];
        if self.ave == Ave::Window {
            self.window = vec![vec![vec![0.0; nv]; self.nrows]; self.nwindow];
        }
        Ok(())
    }

    /// Rows of the variable-length values now (column_length(1)).
    fn dynamic_rows(&mut self, sim: &mut Sim) -> CmdResult<usize> {
        let mut len = 0;
        for m in 0..self.values.len() {
            if !self.varlen[m] {
                continue;
            }
            let one = match &self.values[m] {
                Ref::Compute(id, k) => {
                    let ci = sim.find_compute(id).ok_or_else(|| missing("Compute", id))?;
                    let array = k.is_some();
                    sim.with_compute(ci, |c, s| c.rows_now(s, array))
                        .unwrap_or(Ok(0))?
                }
                Ref::Var(name) => var_vector(sim, name)?.len(),
                Ref::Fix(..) => continue,
            };
            if self.all_varlen {
                if len == 0 {
                    len = one;
                } else if one != len {
                    return Err(inconsistent());
                }
            } else if one != self.nrows {
                return Err(inconsistent());
            }
        }
        Ok(len)
    }

    /// The `nrows` values of column m this step.
    fn column(&mut self, sim: &mut Sim, m: usize) -> CmdResult<Vec<f64>> {
        let n = self.nrows;
        match self.values[m].clone() {
            Ref::Compute(id, k) => {
                let ci = sim
                    .find_compute(&id)
                    .ok_or_else(|| missing("Compute", &id))?;
                sim.with_compute(ci, |c, s| {
                    (1..=n)
                        .map(|i| match k {
                            None => c.vector(s, i),
                            Some(j) => c.array(s, i, j),
                        })
                        .collect::<CmdResult<Vec<f64>>>()
                })
                .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} refers to itself"))))
            }
            Ref::Fix(id, k) => {
                let fi = sim.find_fix(&id).ok_or_else(|| missing("Fix", &id))?;
                Ok(sim
                    .with_fix(fi, |f, s| {
                        (1..=n)
                            .map(|i| {
                                match k {
                                    None => f.vector(s, i),
                                    Some(j) => f.array(s, i, j),
                                }
                                .unwrap_or(0.0)
                            })
                            .collect()
                    })
                    .unwrap_or_default())
            }
            Ref::Var(name) => {
                let v = var_vector(sim, &name)?;
                if v.len() != n {
                    return Err(CmdError::new(format!(
                        "Fix ave/time vector-style variable {name} changed length"
                    )));
                }
                Ok(v)
            }
        }
    }

    fn sample(&mut self, sim: &mut Sim) -> CmdResult {
        let step = sim.ntimestep;
        if !self.samp.sample_due(step)? {
            return Ok(());
        }
        let nv = self.values.len();
        if self.samp.irepeat == 0 {
            if self.varlen.iter().any(|&v| v) {
                let n = self.dynamic_rows(sim)?;
                if self.all_varlen && n != self.nrows {
                    self.nrows = n;
                    self.allocate(nv)?;
                }
            }
            self.array.iter_mut().for_each(|r| r.fill(0.0));
        }
        for m in 0..nv {
            let col = self.column(sim, m)?;
            for i in 0..self.nrows {
                if self.off[m] {
                    self.array[i][m] = col[i];
                } else {
                    self.array[i][m] += col[i];
                }
            }
        }
        if !self.samp.epoch_done(step, self.freq) {
            return Ok(());
        }
        let repeat = self.freq.1 as f64;
        for i in 0..self.nrows {
            for m in 0..nv {
                if !self.off[m] {
                    self.array[i][m] /= repeat;
                }
            }
        }
        match self.ave {
            Ave::One => {
                self.total.clone_from(&self.array);
                self.samp.norm = 1;
            }
            Ave::Running => {
                for i in 0..self.nrows {
                    for m in 0..nv {
                        self.total[i][m] += self.array[i][m];
                    }
                }
                self.samp.norm += 1;
            }
            Ave::Window => {
                for i in 0..self.nrows {
                    for m in 0..nv {
                        self.total[i][m] += self.array[i][m];
                        if self.samp.window_full {
                            self.total[i][m] -= self.window[self.samp.iwindow][i][m];
                        }
                        self.window[self.samp.iwindow][i][m] = self.array[i][m];
                    }
                }
                self.samp.window_advance(self.nwindow);
            }
        }
        for i in 0..self.nrows {
            for m in 0..nv {
                if self.off[m] {
                    self.total[i][m] = self.samp.norm as f64 * self.array[i][m];
                }
            }
        }
        self.write(step)
    }

    fn write(&mut self, step: u64) -> CmdResult {
        let Some((fp, path)) = &mut self.file else {
            return Ok(());
        };
        let mut out = format!("{step} {}\n", self.nrows);
        for (i, row) in self.total.iter().enumerate() {
            out.push_str(&(i + 1).to_string());
            for v in row {
                out.push_str(&fmt_value(&self.format, v / self.samp.norm as f64));
            }
            out.push('\n');
        }
        fp.write_all(out.as_bytes())
            .and_then(|_| fp.flush())
            .map_err(|e| CmdError::new(format!("Error writing fix ave/time file {path}: {e}")))
    }

    fn value(&self, i: usize, j: usize) -> f64 {
        if i >= self.size_rows {
            return 0.0;
        }
        match self.total.get(i) {
            Some(row) if self.samp.norm > 0 => row[j] / self.samp.norm as f64,
            _ => 0.0,
        }
    }
}

fn missing(kind: &str, id: &str) -> CmdError {
    CmdError::new(format!("{kind} ID {id} for fix ave/time does not exist"))
}

impl Fix for FixAveTimeVec {
    base_methods!();
    sample_hooks!(sample);
    fn global_freq(&self) -> u64 {
        self.freq.2
    }
    fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
        (self.values.len() == 1 && i >= 1).then(|| self.value(i - 1, 0))
    }
    fn vector_len(&self) -> usize {
        if self.values.len() == 1 {
            self.size_rows
        } else {
            0
        }
    }
    fn array(&mut self, _sim: &mut Sim, i: usize, j: usize) -> Option<f64> {
        let nv = self.values.len();
        (nv > 1 && i >= 1 && j >= 1 && j <= nv).then(|| self.value(i - 1, j - 1))
    }
    fn array_cols(&self) -> usize {
        if self.values.len() > 1 {
            self.values.len()
        } else {
            0
        }
    }
    fn array_rows(&self) -> usize {
        if self.values.len() > 1 {
            self.size_rows
        } else {
            0
        }
    }
    fn array_rows_variable(&self) -> bool {
        self.all_varlen && self.values.len() > 1
    }
    fn vector_extensive(&self, i: usize) -> bool {
        match self.ext.uniform {
            Some(e) => e,
            None => self
                .ext
                .rows
                .get(i.wrapping_sub(1))
                .copied()
                .unwrap_or(false),
        }
    }
    fn vector_ext_uniform(&self) -> Option<bool> {
        self.ext.uniform
    }
    fn array_extensive(&self) -> bool {
        self.ext.array
    }
}

#[cfg(test)]
mod tests {
    use super::array_ext;

    /// LAMMPS: every column needs a flag of its own (no extvector -1), and all must agree.
    #[test]
    fn array_ext_needs_one_agreed_flag() {
        assert!(array_ext(&[Some(true), Some(true)]).unwrap());
        assert!(!array_ext(&[Some(false), Some(false), Some(false)]).unwrap());
        assert!(array_ext(&[Some(true), Some(false)]).is_err());
        assert!(array_ext(&[Some(false), None]).is_err());
        assert!(array_ext(&[None, None]).is_err());
    }

    /// The thermo row of `cols` after `run 0` with `thermo_modify norm` as given (32 atoms).
    fn row(cols: &str, norm: &str) -> Vec<f64> {
        let deck = format!(
            "units lj\nlattice fcc 0.8442\nregion b block 0 2 0 2 0 2\ncreate_box 1 b\n\
             create_atoms 1 box\nmass 1 1.0\nvelocity all create 1.5 87287 loop geom\n\
             pair_style lj/cut 2.5\npair_coeff 1 1 1.0 1.0\ncompute t all temp\n\
             compute p all pressure t\nvariable lit vector [1,2,3]\n\
             fix s all ave/time 1 1 1 c_t c_t[1]\nfix v1 all ave/time 1 1 1 c_t mode vector\n\
             fix v2 all ave/time 1 1 1 f_s mode vector\n\
             fix v3 all ave/time 1 1 1 v_lit mode vector\n\
             fix a1 all ave/time 1 1 1 c_t c_t mode vector\n\
             fix a2 all ave/time 1 1 1 c_p c_p mode vector\n\
             fix v4 all ave/time 1 1 1 f_a1[2] mode vector\n\
             thermo_style custom {cols}\nthermo_modify norm {norm} format float %.17g\nrun 0\n"
        );
        let out = crate::engine::run_captured(&deck);
        let first = cols.split_whitespace().next().unwrap();
        let mut lines = out
            .lines()
            .skip_while(|l| !l.trim_start().starts_with(first));
        lines.next().expect("thermo header");
        let row = lines.next().expect("thermo row");
        row.split_whitespace().map(|w| w.parse().unwrap()).collect()
    }

    /// mode vector: one value's vector takes its extvector (c_t: 1; a column of an extensive
    /// array: 1) or its extlist (f_s: per value; a variable: all 0), several values' array the
    /// columns' common extarray; thermo divides just those by N.
    #[test]
    fn mode_vector_flags_follow_the_inputs() {
        let cols = "f_v1[1] f_v2[1] f_v2[2] f_v3[1] f_a1[1][2] f_a2[1][2] f_v4[1]";
        let (yes, no) = (row(cols, "yes"), row(cols, "no"));
        let ratio: Vec<f64> = no.iter().zip(&yes).map(|(n, y)| n / y).collect();
        let want = [32.0, 1.0, 32.0, 1.0, 32.0, 1.0, 32.0];
        for (r, w) in ratio.iter().zip(want) {
            assert!((r - w).abs() < 1e-12 * w, "{cols}: {ratio:?}");
        }
    }
}
