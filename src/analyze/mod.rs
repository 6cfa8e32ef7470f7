//! `dmp analyze release|shear|fit …`: the study's post-processing, reading dmp's or LAMMPS's
//! outputs alike (fix ave/time files, logs, text dumps), writing CSV and PNG + SVG plots.
//!
//! - [`release`]: released fraction and undissolved tablet particles against t and τ = t/t0.
//! - [`shear`]: the shear rate on the tablet particles from the SPH velocity gradient of the
//!   surrounding fluid (estimator in the module doc and docs/reproduction.md).
//! - [`fit`]: mass flow φ* per run, φ* = ε D^α per X with its uncertainty, Pe = N d²/D and the
//!   X that best matches an experimental (Pe, φ) point.
//! - [`study`]: the main job, the coarse mini-USP II dissolution end to end (`dmp study`).

pub mod batch;
pub mod batch_summary;
pub mod fit;
pub mod midplane;
pub mod paraview;
pub mod plot;
pub mod ratio;
pub mod release;
pub mod resume;
pub mod runinfo;
pub mod shear;
pub mod study;

use crate::compare::logread;
use std::path::{Path, PathBuf};

pub const USAGE: &str = "\
Usage: dmp analyze release FILE [--t0 S] [--mass KG] [--out DIR]
       dmp analyze shear DUMP... [--tablet-type T] [--fluid-type T[,T]] [--h H] [--t0 S] [--out DIR]
       dmp analyze fit --run X D FILE [--run X D FILE]... [--points CSV] [--mass KG]
                       [--rpm N] [--d M] [--exp PE PHI] [--out DIR]
       dmp analyze midplane DUMP... [--from S] [--bin M] [--dt S] [--out DIR]
       dmp analyze ratio --ref NAME FILE --run NAME FILE... [--at F,..|--at-tau T] [--t0 S] [--out DIR]
FILE: a fix ave/time file, a log (log.lammps of lmp or dmp) or a CSV with a header line.
Every command writes CSV and PNG + SVG plots into --out (default: the current folder).";

/// `dmp analyze …` (args after `analyze`). Returns the exit status.
pub fn main(args: &[String]) -> i32 {
    let r = match args.first().map(String::as_str) {
        Some("release") => release::main(&args[1..]),
        Some("shear") => shear::main(&args[1..]),
        Some("fit") => fit::main(&args[1..]),
        Some("midplane") => midplane::main(&args[1..]),
        Some("ratio") => ratio::main(&args[1..]),
        Some("-h") | Some("--help") | Some("help") => {
            println!("{USAGE}");
            return 0;
        }
        Some(other) => Err(format!(
            "unknown analysis '{other}'{}: expected release, shear, fit, midplane or ratio",
            crate::api::suggest(other, ["release", "shear", "fit", "midplane", "ratio"])
                .map(|s| format!(" (did you mean '{s}'?)"))
                .unwrap_or_default()
        )),
        None => Err("dmp analyze needs an analysis: release, shear, fit, midplane or ratio".into()),
    };
    match r {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("ERROR: {e}\n{USAGE}");
            2
        }
    }
}

/// Options after the positional arguments: `--key value…`.
#[derive(Debug, Default)]
pub struct Opts {
    pub positional: Vec<String>,
    pub kv: Vec<(String, Vec<String>)>,
}

impl Opts {
    /// `nvals`: how many values each known option takes.
    pub fn parse(args: &[String], nvals: &[(&str, usize)]) -> Result<Opts, String> {
        let mut o = Opts::default();
        let mut i = 0;
        while i < args.len() {
            let a = &args[i];
            if let Some(k) = a.strip_prefix("--") {
                let n = nvals
                    .iter()
                    .find(|(name, _)| *name == k)
                    .map(|x| x.1)
                    .ok_or_else(|| {
                        let names: Vec<&str> = nvals.iter().map(|x| x.0).collect();
                        match crate::api::suggest(k, names) {
                            Some(s) => format!("unknown option --{k}; did you mean --{s}?"),
                            None => format!("unknown option --{k}"),
                        }
                    })?;
                if n > 0 && i + n >= args.len() {
                    return Err(format!("--{k} needs {n} value(s)"));
                }
                o.kv.push((k.to_string(), args[i + 1..i + 1 + n].to_vec()));
                i += 1 + n;
            } else {
                o.positional.push(a.clone());
                i += 1;
            }
        }
        Ok(o)
    }
    pub fn get(&self, k: &str) -> Option<&str> {
        self.kv
            .iter()
            .rev()
            .find(|(n, _)| n == k)
            .and_then(|(_, v)| v.first().map(String::as_str))
    }
    pub fn all(&self, k: &str) -> Vec<&Vec<String>> {
        self.kv
            .iter()
            .filter(|(n, _)| n == k)
            .map(|x| &x.1)
            .collect()
    }
    pub fn num(&self, k: &str) -> Result<Option<f64>, String> {
        match self.get(k) {
            None => Ok(None),
            Some(s) => num(s, k).map(Some),
        }
    }
    pub fn out_dir(&self) -> Result<PathBuf, String> {
        let d = PathBuf::from(self.get("out").unwrap_or("."));
        std::fs::create_dir_all(&d).map_err(|e| format!("cannot create {}: {e}", d.display()))?;
        Ok(d)
    }
}

pub fn num(s: &str, what: &str) -> Result<f64, String> {
    logread::parse_num(s)
        .or_else(|| s.parse().ok())
        .ok_or_else(|| format!("{what}: '{s}' is not a number"))
}

/// A table of named numeric columns read from any of the supported files.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn col(&self, names: &[&str]) -> Option<usize> {
        names
            .iter()
            .find_map(|n| self.columns.iter().position(|c| c.eq_ignore_ascii_case(n)))
    }
    pub fn column(&self, i: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// Parse a fix ave/time file (global values, `ave one` layout): comment lines, the header
/// `# TimeStep name…`, then one row per output.
pub fn parse_ave_time(text: &str) -> Option<Table> {
    let mut t = Table::default();
    for line in text.lines() {
        let l = line.trim();
        if let Some(h) = l.strip_prefix('#') {
            let h = h.trim();
            if h.starts_with("TimeStep") {
                t.columns = h.split_whitespace().map(String::from).collect();
            }
            continue;
        }
        if l.is_empty() || t.columns.is_empty() {
            continue;
        }
        let v: Option<Vec<f64>> = l.split_whitespace().map(logread::parse_num).collect();
        let v = v?;
        if v.len() != t.columns.len() {
            return None;
        }
        t.rows.push(v);
    }
    (!t.columns.is_empty()).then_some(t)
}

/// Parse a CSV with a header line.
pub fn parse_csv(text: &str) -> Option<Table> {
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let head = lines.next()?;
    let columns: Vec<String> = head.split(',').map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    for l in lines {
        let v: Option<Vec<f64>> = l.split(',').map(|s| logread::parse_num(s.trim())).collect();
        let v = v?;
        if v.len() != columns.len() {
            return None;
        }
        rows.push(v);
    }
    Some(Table { columns, rows })
}

/// Thermo output of a log: the runs that have all of `need` (any spelling in each group),
/// concatenated in order; a row repeating the previous step (run boundaries) is dropped.
pub fn table_from_log(log: &logread::Log, need: &[&[&str]]) -> Option<Table> {
    let mut out: Option<Table> = None;
    for run in &log.runs {
        let has = need.iter().all(|g| {
            g.iter()
                .any(|n| run.columns.iter().any(|c| c.eq_ignore_ascii_case(n)))
        });
        if !has {
            continue;
        }
        let t = out.get_or_insert_with(|| Table {
            columns: run.columns.clone(),
            rows: vec![],
        });
        let idx: Vec<Option<usize>> = t
            .columns
            .iter()
            .map(|c| run.columns.iter().position(|d| d == c))
            .collect();
        for r in &run.rows {
            let row: Vec<f64> = idx
                .iter()
                .map(|i| i.map(|i| r[i]).unwrap_or(f64::NAN))
                .collect();
            if t.rows.last().map(|l| l == &row).unwrap_or(false) {
                continue;
            }
            t.rows.push(row);
        }
    }
    out
}

/// Read a time series from a fix ave/time file, a CSV, or a log.
pub fn read_table(path: &Path, need: &[&[&str]]) -> Result<Table, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if text.starts_with("# Time-averaged") || text.lines().any(|l| l.starts_with("# TimeStep")) {
        return parse_ave_time(&text)
            .ok_or_else(|| format!("{}: not a readable fix ave/time file", path.display()));
    }
    if let Ok(log) = logread::parse_log(&text, &path.display().to_string()) {
        if let Some(t) = table_from_log(&log, need) {
            return Ok(t);
        }
    }
    if let Some(t) = parse_csv(&text) {
        if !t.rows.is_empty() {
            return Ok(t);
        }
    }
    Err(format!(
        "{}: no table with the columns {:?} (a fix ave/time file, a log with thermo output, or a CSV)",
        path.display(),
        need
    ))
}

/// Write a CSV: header and rows (full precision).
/// Every snapshot of the dumps named (each a file, or a pattern with `*`), in order.
pub fn read_dumps(paths: &[String]) -> Result<Vec<crate::compare::Snapshot>, String> {
    let mut snaps = Vec::new();
    for f in paths {
        let s = if f.contains('*') {
            crate::compare::read_dump_pattern(f)
        } else {
            crate::compare::read_dump(f)
        }
        .map_err(|e| e.to_string())?;
        snaps.extend(s);
    }
    Ok(snaps)
}

pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<(), String> {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let v: Vec<String> = r.iter().map(|x| format!("{x}")).collect();
        s.push_str(&v.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn ave_time_and_csv() {
        let t = parse_ave_time(
            "# Time-averaged data for fix rel\n# TimeStep v_time v_released c_ntab\n0 0 0 582\n20 0.0072 2.5e-05 582\n",
        )
        .unwrap();
        assert_eq!(t.columns, ["TimeStep", "v_time", "v_released", "c_ntab"]);
        assert_eq!(t.rows[1], vec![20.0, 0.0072, 2.5e-5, 582.0]);
        assert_eq!(t.col(&["time", "v_time"]), Some(1));
        let c = parse_csv("a,b\n1,2\n3,4e-3\n").unwrap();
        assert_eq!(c.rows, vec![vec![1.0, 2.0], vec![3.0, 4e-3]]);
    }
    #[test]
    fn opts() {
        let a: Vec<String> = "f.txt --t0 90 --run 0.1 8e-6 a.txt --run 0.35 8e-7 b.txt"
            .split_whitespace()
            .map(String::from)
            .collect();
        let o = Opts::parse(&a, &[("t0", 1), ("run", 3)]).unwrap();
        assert_eq!(o.positional, ["f.txt"]);
        assert_eq!(o.num("t0").unwrap(), Some(90.0));
        assert_eq!(o.all("run").len(), 2);
        assert!(Opts::parse(&["--t9".to_string()], &[("t0", 1)]).is_err());
        assert!(Opts::parse(&["--t0".to_string()], &[("t0", 1)]).is_err());
    }
}
