//! The summary of a `dmp study batch` (see batch.rs): one row per run from what its folder
//! holds, summary.md / summary.csv, the φ* = ε D^α fits per scale and X (fit.csv), the shear
//! against rpm (shear_rpm.csv) and the plots (release.png, fit.png).

use super::release::{Release, RELEASED, TIME};
use super::{fit, parse_csv, read_table};
use std::fmt::Write as _;
use std::path::Path;

/// A failed run's error, in its folder.
pub const FAILED: &str = "failed.txt";
/// The tablet's mass (kg), for the mass flow.
const TABLET_MASS: f64 = 566e-6;

/// One run of the batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub scale: f64,
    pub rpm: f64,
    pub x: f64,
    pub d: f64,
}

impl Run {
    /// The run's folder name in the batch folder.
    pub fn name(&self) -> String {
        format!("s{}_rpm{}_X{}_D{:e}", self.scale, self.rpm, self.x, self.d)
    }
}

/// One row of the summary.
#[derive(Debug, Clone)]
pub struct Row {
    pub run: Run,
    pub status: String,
    pub engine: String,
    pub t_end: f64,
    pub released: f64,
    pub undissolved: f64,
    pub t50: f64,
    pub t90: f64,
    pub phi: f64,
    pub stages: [f64; 3],
    pub shear: f64,
    pub wall: f64,
    pub lost: f64,
    /// The release curve (t, released fraction), for the batch's plot.
    pub curve: Vec<(f64, f64)>,
}

/// The number after `key` in `text`.
fn number_after(text: &str, key: &str) -> Option<f64> {
    let at = text.find(key)? + key.len();
    text[at..].split_whitespace().next()?.parse().ok()
}

/// The release curve with the run's last step appended where release.txt ends before it.
/// release.txt has a row every `out_every` steps, but a run stops at the end of a chunk (its
/// `until_released` check), which need not be such a step: the last thermo row of the tablet
/// phase in the log (`Time`, `v_released`, `c_ntab`; LAMMPS prints one at every run's last
/// step) is that step. So a run stopped at 90 % between two release rows has its t90.
pub fn with_log_end(mut rel: Release, log: &str) -> Release {
    // the tablet phase only (after its reset_timestep; a run continued from a chunk's restart
    // file appends its log to the first one's)
    let Some(at) = log.find("\nreset_timestep") else {
        return rel;
    };
    let Some((cols, row)) = super::study::last_thermo(&log[at..]) else {
        return rel;
    };
    let col = |names: &[&str]| cols.iter().position(|c| names.contains(&c.as_str()));
    let (Some(it), Some(ir)) = (col(TIME), col(RELEASED)) else {
        return rel;
    };
    let (t, r) = (row[it], row[ir]);
    if !(t.is_finite() && r.is_finite()) || rel.t.last().is_some_and(|l| t <= *l) {
        return rel;
    }
    if rel.undissolved.len() == rel.t.len() {
        let n = col(&["c_ntab"]).map_or(f64::NAN, |i| row[i]);
        rel.undissolved.push(n);
    }
    rel.t.push(t);
    rel.released.push(r);
    rel
}

/// A run's row from its folder (whatever it holds: finished, stopped, failed or not begun).
fn row_of(dir: &Path, run: &Run) -> Row {
    let rd = dir.join(run.name());
    let nan = f64::NAN;
    let mut row = Row {
        run: run.clone(),
        status: "not started".into(),
        engine: String::new(),
        t_end: nan,
        released: nan,
        undissolved: nan,
        t50: nan,
        t90: nan,
        phi: nan,
        stages: [nan; 3],
        shear: nan,
        wall: nan,
        lost: nan,
        curve: vec![],
    };
    if let Ok((exact, _)) = super::resume::command_of(&rd) {
        row.engine = if exact { "exact" } else { "opt" }.into();
        row.status = "stopped".into();
    }
    let summary = std::fs::read_to_string(rd.join("summary.txt")).ok();
    if let Some(s) = &summary {
        row.status = "done".into();
        row.wall = number_after(s, "wall time ").unwrap_or(nan);
        row.lost = number_after(s, "; ").unwrap_or(nan);
    }
    if let Ok(e) = std::fs::read_to_string(rd.join(FAILED)) {
        row.status = format!("failed: {}", e.lines().next().unwrap_or("").trim());
    }
    if let Some(rel) = read_table(&rd.join("release.txt"), &[TIME, RELEASED])
        .ok()
        .and_then(|t| Release::from_table(&t).ok())
    {
        // mass flow and stages from the evenly spaced rows of release.txt
        row.phi = rel.mass_flow(TABLET_MASS).unwrap_or(nan);
        let st = rel.stages().starts;
        row.stages = st.map(|s| s.unwrap_or(nan));
        // the end of the run, t50 and t90 with the run's last step (its log) as a last row
        let log = std::fs::read_to_string(rd.join("log.lammps")).unwrap_or_default();
        let rel = with_log_end(rel, &log);
        row.t_end = rel.t.last().copied().unwrap_or(nan);
        row.released = rel.released.last().copied().unwrap_or(nan);
        row.undissolved = rel.undissolved.last().copied().unwrap_or(nan);
        row.t50 = rel.time_to(0.5).unwrap_or(nan);
        row.t90 = rel.time_to(0.9).unwrap_or(nan);
        row.curve = rel
            .t
            .iter()
            .copied()
            .zip(rel.released.iter().copied())
            .collect();
    }
    if let Some(t) = std::fs::read_to_string(rd.join("shear.csv"))
        .ok()
        .and_then(|s| parse_csv(&s))
    {
        if let Some(i) = t.col(&["mean_1_s"]) {
            let v: Vec<f64> = t.column(i).into_iter().filter(|v| v.is_finite()).collect();
            if !v.is_empty() {
                row.shear = v.iter().sum::<f64>() / v.len() as f64;
            }
        }
    }
    row
}

fn g(v: f64, prec: usize) -> String {
    if v.is_finite() {
        format!("{v:.prec$}")
    } else {
        "–".into()
    }
}

/// A time to a released fraction in the table: the time (interpolated between the release
/// rows), `> T` when the run's curve ends at T below that fraction, `–` without a curve.
fn time_to(v: f64, r: &Row) -> String {
    if v.is_finite() {
        format!("{v:.3}")
    } else if r.t_end.is_finite() {
        format!("> {:.3}", r.t_end)
    } else {
        "–".into()
    }
}

fn e(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.3e}")
    } else {
        "–".into()
    }
}

/// The φ* = ε D^α fits per scale and X (the groups with two or more D among the finished
/// runs; a failed or stopped run's partial curve spans another time): (scale, fit) pairs.
pub fn fits(rows: &[Row]) -> Vec<(f64, fit::XFit)> {
    let mut scales: Vec<f64> = rows.iter().map(|r| r.run.scale).collect();
    scales.sort_by(|a, b| b.total_cmp(a));
    scales.dedup();
    let mut out = Vec::new();
    for s in scales {
        // one rpm per fit: the first of the batch
        let Some(rpm) = rows.iter().find(|r| r.run.scale == s).map(|r| r.run.rpm) else {
            continue;
        };
        let pts: Vec<fit::Point> = rows
            .iter()
            .filter(|r| r.run.scale == s && r.run.rpm == rpm && r.phi > 0.0 && r.status == "done")
            .map(|r| fit::Point {
                x: r.run.x,
                d: r.run.d,
                phi: r.phi,
            })
            .collect();
        let mut xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
        xs.sort_by(|a, b| a.total_cmp(b));
        xs.dedup();
        for x in xs {
            let g: Vec<fit::Point> = pts.iter().filter(|p| p.x == x).cloned().collect();
            if let Ok(f) = fit::fit(&g) {
                out.extend(f.per_x.into_iter().map(|xf| (s, xf)));
            }
        }
    }
    out
}

/// Write summary.md, summary.csv, fit.csv and shear_rpm.csv in `dir`; the rows.
pub fn summarize(dir: &Path, runs: &[Run]) -> Result<Vec<Row>, String> {
    let rows: Vec<Row> = runs.iter().map(|r| row_of(dir, r)).collect();
    let w = |name: &str, text: String| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))
    };
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v}")
        } else {
            "nan".into()
        }
    };
    let mut csv = String::from(
        "scale,rpm,X,D,engine,status,t_end_s,released,undissolved,t50_s,t90_s,phi_kg_s,stage2_s,stage3_s,stage4_s,shear_mean_1_s,wall_s,lost\n",
    );
    for r in &rows {
        let mut f: Vec<String> = vec![
            num(r.run.scale),
            num(r.run.rpm),
            num(r.run.x),
            num(r.run.d),
            r.engine.clone(),
            format!("\"{}\"", r.status.replace('"', "'")),
        ];
        f.extend(
            [
                r.t_end,
                r.released,
                r.undissolved,
                r.t50,
                r.t90,
                r.phi,
                r.stages[0],
                r.stages[1],
                r.stages[2],
                r.shear,
                r.wall,
                r.lost,
            ]
            .map(num),
        );
        csv += &f.join(",");
        csv.push('\n');
    }
    w("summary.csv", csv)?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# dmp study batch: {} runs\n\nOne row per run (its folder: s<scale>_rpm<N>_X<X>_D<D>). Times in s after the tablet's activation; t50, t90: the times to 50 % and 90 % release, interpolated between the release rows (release.txt and the run's last step from its log), \"> T\" where the run ended at T before that release; phi: least-squares mass flow before 95 % release (kg/s); stages: where the release rate changes (src/analyze/release.rs); shear: mean over the run of the mean shear rate on the wetted tablet particles (1/s); wall: the last invocation's wall time.\n",
        rows.len()
    );
    md += "| scale | rpm | X | D (m²/s) | engine | status | t end | released (%) | tablet left | t50 | t90 | phi (kg/s) | stage 2 | stage 3 | stage 4 | shear (1/s) | wall (s) | lost |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in &rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:e} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.run.scale,
            r.run.rpm,
            r.run.x,
            r.run.d,
            r.engine,
            r.status.replace('|', "/"),
            g(r.t_end, 3),
            g(100.0 * r.released, 2),
            g(r.undissolved, 0),
            time_to(r.t50, r),
            time_to(r.t90, r),
            e(r.phi),
            g(r.stages[0], 3),
            g(r.stages[1], 3),
            g(r.stages[2], 3),
            g(r.shear, 2),
            g(r.wall, 0),
            g(r.lost, 0),
        );
    }
    let fs = fits(&rows);
    let mut fcsv = String::from("scale,X,n,alpha,alpha_se,eps,eps_lo,eps_hi\n");
    if !fs.is_empty() {
        md += "\n## phi = eps D^alpha per scale and X\n\n| scale | X | runs | alpha | eps (one-s.e. band) |\n|---|---|---|---|---|\n";
    }
    for (s, f) in &fs {
        let _ = writeln!(
            fcsv,
            "{s},{},{},{},{},{},{},{}",
            f.x,
            f.n,
            f.alpha,
            num(f.alpha_se),
            f.eps,
            num(f.eps_lo),
            num(f.eps_hi)
        );
        let _ = writeln!(
            md,
            "| {s} | {} | {} | {:.3} ± {} | {:.3e} ({} … {}) |",
            f.x,
            f.n,
            f.alpha,
            g(f.alpha_se, 3),
            f.eps,
            e(f.eps_lo),
            e(f.eps_hi)
        );
    }
    w("fit.csv", fcsv)?;
    // shear against rpm: the runs' mean shear, per scale, X and D, where rpm varies
    let mut scsv = String::from("scale,X,D,rpm,shear_mean_1_s\n");
    let mut rpms: Vec<f64> = rows.iter().map(|r| r.run.rpm).collect();
    rpms.sort_by(|a, b| a.total_cmp(b));
    rpms.dedup();
    if rpms.len() > 1 {
        md += "\n## Shear on the tablet against rpm (mean over the run, 1/s)\n\n| scale | X | D |";
        for n in &rpms {
            let _ = write!(md, " {n} rpm |");
        }
        md += "\n|---|---|---|";
        md += &"---|".repeat(rpms.len());
        md.push('\n');
        let mut keys: Vec<(f64, f64, f64)> = rows
            .iter()
            .map(|r| (r.run.scale, r.run.x, r.run.d))
            .collect();
        keys.dedup();
        keys.sort_by(|a, b| {
            b.0.total_cmp(&a.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.total_cmp(&b.2))
        });
        keys.dedup();
        for (s, x, d) in keys {
            let _ = write!(md, "| {s} | {x} | {d:e} |");
            for n in &rpms {
                let v = rows
                    .iter()
                    .find(|r| {
                        r.run
                            == (Run {
                                scale: s,
                                rpm: *n,
                                x,
                                d,
                            })
                    })
                    .map_or(f64::NAN, |r| r.shear);
                let _ = write!(md, " {} |", g(v, 2));
                let _ = writeln!(scsv, "{s},{x},{d},{n},{}", num(v));
            }
            md.push('\n');
        }
    }
    w("shear_rpm.csv", scsv)?;
    w("summary.md", md)?;
    plots(dir, &rows, &fs)?;
    Ok(rows)
}

/// release.png/.svg (every run's curve, one panel per scale) and, with fits, fit.png/.svg
/// (phi against D, log-log, the points and fit lines per scale and X).
fn plots(dir: &Path, rows: &[Row], fs: &[(f64, fit::XFit)]) -> Result<(), String> {
    use super::plot::{write_plots, Panel, Series};
    let mut scales: Vec<f64> = rows.iter().map(|r| r.run.scale).collect();
    scales.sort_by(|a, b| b.total_cmp(a));
    scales.dedup();
    let panels: Vec<Panel> = scales
        .iter()
        .filter_map(|&s| {
            let series: Vec<Series> = rows
                .iter()
                .filter(|r| r.run.scale == s && r.curve.len() > 1)
                .map(|r| {
                    Series::line(
                        &format!("D {:e}, X {}, {} rpm", r.run.d, r.run.x, r.run.rpm),
                        r.curve.iter().map(|p| (p.0, 100.0 * p.1)).collect(),
                    )
                })
                .collect();
            (!series.is_empty()).then(|| Panel {
                title: format!("Drug release, scale {s}"),
                xlabel: "t (s)".into(),
                ylabel: "drug released (%)".into(),
                series,
                ..Default::default()
            })
        })
        .collect();
    if !panels.is_empty() {
        write_plots(&dir.join("release"), "dmp study batch", &panels)?;
    }
    if fs.is_empty() {
        return Ok(());
    }
    let mut series = Vec::new();
    for (s, f) in fs {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.run.scale == *s && r.run.x == f.x && r.phi > 0.0)
            .map(|r| (r.run.d, r.phi))
            .collect();
        let (lo, hi) = pts
            .iter()
            .fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        series.push(Series::points(&format!("scale {s}, X {}", f.x), pts));
        series.push(Series::line(
            &format!("fit: alpha {:.3}, eps {:.3e}", f.alpha, f.eps),
            [lo, hi]
                .iter()
                .map(|d| (*d, f.eps * d.powf(f.alpha)))
                .collect(),
        ));
    }
    let panel = Panel {
        title: "Mass flow phi = eps D^alpha per scale and X".into(),
        xlabel: "D (m^2/s)".into(),
        ylabel: "phi (kg/s)".into(),
        logx: true,
        logy: true,
        series,
        ..Default::default()
    };
    write_plots(&dir.join("fit"), "dmp study batch", &[panel])
}

/// The batch's closing line: how many runs are done, and where the table is.
pub fn report_line(dir: &Path, rows: &[Row]) -> String {
    let done = rows.iter().filter(|r| r.status == "done").count();
    let failed = rows
        .iter()
        .filter(|r| r.status.starts_with("failed"))
        .count();
    format!(
        "batch: {done} of {} runs done{}; table: {} and {}",
        rows.len(),
        if failed > 0 {
            format!(", {failed} failed")
        } else {
            String::new()
        },
        dir.join("summary.md").display(),
        dir.join("summary.csv").display()
    )
}
