//! Comparing two runs' outputs: thermo columns of every run (per step, or as window averages and
//! standard deviations in `--stats` mode) and per-atom columns of every dump (atoms matched by id),
//! and the report `dmp compare` prints and writes as JSON.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use serde::Serialize;

use super::dumpread::Snapshot;
use super::logread::Log;
use super::window_report::{g, render_windows, zfmt, WindowReport};

/// Tolerances: a value passes if `|a − b| ≤ atol` or `|a − b| ≤ rtol · scale`, where `scale` is
/// the magnitude of the *column*, not of the value: the largest finite `|a|`, `|b|` of that column
/// over the whole run (thermo), over the snapshot (dumps: per-atom columns, and the box bounds as
/// one column), or over the file (text outputs).
///
/// Why the column's magnitude: round-off in a computed quantity is relative to the terms it is
/// built from, so a column that passes through zero (`Press`, a momentum, a signed force) carries
/// errors of its typical size even at its small values, and dividing by the value itself would
/// fail correct runs there. And why not a fixed absolute floor: a fixed `atol` means nothing
/// without units — 1e-14 is below round-off for LJ pressures but above every value of an SI
/// kinetic energy of order 1e-11 J, so it silently turned `rtol` into a pass for whole columns.
/// Scaling by the column makes `rtol` mean "relative to what this column measures" in every
/// unit system. `atol` (0 by default) remains for an explicit, user-chosen floor.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            rtol: 1e-10,
            atol: 0.0,
        }
    }
}

impl Tolerance {
    /// Relative tolerance `rtol` against the column's magnitude, no absolute floor.
    pub fn rel(rtol: f64) -> Self {
        Tolerance { rtol, atol: 0.0 }
    }
}

/// The largest finite magnitude among `values`: the scale a column's differences are measured
/// against (see [`Tolerance`]).
pub fn column_scale<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    values
        .into_iter()
        .map(|v| v.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
}

/// Thermo columns that measure the machine, not the physics.
pub const UNCOMPARED_COLUMNS: &[&str] =
    &["CPU", "T/CPU", "S/CPU", "CPULeft", "Cpuremain", "CPUleft"];

/// Where a value first went over tolerance.
#[derive(Debug, Clone, Serialize)]
pub struct FailAt {
    /// 1-based run index (thermo only).
    pub run: Option<usize>,
    pub step: i64,
    /// Atom id (dumps only).
    pub atom: Option<i64>,
    /// `--stats`: the window's step range.
    pub window: Option<String>,
    pub a: f64,
    pub b: f64,
}

/// Result for one column of one source (`thermo` or a dump file name).
#[derive(Debug, Clone, Serialize)]
pub struct ColumnDiff {
    pub source: String,
    pub column: String,
    pub compared: usize,
    pub max_abs: f64,
    pub max_rel: f64,
    /// Window mode (`--window-steps`/`--window-time`): the largest difference in pooled
    /// standard deviations over the windows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_sd: Option<f64>,
    pub first_fail: Option<FailAt>,
    pub pass: bool,
}

impl ColumnDiff {
    pub fn new(source: &str, column: &str) -> Self {
        ColumnDiff {
            source: source.to_string(),
            column: column.to_string(),
            compared: 0,
            max_abs: 0.0,
            max_rel: 0.0,
            max_sd: None,
            first_fail: None,
            pass: true,
        }
    }

    /// Adds one comparison; `scale` is the magnitude the difference is measured against.
    pub fn add(
        &mut self,
        a: f64,
        b: f64,
        scale: f64,
        tol: &Tolerance,
        at: impl FnOnce() -> FailAt,
    ) {
        self.compared += 1;
        let (abs, rel) = if a.is_nan() && b.is_nan() || a == b {
            (0.0, 0.0)
        } else if !a.is_finite() || !b.is_finite() {
            (f64::INFINITY, f64::INFINITY)
        } else {
            let abs = (a - b).abs();
            (abs, if scale > 0.0 { abs / scale } else { 0.0 })
        };
        if abs > self.max_abs || abs.is_nan() {
            self.max_abs = abs;
        }
        if rel > self.max_rel {
            self.max_rel = rel;
        }
        if !(abs <= tol.atol || abs <= tol.rtol * scale) {
            self.pass = false;
            if self.first_fail.is_none() {
                self.first_fail = Some(at());
            }
        }
    }
}

/// Wall time of both engines.
#[derive(Debug, Clone, Serialize)]
pub struct Timing {
    pub a_seconds: f64,
    pub b_seconds: f64,
    /// b / a (e.g. lammps time / native time: > 1 means the first engine is faster).
    pub ratio: f64,
}

/// The whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// `per-step` or `stats`.
    pub mode: String,
    pub tolerance: Tolerance,
    pub a_label: String,
    pub b_label: String,
    pub columns: Vec<ColumnDiff>,
    /// Things that made a comparison impossible (step/atom/column set mismatches, failed engines).
    pub problems: Vec<String>,
    pub notes: Vec<String>,
    pub timing: Option<Timing>,
    /// Window mode: every window's means and standard deviations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<WindowReport>,
    pub pass: bool,
    pub exit_code: i32,
}

impl Report {
    pub fn new(mode: &str, tolerance: Tolerance, a_label: &str, b_label: &str) -> Self {
        Report {
            mode: mode.to_string(),
            tolerance,
            a_label: a_label.to_string(),
            b_label: b_label.to_string(),
            columns: Vec::new(),
            problems: Vec::new(),
            notes: Vec::new(),
            timing: None,
            windows: None,
            pass: false,
            exit_code: 2,
        }
    }

    /// Sets `pass` and `exit_code` (0 within tolerance, 1 not, 2 when comparison was impossible).
    pub fn finish(&mut self) {
        let all = self.columns.iter().all(|c| c.pass);
        self.pass = self.problems.is_empty() && all;
        self.exit_code = if !self.problems.is_empty() {
            2
        } else if all {
            0
        } else {
            1
        };
    }

    /// The human-readable table.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "mode: {} (rtol {:e} of each column's magnitude, atol {:e}; A = {}, B = {})",
            match (&self.windows, self.mode.as_str()) {
                (Some(w), _) => format!(
                    "windows: means and standard deviations over {} of the joined runs, agreeing within tolerance or within {} pooled sd",
                    w.spec.describe(),
                    g(w.spec.spread)
                ),
                (None, "stats") => "stats: window means and standard deviations".to_string(),
                _ => "per-step values".to_string(),
            },
            self.tolerance.rtol,
            self.tolerance.atol,
            self.a_label,
            self.b_label
        );
        let mut sources: Vec<&str> = Vec::new();
        for c in &self.columns {
            if !sources.contains(&c.source.as_str()) {
                sources.push(&c.source);
            }
        }
        for src in sources {
            let cols: Vec<&ColumnDiff> = self.columns.iter().filter(|c| c.source == src).collect();
            let n = cols.iter().map(|c| c.compared).max().unwrap_or(0);
            let what = if self.windows.is_some() && src == "thermo" {
                "windows"
            } else {
                "values"
            };
            let _ = writeln!(s, "\n{src} ({n} {what} per column)");
            let w = cols
                .iter()
                .map(|c| c.column.len())
                .max()
                .unwrap_or(6)
                .max(6);
            let with_sd = cols.iter().any(|c| c.max_sd.is_some());
            let _ = writeln!(
                s,
                "  {:<w$}  {:>12}  {:>12}{}  first over tolerance",
                "column",
                "max abs",
                "max rel",
                if with_sd { "  max |d|/sd" } else { "" }
            );
            for c in cols {
                let first = match &c.first_fail {
                    None => "-".to_string(),
                    Some(f) => {
                        let mut t = String::new();
                        if let Some(r) = f.run {
                            let _ = write!(t, "run {r} ");
                        }
                        match &f.window {
                            // text outputs name their line ("line 12")
                            Some(win) if win.starts_with("line ") => {
                                let _ = write!(t, "{win}");
                            }
                            Some(win) => {
                                let _ = write!(t, "window {win}");
                            }
                            None => {
                                let _ = write!(t, "step {}", f.step);
                            }
                        }
                        if let Some(id) = f.atom {
                            let _ = write!(t, " atom {id}");
                        }
                        let _ = write!(t, " (A {:e}, B {:e})", f.a, f.b);
                        t
                    }
                };
                let sd = match c.max_sd {
                    Some(z) if with_sd => format!("  {:>11}", zfmt(z)),
                    _ if with_sd => format!("  {:>11}", "-"),
                    _ => String::new(),
                };
                let _ = writeln!(
                    s,
                    "  {:<w$}  {:>12}  {:>12}{}  {}{}",
                    c.column,
                    sci(c.max_abs),
                    sci(c.max_rel),
                    sd,
                    first,
                    if c.pass { "" } else { "  FAIL" }
                );
            }
        }
        if let Some(w) = &self.windows {
            render_windows(w, &self.a_label, &self.b_label, &mut s);
        }
        for n in &self.notes {
            let _ = writeln!(s, "note: {n}");
        }
        for p in &self.problems {
            let _ = writeln!(s, "cannot compare: {p}");
        }
        if let Some(t) = &self.timing {
            let _ = writeln!(
                s,
                "\nwall time: {} {:.3} s, {} {:.3} s, ratio {}/{} = {:.3}",
                self.a_label,
                t.a_seconds,
                self.b_label,
                t.b_seconds,
                self.b_label,
                self.a_label,
                t.ratio
            );
        }
        let failing: Vec<String> = self
            .columns
            .iter()
            .filter(|c| !c.pass)
            .map(|c| format!("{}:{}", c.source, c.column))
            .collect();
        let verdict = match self.exit_code {
            0 => "PASS: all compared values within tolerance".to_string(),
            1 => format!(
                "FAIL: {} column(s) over tolerance: {}",
                failing.len(),
                failing.join(", ")
            ),
            _ => "ERROR: comparison impossible (see above)".to_string(),
        };
        let _ = writeln!(s, "\n{verdict}");
        s
    }
}

/// Adds a column's result to `out`, merging with an earlier entry of the same source and name.
pub fn merge(out: &mut Vec<ColumnDiff>, d: ColumnDiff) {
    if let Some(e) = out
        .iter_mut()
        .find(|e| e.source == d.source && e.column == d.column)
    {
        e.compared += d.compared;
        e.max_abs = e.max_abs.max(d.max_abs);
        e.max_rel = e.max_rel.max(d.max_rel);
        e.max_sd = match (e.max_sd, d.max_sd) {
            (Some(x), Some(y)) => Some(x.max(y)),
            (x, y) => x.or(y),
        };
        if e.first_fail.is_none() {
            e.first_fail = d.first_fail;
        }
        e.pass &= d.pass;
    } else {
        out.push(d);
    }
}

/// The columns only `a` has and those only `b` has, each in its own order.
pub(super) fn columns_only<'s>(
    a: impl Iterator<Item = &'s String>,
    b: impl Iterator<Item = &'s String>,
) -> (Vec<&'s str>, Vec<&'s str>) {
    let (a, b): (Vec<&String>, Vec<&String>) = (a.collect(), b.collect());
    let (sa, sb): (BTreeSet<&String>, BTreeSet<&String>) =
        (a.iter().copied().collect(), b.iter().copied().collect());
    let only = |v: &[&'s String], other: &BTreeSet<&String>| -> Vec<&'s str> {
        v.iter()
            .filter(|c| !other.contains(*c))
            .map(|c| c.as_str())
            .collect()
    };
    (only(&a, &sb), only(&b, &sa))
}

/// Mean and (population) standard deviation; (0, 0) for no values.
pub(super) fn mean_std(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
    (m, var.sqrt())
}

/// Compares the thermo output of two logs into `rep`. `stats = Some(w)` compares the mean and
/// standard deviation over `w` step windows per run instead of per-step values.
pub fn compare_logs(a: &Log, b: &Log, tol: &Tolerance, stats: Option<usize>, rep: &mut Report) {
    let src = "thermo";
    if a.runs.len() != b.runs.len() {
        rep.problems.push(format!(
            "{} has {} thermo runs, {} has {}",
            rep.a_label,
            a.runs.len(),
            rep.b_label,
            b.runs.len()
        ));
    }
    for (ri, (ra, rb)) in a.runs.iter().zip(&b.runs).enumerate() {
        let run = ri + 1;
        let keep = |c: &String| c != "Step" && !UNCOMPARED_COLUMNS.contains(&c.as_str());
        let ca: Vec<&String> = ra.columns.iter().filter(|c| keep(c)).collect();
        let cb: BTreeSet<&String> = rb.columns.iter().filter(|c| keep(c)).collect();
        let (only_a, only_b) = columns_only(ca.iter().copied(), cb.iter().copied());
        if !only_a.is_empty() || !only_b.is_empty() {
            rep.problems.push(format!(
                "run {run}: thermo columns differ (only in {}: [{}]; only in {}: [{}])",
                rep.a_label,
                only_a.join(" "),
                rep.b_label,
                only_b.join(" ")
            ));
        }
        let steps_a: Vec<i64> = ra
            .steps()
            .unwrap_or_else(|| (0..ra.rows.len() as i64).collect());
        let steps_b: Vec<i64> = rb
            .steps()
            .unwrap_or_else(|| (0..rb.rows.len() as i64).collect());
        match stats {
            None => {
                if steps_a != steps_b {
                    let k = steps_a
                        .iter()
                        .zip(&steps_b)
                        .position(|(x, y)| x != y)
                        .unwrap_or(steps_a.len().min(steps_b.len()));
                    rep.problems.push(format!(
                        "run {run}: thermo steps differ: {} has {} rows, {} has {}; first difference at row {} ({} step {}, {} step {})",
                        rep.a_label,
                        steps_a.len(),
                        rep.b_label,
                        steps_b.len(),
                        k + 1,
                        rep.a_label,
                        steps_a.get(k).map_or("none".into(), |s| s.to_string()),
                        rep.b_label,
                        steps_b.get(k).map_or("none".into(), |s| s.to_string())
                    ));
                    continue;
                }
                for c in ca.iter().filter(|c| cb.contains(*c)) {
                    let (ia, ib) = (ra.col(c).unwrap_or(0), rb.col(c).unwrap_or(0));
                    let mut d = ColumnDiff::new(src, c);
                    // the column's magnitude over the run (see Tolerance)
                    let scale = column_scale(
                        ra.rows
                            .iter()
                            .map(|r| &r[ia])
                            .chain(rb.rows.iter().map(|r| &r[ib])),
                    );
                    for (k, (xa, xb)) in ra.rows.iter().zip(&rb.rows).enumerate() {
                        let (va, vb) = (xa[ia], xb[ib]);
                        d.add(va, vb, scale, tol, || FailAt {
                            run: Some(run),
                            step: steps_a[k],
                            atom: None,
                            window: None,
                            a: va,
                            b: vb,
                        });
                    }
                    merge(&mut rep.columns, d);
                }
            }
            Some(w) => {
                let (Some(&s0), Some(&s1)) = (steps_a.first(), steps_a.last()) else {
                    continue;
                };
                if steps_b.first() != Some(&s0) || steps_b.last() != Some(&s1) {
                    rep.problems.push(format!(
                        "run {run}: thermo step ranges differ ({} {}..{}, {} {:?}..{:?})",
                        rep.a_label,
                        s0,
                        s1,
                        rep.b_label,
                        steps_b.first(),
                        steps_b.last()
                    ));
                    continue;
                }
                let w = w.max(1) as i64;
                let len = (s1 - s0).max(1);
                let win_of = |s: i64| (((s - s0) * w) / len).min(w - 1);
                for c in ca.iter().filter(|c| cb.contains(*c)) {
                    let (ia, ib) = (ra.col(c).unwrap_or(0), rb.col(c).unwrap_or(0));
                    let mut dm = ColumnDiff::new(src, &format!("mean({c})"));
                    let mut ds = ColumnDiff::new(src, &format!("std({c})"));
                    for k in 0..w {
                        let va: Vec<f64> = ra
                            .rows
                            .iter()
                            .zip(&steps_a)
                            .filter(|(_, s)| win_of(**s) == k)
                            .map(|(r, _)| r[ia])
                            .collect();
                        let vb: Vec<f64> = rb
                            .rows
                            .iter()
                            .zip(&steps_b)
                            .filter(|(_, s)| win_of(**s) == k)
                            .map(|(r, _)| r[ib])
                            .collect();
                        if va.is_empty() || vb.is_empty() {
                            continue;
                        }
                        let (ma, sa_) = mean_std(&va);
                        let (mb, sb_) = mean_std(&vb);
                        let lo = s0 + k * len / w;
                        let hi = if k == w - 1 {
                            s1
                        } else {
                            s0 + (k + 1) * len / w
                        };
                        let win = format!("steps {lo}-{hi}");
                        let sc = ma.abs().max(mb.abs());
                        dm.add(ma, mb, sc, tol, || FailAt {
                            run: Some(run),
                            step: lo,
                            atom: None,
                            window: Some(win.clone()),
                            a: ma,
                            b: mb,
                        });
                        // a standard deviation is measured against the mean's magnitude too, so that
                        // a near-constant column does not fail on noise-level spreads
                        let scs = sa_.max(sb_).max(sc);
                        ds.add(sa_, sb_, scs, tol, || FailAt {
                            run: Some(run),
                            step: lo,
                            atom: None,
                            window: Some(win),
                            a: sa_,
                            b: sb_,
                        });
                    }
                    merge(&mut rep.columns, dm);
                    merge(&mut rep.columns, ds);
                }
            }
        }
    }
}

/// Compares the snapshots of one dump (file or pattern) `name` from both runs into `rep`.
/// Per-atom differences are scaled by the column's largest magnitude in that snapshot.
pub fn compare_dumps(
    name: &str,
    a: &[Snapshot],
    b: &[Snapshot],
    tol: &Tolerance,
    stats: bool,
    rep: &mut Report,
) {
    let sa: Vec<i64> = a.iter().map(|s| s.step).collect();
    let sb: Vec<i64> = b.iter().map(|s| s.step).collect();
    if sa != sb {
        rep.problems.push(format!(
            "dump {name}: snapshot steps differ ({} {:?}, {} {:?})",
            rep.a_label,
            abbreviate(&sa),
            rep.b_label,
            abbreviate(&sb)
        ));
        return;
    }
    let src = format!("dump {name}");
    for (x, y) in a.iter().zip(b) {
        let keep = |c: &String| c != "id";
        let ca: Vec<&String> = x.columns.iter().filter(|c| keep(c)).collect();
        let cb: BTreeSet<&String> = y.columns.iter().filter(|c| keep(c)).collect();
        if ca.len() != cb.len() || ca.iter().any(|c| !cb.contains(*c)) {
            rep.problems.push(format!(
                "dump {name} step {}: columns differ ({} [{}], {} [{}])",
                x.step,
                rep.a_label,
                x.columns.join(" "),
                rep.b_label,
                y.columns.join(" ")
            ));
            return;
        }
        // pair rows: by atom id when both have ids, else by order
        let pairs: Vec<(usize, usize, Option<i64>)> = match (x.id_index(), y.id_index()) {
            (Ok(ia), Ok(ib)) => {
                let ids_a: BTreeSet<i64> = ia.keys().copied().collect();
                let ids_b: BTreeSet<i64> = ib.keys().copied().collect();
                if ids_a != ids_b {
                    let only_a: Vec<i64> = ids_a.difference(&ids_b).copied().take(5).collect();
                    let only_b: Vec<i64> = ids_b.difference(&ids_a).copied().take(5).collect();
                    rep.problems.push(format!(
                        "dump {name} step {}: atom sets differ ({} has {} atoms, {} has {}; only in {}: {:?}; only in {}: {:?})",
                        x.step,
                        rep.a_label,
                        ids_a.len(),
                        rep.b_label,
                        ids_b.len(),
                        rep.a_label,
                        only_a,
                        rep.b_label,
                        only_b
                    ));
                    return;
                }
                ids_a.iter().map(|id| (ia[id], ib[id], Some(*id))).collect()
            }
            (Err(e), _) | (_, Err(e)) if x.col("id").is_some() && y.col("id").is_some() => {
                rep.problems.push(e.to_string());
                return;
            }
            _ => {
                if x.rows.len() != y.rows.len() {
                    rep.problems.push(format!(
                        "dump {name} step {}: {} atoms vs {} and no id column to match them",
                        x.step,
                        x.rows.len(),
                        y.rows.len()
                    ));
                    return;
                }
                (0..x.rows.len()).map(|k| (k, k, None)).collect()
            }
        };
        // box bounds as one pseudo-column
        let mut bd = ColumnDiff::new(&src, "box");
        let mut bva: Vec<f64> = x.bbox.lo.iter().chain(&x.bbox.hi).copied().collect();
        let mut bvb: Vec<f64> = y.bbox.lo.iter().chain(&y.bbox.hi).copied().collect();
        bva.extend(x.bbox.tilt.unwrap_or_default());
        bvb.extend(y.bbox.tilt.unwrap_or_default());
        let bscale = column_scale(bva.iter().chain(&bvb));
        for (va, vb) in bva.into_iter().zip(bvb) {
            bd.add(va, vb, bscale, tol, || FailAt {
                run: None,
                step: x.step,
                atom: None,
                window: None,
                a: va,
                b: vb,
            });
        }
        merge(&mut rep.columns, bd);
        for c in ca {
            let (ia, ib) = (x.col(c).unwrap_or(0), y.col(c).unwrap_or(0));
            if stats {
                let va: Vec<f64> = x.rows.iter().map(|r| r[ia]).collect();
                let vb: Vec<f64> = y.rows.iter().map(|r| r[ib]).collect();
                let (ma, sda) = mean_std(&va);
                let (mb, sdb) = mean_std(&vb);
                let mut dm = ColumnDiff::new(&src, &format!("mean({c})"));
                let mut ds = ColumnDiff::new(&src, &format!("std({c})"));
                let sc = ma.abs().max(mb.abs());
                dm.add(ma, mb, sc, tol, || FailAt {
                    run: None,
                    step: x.step,
                    atom: None,
                    window: None,
                    a: ma,
                    b: mb,
                });
                ds.add(sda, sdb, sda.max(sdb).max(sc), tol, || FailAt {
                    run: None,
                    step: x.step,
                    atom: None,
                    window: None,
                    a: sda,
                    b: sdb,
                });
                merge(&mut rep.columns, dm);
                merge(&mut rep.columns, ds);
                continue;
            }
            let scale = column_scale(
                x.rows
                    .iter()
                    .map(|r| &r[ia])
                    .chain(y.rows.iter().map(|r| &r[ib])),
            );
            let mut d = ColumnDiff::new(&src, c);
            let period = periodic_length(x, c);
            for &(ka, kb, id) in &pairs {
                let (va, vb) = (x.rows[ka][ia], y.rows[kb][ib]);
                // an atom on a periodic face may be wrapped by one engine only: compare the
                // minimum-image difference (vb moved by whole periods to sit nearest va)
                let vb_img = match period {
                    Some(l) if va.is_finite() && vb.is_finite() => {
                        let dd = va - vb;
                        let shift = (dd / l).round();
                        if shift != 0.0 {
                            vb + shift * l
                        } else {
                            vb
                        }
                    }
                    _ => vb,
                };
                d.add(va, vb_img, scale, tol, || FailAt {
                    run: None,
                    step: x.step,
                    atom: id,
                    window: None,
                    a: va,
                    b: vb,
                });
            }
            merge(&mut rep.columns, d);
        }
    }
}

/// The period of a coordinate column in a periodic dimension, for minimum-image comparison:
/// `x`/`y`/`z` (wrapped box coordinates, orthogonal boxes only) get the box length of a `pp`
/// dimension, `xs`/`ys`/`zs` (scaled, also triclinic) get 1. Unwrapped (`xu`, `xsu` …) and
/// non-periodic dimensions get `None`.
pub fn periodic_length(snap: &Snapshot, column: &str) -> Option<f64> {
    let (dim, scaled) = match column {
        "x" => (0, false),
        "y" => (1, false),
        "z" => (2, false),
        "xs" => (0, true),
        "ys" => (1, true),
        "zs" => (2, true),
        _ => return None,
    };
    let flag = snap.bbox.boundary.get(dim)?;
    if !flag.starts_with('p') {
        return None;
    }
    if scaled {
        return Some(1.0);
    }
    if snap.bbox.tilt.is_some() {
        return None;
    }
    let l = snap.bbox.hi[dim] - snap.bbox.lo[dim];
    (l.is_finite() && l > 0.0).then_some(l)
}

fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.3e}")
    }
}

fn abbreviate(v: &[i64]) -> String {
    if v.len() <= 8 {
        format!("{v:?}")
    } else {
        format!(
            "[{}, {}, {}, …, {}] ({} snapshots)",
            v[0],
            v[1],
            v[2],
            v[v.len() - 1],
            v.len()
        )
    }
}
