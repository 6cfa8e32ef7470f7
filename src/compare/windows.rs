//! `dmp compare --window-steps N` / `--window-time T`: the thermo rows of all runs of a log joined
//! into one series, cut into fixed windows of steps or of simulated time, and the two logs
//! compared window by window (mean and standard deviation of every thermo column).
//!
//! Joining: runs are taken in log order. A run whose first row is at the step (with
//! `--window-time`: the time) of the previous run's last row repeats that row (LAMMPS prints the
//! boundary step at the end of one run and the start of the next): the repeat is dropped, the
//! row that closed the earlier run is kept. A run that starts *below* the previous run's last
//! step or time (`reset_timestep` backwards, which also restarts the time at 0) begins a new
//! *part*; parts are compared part by part (part 1 of A with part 1 of B, …).
//!
//! Windows: window k of a part holds the rows with `k·N ≤ key < (k+1)·N` (key: the step, or the
//! time with a relative slack of 1e-9 so a printed 0.52 lands in the window that starts at 0.52).
//! Windows are aligned to multiples of N, not to a part's first row, so logs that start at
//! different steps still line up. Only the key range both logs cover is compared (a log that
//! ran longer has its extra rows left out, and the report says so). When the range's last row
//! falls alone in a window (a run that ends at a multiple of N), it joins the window before.
//!
//! Verdict: a window's mean (and its standard deviation) of a column agrees if the two differ by
//! no more than the tolerance of `--stats` (atol, or rtol × the larger mean's magnitude) *or* by
//! no more than K pooled standard deviations, `|a − b| ≤ K·√((sd_a² + sd_b²)/2)` (`--spread K`,
//! default 2): two runs that agree to the bit pass on the first, two trajectories of the same
//! chaotic system on the second.

use std::collections::BTreeMap;

use super::diff::{
    columns_only, mean_std, merge, ColumnDiff, FailAt, Report, Tolerance, UNCOMPARED_COLUMNS,
};
use super::logread::Log;
pub use super::window_report::{
    g, render_windows, zfmt, Window, WindowColumn, WindowKey, WindowReport, WindowSpec,
};

/// One log's thermo rows joined over its runs: parts of (key, values by column) rows.
#[derive(Debug, Default)]
struct Series {
    /// Column names in first-seen order (no Step/CPU columns; the key column is kept as a value
    /// when it is `Time` under step windows, and the reverse).
    columns: Vec<String>,
    parts: Vec<Vec<(f64, BTreeMap<usize, f64>)>>,
    dropped: usize,
}

fn join_runs(log: &Log, spec: &WindowSpec) -> Result<Series, String> {
    let key_col = spec.key_column();
    let mut s = Series::default();
    let mut col_ix: BTreeMap<String, usize> = BTreeMap::new();
    let mut last: Option<(f64, Option<f64>)> = None; // (key, step) of the last kept row
    for (ri, run) in log.runs.iter().enumerate() {
        if run.rows.is_empty() {
            continue;
        }
        let Some(ik) = run.col(key_col) else {
            return Err(format!(
                "{}: run {} (thermo header at line {}) has no {key_col} column{}",
                log.file,
                ri + 1,
                run.line,
                if spec.key == WindowKey::Time {
                    " (add the keyword time to thermo_style custom, or use --window-steps)"
                } else {
                    ""
                }
            ));
        };
        let istep = run.col("Step");
        let mut ids = Vec::with_capacity(run.columns.len());
        for c in &run.columns {
            if c == "Step" || c == key_col || UNCOMPARED_COLUMNS.contains(&c.as_str()) {
                ids.push(None);
                continue;
            }
            let n = col_ix.len();
            let id = *col_ix.entry(c.clone()).or_insert_with(|| {
                s.columns.push(c.clone());
                n
            });
            ids.push(Some(id));
        }
        for (k, row) in run.rows.iter().enumerate() {
            let key = row[ik];
            if !key.is_finite() {
                return Err(format!(
                    "{}: run {}: {key_col} is {key} in thermo row {}",
                    log.file,
                    ri + 1,
                    k + 1
                ));
            }
            let step = istep.map(|i| row[i]);
            if let Some((lk, ls)) = last {
                // the boundary row a new run repeats: same step (or, without a Step column, key)
                let same = match (step, ls) {
                    (Some(a), Some(b)) => a == b,
                    _ => key == lk,
                };
                if k == 0 && same {
                    s.dropped += 1;
                    continue;
                }
                if key < lk {
                    if k == 0 {
                        s.parts.push(Vec::new());
                    } else {
                        return Err(format!(
                            "{}: run {}: {key_col} goes back from {} to {} inside the run (thermo row {})",
                            log.file,
                            ri + 1,
                            g(lk),
                            g(key),
                            k + 1
                        ));
                    }
                }
            }
            if s.parts.is_empty() {
                s.parts.push(Vec::new());
            }
            let vals: BTreeMap<usize, f64> = ids
                .iter()
                .zip(row)
                .filter_map(|(id, v)| id.map(|i| (i, *v)))
                .collect();
            s.parts.last_mut().expect("a part").push((key, vals));
            last = Some((key, step));
        }
    }
    Ok(s)
}

/// `|x − y| ≤ atol`, `≤ rtol·scale` or `≤ K·pooled sd`; returns (agrees, diff ÷ pooled sd).
fn agrees(x: f64, y: f64, scale: f64, pooled: f64, tol: &Tolerance, k: f64) -> (bool, f64) {
    if x == y || x.is_nan() && y.is_nan() {
        return (true, 0.0);
    }
    let d = (x - y).abs();
    let z = if pooled > 0.0 {
        d / pooled
    } else {
        f64::INFINITY
    };
    let ok = d.is_finite() && (d <= tol.atol || d <= tol.rtol * scale || z <= k);
    (ok, z)
}

/// Compares the thermo output of two logs window by window into `rep` (its `windows`, and one
/// `mean(c)` and `std(c)` column per thermo column).
pub fn compare_log_windows(a: &Log, b: &Log, tol: &Tolerance, spec: &WindowSpec, rep: &mut Report) {
    let (sa, sb) = match (join_runs(a, spec), join_runs(b, spec)) {
        (Ok(x), Ok(y)) => (x, y),
        (Err(e), _) | (_, Err(e)) => {
            rep.problems.push(e);
            return;
        }
    };
    let la = rep.a_label.clone();
    let lb = rep.b_label.clone();
    let (only_a, only_b) = columns_only(sa.columns.iter(), sb.columns.iter());
    if !only_a.is_empty() || !only_b.is_empty() {
        rep.problems.push(format!(
            "thermo columns differ (only in {la}: [{}]; only in {lb}: [{}])",
            only_a.join(" "),
            only_b.join(" ")
        ));
    }
    if sa.parts.len() != sb.parts.len() {
        rep.notes.push(format!(
            "{la} has {} part(s), {lb} {} (a part starts where reset_timestep sends the step back): compared the first {}",
            sa.parts.len(),
            sb.parts.len(),
            sa.parts.len().min(sb.parts.len())
        ));
    }
    if sa.dropped + sb.dropped > 0 {
        rep.notes.push(format!(
            "runs joined: dropped the repeated first row of {} run(s) of {la} and {} of {lb} (the boundary step)",
            sa.dropped, sb.dropped
        ));
    }
    let mut wrep = WindowReport {
        spec: *spec,
        dropped_a: sa.dropped,
        dropped_b: sb.dropped,
        windows: Vec::new(),
    };
    let common: Vec<(usize, usize, &String)> = sa
        .columns
        .iter()
        .enumerate()
        .filter_map(|(ia, c)| sb.columns.iter().position(|x| x == c).map(|ib| (ia, ib, c)))
        .collect();
    let mut diffs: Vec<ColumnDiff> = Vec::new();
    for c in &common {
        diffs.push(ColumnDiff::new("thermo", &format!("mean({})", c.2)));
        diffs.push(ColumnDiff::new("thermo", &format!("std({})", c.2)));
    }
    for (pi, (pa, pb)) in sa.parts.iter().zip(&sb.parts).enumerate() {
        let part = pi + 1;
        let (Some(a0), Some(a1), Some(b0), Some(b1)) =
            (pa.first(), pa.last(), pb.first(), pb.last())
        else {
            continue;
        };
        let lo = a0.0.max(b0.0);
        let hi = a1.0.min(b1.0);
        if lo > hi {
            rep.problems.push(format!(
                "part {part}: the logs cover no common {} range ({la} {}..{}, {lb} {}..{})",
                spec.key_column(),
                g(a0.0),
                g(a1.0),
                g(b0.0),
                g(b1.0)
            ));
            continue;
        }
        if a0.0 != b0.0 || a1.0 != b1.0 {
            rep.notes.push(format!(
                "part {part}: compared {} {}..{}, the range both logs cover ({la} {}..{}, {lb} {}..{})",
                spec.key_column(),
                g(lo),
                g(hi),
                g(a0.0),
                g(a1.0),
                g(b0.0),
                g(b1.0)
            ));
        }
        let bin = |p: &Vec<(f64, BTreeMap<usize, f64>)>| {
            let mut m: BTreeMap<i64, Vec<usize>> = BTreeMap::new();
            for (k, (key, _)) in p.iter().enumerate() {
                if *key >= lo && *key <= hi {
                    m.entry(spec.index(*key)).or_default().push(k);
                }
            }
            m
        };
        let (mut wa, mut wb) = (bin(pa), bin(pb));
        // the range's last row alone in its window (a run that ends at a multiple of the width):
        // it joins the window before, where it has a spread to be judged against
        let mut labels: BTreeMap<i64, String> = BTreeMap::new();
        let both: Vec<i64> = wa.keys().filter(|k| wb.contains_key(k)).copied().collect();
        if let [.., prev, last] = both[..] {
            if wa[&last].len() < 2 || wb[&last].len() < 2 {
                for m in [&mut wa, &mut wb] {
                    let rows = m.remove(&last).unwrap_or_default();
                    m.entry(prev).or_default().extend(rows);
                }
                labels.insert(prev, spec.span(prev, last));
            }
        }
        for (k, rows_a) in &wa {
            let Some(rows_b) = wb.get(k) else { continue };
            let label = labels.remove(k).unwrap_or_else(|| spec.bounds(*k));
            let mut win = Window {
                part,
                index: *k,
                label: label.clone(),
                rows_a: rows_a.len(),
                rows_b: rows_b.len(),
                columns: Vec::new(),
            };
            for (ci, &(ia, ib, name)) in common.iter().enumerate() {
                let va: Vec<f64> = rows_a
                    .iter()
                    .filter_map(|&r| pa[r].1.get(&ia).copied())
                    .collect();
                let vb: Vec<f64> = rows_b
                    .iter()
                    .filter_map(|&r| pb[r].1.get(&ib).copied())
                    .collect();
                if va.is_empty() || vb.is_empty() {
                    continue;
                }
                let (ma, da) = mean_std(&va);
                let (mb, db) = mean_std(&vb);
                let pooled = ((da * da + db * db) / 2.0).sqrt();
                let sc = ma.abs().max(mb.abs());
                let (ok_m, z) = agrees(ma, mb, sc, pooled, tol, spec.spread);
                let (ok_s, _) = agrees(da, db, da.max(db).max(sc), pooled, tol, spec.spread);
                let at = |x: f64, y: f64| {
                    let label = if sa.parts.len() > 1 || sb.parts.len() > 1 {
                        format!("part {part} {label}")
                    } else {
                        label.clone()
                    };
                    FailAt {
                        run: None,
                        step: (*k as f64 * spec.width) as i64,
                        atom: None,
                        window: Some(label),
                        a: x,
                        b: y,
                    }
                };
                let (dm, ds) = diffs.split_at_mut(2 * ci + 1);
                let dm = &mut dm[2 * ci];
                let ds = &mut ds[0];
                record(dm, ma, mb, ok_m, z, || at(ma, mb));
                let zs = if pooled > 0.0 {
                    (da - db).abs() / pooled
                } else if da == db {
                    0.0
                } else {
                    f64::INFINITY
                };
                record(ds, da, db, ok_s, zs, || at(da, db));
                win.columns.push(WindowColumn {
                    column: name.clone(),
                    mean_a: ma,
                    sd_a: da,
                    mean_b: mb,
                    sd_b: db,
                    mean_diff_sd: z,
                    pass: ok_m && ok_s,
                });
            }
            wrep.windows.push(win);
        }
        let only: Vec<i64> = wa
            .keys()
            .filter(|k| !wb.contains_key(k))
            .chain(wb.keys().filter(|k| !wa.contains_key(k)))
            .copied()
            .collect();
        if !only.is_empty() {
            rep.notes.push(format!(
                "part {part}: {} window(s) inside the common range have rows in one log only (thermo every more than the window?): not compared",
                only.len()
            ));
        }
    }
    if wrep.windows.is_empty() && rep.problems.is_empty() {
        rep.problems
            .push("no window has thermo rows in both logs".to_string());
    }
    for d in diffs {
        merge(&mut rep.columns, d);
    }
    rep.windows = Some(wrep);
}

fn record(d: &mut ColumnDiff, a: f64, b: f64, ok: bool, z: f64, at: impl FnOnce() -> FailAt) {
    d.compared += 1;
    let abs = if a == b { 0.0 } else { (a - b).abs() };
    let sc = a.abs().max(b.abs());
    let rel = if sc > 0.0 { abs / sc } else { 0.0 };
    if abs > d.max_abs || abs.is_nan() {
        d.max_abs = abs;
    }
    if rel > d.max_rel {
        d.max_rel = rel;
    }
    let zz = d.max_sd.unwrap_or(0.0);
    if z > zz || z.is_nan() {
        d.max_sd = Some(z);
    } else if d.max_sd.is_none() {
        d.max_sd = Some(zz);
    }
    if !ok {
        d.pass = false;
        if d.first_fail.is_none() {
            d.first_fail = Some(at());
        }
    }
}
