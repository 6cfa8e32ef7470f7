//! Reader for LAMMPS log files and screen captures: every thermo block of every run, in any of
//! the three line styles (`one`/custom columns, `multi`, `yaml`), plus the `Loop time of …` line
//! that closes each run and the final `Total wall time`.
//!
//! Recipe (spec §10.3): a one-line header is a line of non-numeric words followed (possibly after
//! `WARNING` lines) by a line of as many numbers; data lines follow until `Loop time of`. Lines
//! inside a block whose first word is not a number (warnings, `fix print` text, `-echo` lines) are
//! skipped. A line whose first word is a number but which is not a full row of numbers means the
//! file is corrupt or cut, and is an error with its line number.

use std::fmt;
use std::path::Path;

use serde::Serialize;

/// A read failure: which file, which line (1-based; 0 = the file as a whole), and what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadError {
    pub file: String,
    pub line: usize,
    pub msg: String,
}

impl ReadError {
    pub fn new(file: &str, line: usize, msg: impl Into<String>) -> Self {
        ReadError {
            file: file.to_string(),
            line,
            msg: msg.into(),
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.msg)
        } else {
            write!(f, "{}:{}: {}", self.file, self.line, self.msg)
        }
    }
}

impl std::error::Error for ReadError {}

/// How a run's thermo lines were laid out (`thermo_modify line …` / `thermo_style multi|yaml`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LineStyle {
    One,
    Multi,
    Yaml,
}

/// `Loop time of X on P procs for N steps with M atoms`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopTime {
    pub seconds: f64,
    pub procs: u64,
    pub steps: u64,
    pub atoms: u64,
}

/// The thermo output of one `run` (or `minimize`) command.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThermoRun {
    pub style: LineStyle,
    /// Column names as printed (`Step`, `Temp`, `c_rho`, `v_etot`, …). For `multi`, `Step` and
    /// `CPU` come first, then the `Key = value` names in order.
    pub columns: Vec<String>,
    /// One row per thermo output, `columns.len()` values each.
    pub rows: Vec<Vec<f64>>,
    /// 1-based line where the block starts (the header).
    pub line: usize,
    /// `None` when the log ends (e.g. at an ERROR) before the run finished.
    pub loop_time: Option<LoopTime>,
}

impl ThermoRun {
    /// Index of a column by its printed name.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// All values of one column, in output order.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.col(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    /// The `Step` column, if there is one.
    pub fn steps(&self) -> Option<Vec<i64>> {
        self.column("Step")
            .map(|v| v.into_iter().map(|x| x as i64).collect())
    }

    /// The row printed at `step` (the first one, if printed twice).
    pub fn row_at_step(&self, step: i64) -> Option<&[f64]> {
        let i = self.col("Step")?;
        self.rows
            .iter()
            .find(|r| r[i] as i64 == step)
            .map(|r| r.as_slice())
    }

    /// Value of `column` at `step`.
    pub fn value(&self, column: &str, step: i64) -> Option<f64> {
        let c = self.col(column)?;
        self.row_at_step(step).map(|r| r[c])
    }
}

/// Everything read from one log file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Log {
    pub file: String,
    /// `LAMMPS (22 Jul 2025 - Update 4)` → `22 Jul 2025 - Update 4`.
    pub version: Option<String>,
    /// Which program wrote the log: `dmp 0.1.0` from dmp's banner line (`dmp 0.1.0, exact
    /// engine, 2 threads: not LAMMPS; …`, just before the `LAMMPS (…)` line), `LAMMPS` when
    /// the `LAMMPS (…)` line comes alone, None without a banner.
    pub program: Option<String>,
    pub runs: Vec<ThermoRun>,
    /// `Total wall time: H:MM:SS`, in seconds.
    pub total_wall_time: Option<f64>,
    /// `WARNING: …` lines with their line numbers.
    pub warnings: Vec<(usize, String)>,
    /// The first `ERROR…` line, if the program stopped on an error.
    pub error: Option<(usize, String)>,
}

impl Log {
    /// Total number of thermo rows over all runs.
    pub fn n_rows(&self) -> usize {
        self.runs.iter().map(|r| r.rows.len()).sum()
    }
}

/// Reads a log file (or a screen capture) from disk.
pub fn read_log(path: impl AsRef<Path>) -> Result<Log, ReadError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| ReadError::new(&name, 0, format!("cannot read: {e}")))?;
    let text = String::from_utf8_lossy(&bytes);
    parse_log(&text, &name)
}

/// Parses a number as LAMMPS prints it (also `nan`, `-nan`, `inf`, `-inf`).
/// Whether a (trimmed) log line ends a thermo block: Some(true) at "Loop time of" (the run
/// finished), Some(false) at an ERROR line, None for another line.
fn block_end(t: &str) -> Option<bool> {
    if t.starts_with("Loop time of") {
        Some(true)
    } else if t.starts_with("ERROR") {
        Some(false)
    } else {
        None
    }
}

pub fn parse_num(tok: &str) -> Option<f64> {
    if let Ok(v) = tok.parse::<f64>() {
        return Some(v);
    }
    match tok.to_ascii_lowercase().as_str() {
        "nan" | "-nan" | "+nan" => Some(f64::NAN),
        "inf" | "+inf" | "infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        _ => None,
    }
}

fn is_num(tok: &str) -> bool {
    parse_num(tok).is_some()
}

/// Lines that may sit between a header and its first row, or between rows.
fn is_interleaved_note(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("WARNING") || t.starts_with("For more information see")
}

fn parse_wall_time(s: &str) -> Option<f64> {
    let mut secs = 0.0;
    for part in s.trim().split(':') {
        secs = secs * 60.0 + part.trim().parse::<f64>().ok()?;
    }
    Some(secs)
}

fn parse_loop_line(t: &str) -> Option<LoopTime> {
    // Loop time of 3.52942 on 1 procs for 4000 steps with 2290 atoms
    let w: Vec<&str> = t.split_whitespace().collect();
    if w.len() < 12 || w[4] != "on" || w[6] != "procs" || w[7] != "for" || w[9] != "steps" {
        return None;
    }
    Some(LoopTime {
        seconds: parse_num(w[3])?,
        procs: w[5].parse().ok()?,
        steps: w[8].parse().ok()?,
        atoms: w[11].parse().ok()?,
    })
}

struct Parser<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
    log: Log,
}

/// `dmp 0.1.0, exact engine, 1 thread: not LAMMPS; …` → `dmp 0.1.0`.
fn dmp_banner(line: &str) -> Option<String> {
    if !line.contains(": not LAMMPS;") {
        return None;
    }
    let head = line.split([',', ':']).next()?;
    let mut w = head.split_whitespace();
    (w.next()? == "dmp").then(|| format!("dmp {}", w.next().unwrap_or("")))
}

/// Parses log text. `file` is used in messages only.
pub fn parse_log(text: &str, file: &str) -> Result<Log, ReadError> {
    let mut p = Parser {
        file,
        lines: text.lines().collect(),
        log: Log {
            file: file.to_string(),
            version: None,
            program: None,
            runs: Vec::new(),
            total_wall_time: None,
            warnings: Vec::new(),
            error: None,
        },
    };
    p.run()?;
    Ok(p.log)
}

impl<'a> Parser<'a> {
    fn err(&self, line0: usize, msg: impl Into<String>) -> ReadError {
        ReadError::new(self.file, line0 + 1, msg)
    }

    /// The numbers of one thermo row (line i), each named by its column in an error.
    fn row(&self, i: usize, words: &[&str], columns: &[String]) -> Result<Vec<f64>, ReadError> {
        let mut row = Vec::with_capacity(words.len());
        for (k, w) in words.iter().enumerate() {
            row.push(parse_num(w).ok_or_else(|| {
                self.err(
                    i,
                    format!(
                        "column {} ({}): expected a number, found '{}'",
                        k + 1,
                        columns[k],
                        w
                    ),
                )
            })?);
        }
        Ok(row)
    }

    fn note_line(&mut self, i: usize) {
        let t = self.lines[i].trim();
        if t.starts_with("WARNING") {
            self.log.warnings.push((i + 1, t.to_string()));
        } else if t.starts_with("ERROR") && self.log.error.is_none() {
            self.log.error = Some((i + 1, t.to_string()));
        }
    }

    fn run(&mut self) -> Result<(), ReadError> {
        let mut i = 0;
        while i < self.lines.len() {
            let line = self.lines[i];
            let t = line.trim();
            if self.log.version.is_none() {
                if let Some(rest) = t.strip_prefix("LAMMPS (") {
                    self.log.version = Some(rest.trim_end_matches(')').to_string());
                    let prev = i.checked_sub(1).map(|k| self.lines[k].trim());
                    self.log.program = Some(match prev.and_then(dmp_banner) {
                        Some(p) => p,
                        None => "LAMMPS".to_string(),
                    });
                }
            }
            if let Some(rest) = t.strip_prefix("Total wall time:") {
                self.log.total_wall_time = parse_wall_time(rest);
            } else if t.starts_with("Loop time of") {
                let lt = parse_loop_line(t).ok_or_else(|| {
                    self.err(
                        i,
                        "expected 'Loop time of X on P procs for N steps with M atoms'",
                    )
                })?;
                if let Some(run) = self
                    .log
                    .runs
                    .iter_mut()
                    .rev()
                    .find(|r| r.loop_time.is_none())
                {
                    run.loop_time = Some(lt);
                }
            } else if t == "---"
                && self
                    .lines
                    .get(i + 1)
                    .is_some_and(|l| l.trim_start().starts_with("keywords:"))
            {
                i = self.yaml_block(i)?;
                continue;
            } else if is_multi_header(t) {
                i = self.multi_block(i)?;
                continue;
            } else if let Some(n) = self.one_header(i) {
                i = self.one_block(i, n)?;
                continue;
            }
            self.note_line(i);
            i += 1;
        }
        Ok(())
    }

    /// If line `i` is a one-line-style header, returns its word count.
    fn one_header(&self, i: usize) -> Option<usize> {
        let words: Vec<&str> = self.lines[i].split_whitespace().collect();
        if words.is_empty() || words.iter().any(|w| is_num(w)) {
            return None;
        }
        if !words.iter().all(|w| {
            w.chars()
                .all(|c| c.is_ascii_alphanumeric() || "_[]/-.:".contains(c))
        }) {
            return None;
        }
        let mut j = i + 1;
        while j < self.lines.len() && is_interleaved_note(self.lines[j]) {
            j += 1;
        }
        let next: Vec<&str> = self.lines.get(j)?.split_whitespace().collect();
        (next.len() == words.len() && next.iter().all(|w| is_num(w))).then_some(words.len())
    }

    /// Reads a one-line-style block starting at header line `h`; returns the line after it.
    fn one_block(&mut self, h: usize, n: usize) -> Result<usize, ReadError> {
        let columns: Vec<String> = self.lines[h]
            .split_whitespace()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        let mut i = h + 1;
        let mut finished = false;
        while i < self.lines.len() {
            let t = self.lines[i].trim();
            if let Some(f) = block_end(t) {
                finished = f;
                break;
            }
            let words: Vec<&str> = t.split_whitespace().collect();
            match words.first() {
                Some(w0) if is_num(w0) => {
                    if words.len() != n {
                        return Err(self.err(
                            i,
                            format!(
                                "thermo row has {} values, expected {} (columns {}; header at line {}): truncated or corrupt line",
                                words.len(),
                                n,
                                columns.join(" "),
                                h + 1
                            ),
                        ));
                    }
                    rows.push(self.row(i, &words, &columns)?);
                }
                _ => self.note_line(i),
            }
            i += 1;
        }
        self.finish_block(h, i, finished, LineStyle::One, columns, rows)?;
        Ok(i)
    }

    fn finish_block(
        &mut self,
        h: usize,
        end: usize,
        finished: bool,
        style: LineStyle,
        columns: Vec<String>,
        rows: Vec<Vec<f64>>,
    ) -> Result<(), ReadError> {
        if !finished
            && self.log.error.is_none()
            && !self.lines[end.min(self.lines.len().saturating_sub(1))..]
                .iter()
                .any(|l| l.trim_start().starts_with("ERROR"))
        {
            return Err(ReadError::new(
                self.file,
                end.min(self.lines.len()),
                format!(
                    "file ends inside the thermo block that starts at line {} (no 'Loop time of' line): truncated log, or the run was killed",
                    h + 1
                ),
            ));
        }
        self.log.runs.push(ThermoRun {
            style,
            columns,
            rows,
            line: h + 1,
            loop_time: None,
        });
        Ok(())
    }

    fn yaml_block(&mut self, start: usize) -> Result<usize, ReadError> {
        let kl = start + 1;
        let kw = self.lines[kl]
            .trim_start()
            .trim_start_matches("keywords:")
            .trim();
        let inner = kw
            .strip_prefix('[')
            .and_then(|s| s.strip_suffix(']'))
            .ok_or_else(|| self.err(kl, "expected 'keywords: [...]'"))?;
        let columns: Vec<String> = inner
            .split(',')
            .map(|s| s.trim().trim_matches('\'').trim_matches('"').to_string())
            .filter(|s| !s.is_empty())
            .collect();
        let mut rows = Vec::new();
        let mut i = kl + 1;
        let mut finished = false;
        while i < self.lines.len() {
            let t = self.lines[i].trim();
            if t == "..." {
                finished = true;
                i += 1;
                break;
            }
            if let Some(f) = block_end(t) {
                finished = f;
                break;
            }
            if let Some(rest) = t.strip_prefix("- [") {
                let body = rest.trim_end().strip_suffix(']').ok_or_else(|| {
                    self.err(
                        i,
                        "yaml thermo row does not end with ']': truncated or corrupt line",
                    )
                })?;
                let vals: Vec<&str> = body
                    .split(',')
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .collect();
                if vals.len() != columns.len() {
                    return Err(self.err(
                        i,
                        format!(
                            "yaml thermo row has {} values, expected {} ({})",
                            vals.len(),
                            columns.len(),
                            columns.join(" ")
                        ),
                    ));
                }
                rows.push(self.row(i, &vals, &columns)?);
            } else {
                self.note_line(i);
            }
            i += 1;
        }
        self.finish_block(start, i, finished, LineStyle::Yaml, columns, rows)?;
        Ok(i)
    }

    fn multi_block(&mut self, start: usize) -> Result<usize, ReadError> {
        let mut columns: Vec<String> = vec!["Step".into(), "CPU".into()];
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut cur: Option<Vec<f64>> = None;
        let mut i = start;
        let mut finished = false;
        let mut keys_fixed = false;
        while i < self.lines.len() {
            let t = self.lines[i].trim();
            if let Some(f) = block_end(t) {
                finished = f;
                break;
            }
            if is_multi_header(t) {
                if let Some(r) = cur.take() {
                    self.push_multi_row(i, &columns, r, &mut rows)?;
                    keys_fixed = true;
                }
                let w: Vec<&str> = t.split_whitespace().collect();
                // ------------ Step N ----- CPU = t (sec) -------------
                let step = w.get(2).and_then(|s| parse_num(s));
                let cpu = w.get(6).and_then(|s| parse_num(s));
                match (step, cpu) {
                    (Some(s), Some(c)) => cur = Some(vec![s, c]),
                    _ => return Err(self.err(i, "expected '---- Step N ----- CPU = t (sec) ----'")),
                }
            } else if t.contains(" = ") || t.contains("= ") {
                let row = cur.as_mut().ok_or_else(|| {
                    self.err(i, "'Key = value' line outside a multi thermo block")
                })?;
                let w: Vec<&str> = t.split_whitespace().collect();
                if !w.len().is_multiple_of(3) || w.chunks(3).any(|c| c[1] != "=") {
                    return Err(self.err(
                        i,
                        "expected 'Key = value' triples: truncated or corrupt line",
                    ));
                }
                for c in w.chunks(3) {
                    // `thermo_style custom step …` with `line multi` repeats Step after the banner
                    if c[0] == "Step" || c[0] == "CPU" {
                        continue;
                    }
                    let v = parse_num(c[2]).ok_or_else(|| {
                        self.err(i, format!("{}: expected a number, found '{}'", c[0], c[2]))
                    })?;
                    let k = row.len();
                    if keys_fixed {
                        if columns.get(k).map(String::as_str) != Some(c[0]) {
                            return Err(self.err(
                                i,
                                format!("unexpected key '{}' in multi thermo block", c[0]),
                            ));
                        }
                    } else {
                        columns.push(c[0].to_string());
                    }
                    row.push(v);
                }
            } else {
                self.note_line(i);
            }
            i += 1;
        }
        if let Some(r) = cur.take() {
            self.push_multi_row(i.min(self.lines.len() - 1), &columns, r, &mut rows)?;
        }
        self.finish_block(start, i, finished, LineStyle::Multi, columns, rows)?;
        Ok(i)
    }

    fn push_multi_row(
        &self,
        line: usize,
        columns: &[String],
        r: Vec<f64>,
        rows: &mut Vec<Vec<f64>>,
    ) -> Result<(), ReadError> {
        if r.len() != columns.len() {
            return Err(self.err(
                line,
                format!(
                    "multi thermo record has {} values, expected {}: truncated or corrupt",
                    r.len(),
                    columns.len()
                ),
            ));
        }
        rows.push(r);
        Ok(())
    }
}

fn is_multi_header(t: &str) -> bool {
    t.starts_with("----") && t.contains(" Step ") && t.contains("CPU =")
}
