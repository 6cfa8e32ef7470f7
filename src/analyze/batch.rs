//! `dmp study batch`: a series of main-job runs from one command — every combination of the
//! scales, D, X and rpm given, each a `dmp study miniusp2` job in its own sub-folder of the
//! batch folder — then a summary table (summary.md and summary.csv) with each run's release,
//! stage times, mass flow and shear, and the φ* = ε D^α fit per scale and X (fit.csv).
//!
//! Resumable at two levels: the batch folder keeps the batch's own arguments (batch.txt), and
//! running the batch again (`--resume DIR`, or the same command) skips the finished runs
//! (summary.txt), continues a stopped one from its latest restart file (as `dmp study
//! miniusp2 --resume`, with the outputs of an uninterrupted run) and starts the rest. A run
//! that fails (its error in failed.txt) is reported in the table and not retried; remove its
//! folder to run it again. SIGTERM/SIGINT stops the batch with the line that continues it.

use super::release::{Release, RELEASED, TIME};
use super::study::{self, Setup};
use super::{fit, parse_csv, read_table, Opts};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub const USAGE: &str = "\
Usage: dmp study batch --out DIR [--scales S,..] [--D D,..] [--X X,..] [--rpm N,..]
                       [--until-released F] [--time T] [--spinup T] [--chunk T]
                       [--out-every N] [--dump-every N] [--var NAME VALUE]... [--exact] [--quick] [--no-progress]
       dmp study batch --resume DIR
       dmp study batch --summary DIR
Runs every combination of the scales, D, X and rpm given (comma lists; defaults: those of
dmp study miniusp2) as a main job in DIR/s<scale>_rpm<N>_X<X>_D<D>/, in the order scale,
rpm, X, D, on the fast engine (-sf opt; --exact: the exact engine), one after the other.
--until-released F stops each run after the chunk at which F of the drug is released
(--time T is then the longest a run may go: default 120 s). --out-every: steps between
release rows (the shear dump: 5x that); --dump-every: steps between ovito.dump frames (long
runs: make both large). At the end (and with
--summary at any time) DIR/summary.md and DIR/summary.csv list every run: its status,
released fraction, times to 50 % and 90 %, the release stages' start times, mass flow phi,
mean shear rate on the tablet, wall time and lost atoms; DIR/fit.csv the fit
phi = eps D^alpha per scale and X (two or more D), DIR/shear_rpm.csv the shear against rpm.
Running the batch again (--resume DIR, or the same command) skips the finished runs,
continues a stopped run from its latest restart file and starts the others.";

/// The options of `dmp study batch` with their value counts.
pub const OPTIONS: &[(&str, usize)] = &[
    ("out", 1),
    ("scales", 1),
    ("D", 1),
    ("X", 1),
    ("rpm", 1),
    ("until-released", 1),
    ("time", 1),
    ("spinup", 1),
    ("chunk", 1),
    ("out-every", 1),
    ("dump-every", 1),
    ("var", 2),
    ("exact", 0),
    ("opt", 0),
    ("quick", 0),
    ("no-progress", 0),
    ("resume", 1),
    ("summary", 1),
    ("stop-after", 1),
];

/// The batch's own arguments, kept in its folder.
const BATCH_FILE: &str = "batch.txt";
/// A failed run's error, in its folder.
const FAILED: &str = "failed.txt";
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

/// A comma list of numbers (`--D 1e-4,2e-4`).
fn list(o: &Opts, key: &str, default: f64) -> Result<Vec<f64>, String> {
    match o.get(key) {
        None => Ok(vec![default]),
        Some(s) => {
            let v: Result<Vec<f64>, String> = s
                .split(',')
                .map(|w| super::num(w.trim(), &format!("--{key}")))
                .collect();
            let v = v?;
            if v.is_empty() {
                return Err(format!("--{key} {s}: no values"));
            }
            Ok(v)
        }
    }
}

/// The batch from its arguments: the runs in order and the setup they share.
pub fn plan(o: &Opts) -> Result<(Vec<Run>, Setup), String> {
    let mut base = if o.kv.iter().any(|k| k.0 == "quick") {
        Setup::quick()
    } else {
        Setup::default()
    };
    base.until_released = o.num("until-released")?;
    if let Some(u) = base.until_released {
        if !(u > 0.0 && u <= 1.0) {
            return Err(format!(
                "--until-released {u}: a released fraction in (0, 1]"
            ));
        }
        // a run to a released fraction: --time is only its longest
        base.tablet_time = 120.0;
    }
    if let Some(v) = o.num("time")? {
        base.tablet_time = v;
    }
    if let Some(v) = o.num("spinup")? {
        base.spinup_time = v;
    }
    if let Some(v) = o.num("chunk")? {
        base.chunk_time = v;
    }
    for (key, field) in [
        ("out-every", &mut base.out_every),
        ("dump-every", &mut base.dump_every),
    ] {
        if let Some(v) = o.get(key) {
            *field = v
                .parse::<u64>()
                .ok()
                .filter(|n| *n > 0)
                .ok_or_else(|| format!("--{key} {v}: expected a positive step count"))?;
        }
    }
    for v in o.all("var") {
        base.extra.push((v[0].clone(), v[1].clone()));
    }
    base.exact = o.kv.iter().any(|k| k.0 == "exact");
    let scales = list(o, "scales", base.scale)?;
    let ds = list(o, "D", base.d)?;
    let xs = list(o, "X", base.x)?;
    let rpms = list(o, "rpm", base.rpm)?;
    for (k, v) in [("scales", &scales), ("D", &ds)] {
        if let Some(bad) = v.iter().find(|x| !(**x > 0.0)) {
            return Err(format!("--{k}: {bad} is not positive"));
        }
    }
    let mut runs = Vec::new();
    for &scale in &scales {
        for &rpm in &rpms {
            for &x in &xs {
                for &d in &ds {
                    runs.push(Run { scale, rpm, x, d });
                }
            }
        }
    }
    Ok((runs, base))
}

/// A run's setup: the shared one with the run's own scale, D, X and rpm.
fn setup_of(base: &Setup, r: &Run) -> Setup {
    Setup {
        scale: r.scale,
        d: r.d,
        x: r.x,
        rpm: r.rpm,
        ..base.clone()
    }
}

/// `dmp study batch …` (args after `batch`): the exit status.
pub fn cli_main(args: &[String]) -> i32 {
    study::exit_status(main(args))
}

/// `dmp study batch …` (args after `batch`).
pub fn main(args: &[String]) -> Result<(), String> {
    if args.iter().any(|a| a == "-h" || a == "--help") {
        println!("{USAGE}");
        return Ok(());
    }
    let args: Vec<String> = args
        .iter()
        .map(|a| match a.as_str() {
            "-var" | "-v" => "--var".to_string(),
            _ => a.clone(),
        })
        .collect();
    let o = Opts::parse(&args, OPTIONS)?;
    if let Some(p) = o.positional.first() {
        return Err(format!(
            "dmp study batch takes no '{p}': its runs come from --scales, --D, --X and --rpm"
        ));
    }
    if let Some(dir) = o.get("summary") {
        let dir = Path::new(dir);
        let (runs, _) = plan(&saved_opts(dir)?)?;
        let rows = summarize(dir, &runs)?;
        println!("{}", report_line(dir, &rows));
        return Ok(());
    }
    let stop_after = match o.get("stop-after") {
        Some(v) => Some(
            v.parse::<u64>()
                .map_err(|_| format!("--stop-after {v}: expected a step count"))?,
        ),
        None => None,
    };
    let progress = o.kv.iter().all(|k| k.0 != "no-progress");
    let (dir, o) = match o.get("resume") {
        Some(d) => {
            if let Some((k, _)) =
                o.kv.iter()
                    .find(|(k, _)| !matches!(k.as_str(), "resume" | "no-progress" | "stop-after"))
            {
                return Err(format!(
                    "--{k} with --resume: a batch continues with the settings it was started with"
                ));
            }
            let dir = PathBuf::from(d);
            let saved = saved_opts(&dir)?;
            (dir, saved)
        }
        None => {
            let dir = PathBuf::from(
                o.get("out")
                    .ok_or("dmp study batch needs --out DIR (or --resume DIR)")?,
            );
            // the batch's own arguments, without the per-invocation ones
            let own: Vec<String> = strip_invocation(&args);
            let text = own.join("\n") + "\n";
            let f = dir.join(BATCH_FILE);
            match std::fs::read_to_string(&f) {
                Ok(old) if old != text => {
                    return Err(format!(
                        "{} holds another batch (its arguments: {}): continue it with `dmp study batch --resume {}` or choose another --out",
                        dir.display(),
                        old.trim().replace('\n', " "),
                        dir.display()
                    ))
                }
                Ok(_) => {}
                Err(_) => {
                    std::fs::create_dir_all(&dir)
                        .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
                    std::fs::write(&f, text)
                        .map_err(|e| format!("cannot write {}: {e}", f.display()))?;
                }
            }
            (dir, o)
        }
    };
    let (runs, base) = plan(&o)?;
    println!(
        "batch of {} runs in {} ({} engine{})",
        runs.len(),
        dir.display(),
        if base.exact { "exact" } else { "-sf opt" },
        base.until_released
            .map(|u| format!(
                ", each until {} % released or {} s",
                100.0 * u,
                base.tablet_time
            ))
            .unwrap_or_else(|| format!(", {} s each", base.tablet_time))
    );
    let mut hook = stop_after;
    for (k, r) in runs.iter().enumerate() {
        let rd = dir.join(r.name());
        let head = format!("[{}/{}] {}", k + 1, runs.len(), r.name());
        if rd.join("summary.txt").exists() {
            println!("{head}: done");
            continue;
        }
        if rd.join(FAILED).exists() {
            println!(
                "{head}: failed before (see {}; remove the folder to run it again)",
                rd.join(FAILED).display()
            );
            continue;
        }
        let s = setup_of(&base, r);
        let result = if rd.join("command.txt").exists() {
            continue_run(&rd, &s, progress, hook.take(), &head)
        } else {
            println!("{head}: starting");
            study::run_job(&s, &rd, progress, None, hook.take())
        };
        match result {
            Ok(summary) => println!("{head}: {summary}"),
            Err(e) if e.starts_with("stopped (") => {
                let why = e.split(')').next().unwrap_or("stopped (").to_string() + ")";
                let rows = summarize(&dir, &runs)?;
                println!("{}", report_line(&dir, &rows));
                return Err(format!(
                    "{why} in {}: continue the batch with `dmp study batch --resume {}`",
                    rd.display(),
                    dir.display()
                ));
            }
            Err(e) => {
                println!("{head}: FAILED: {e}");
                std::fs::write(rd.join(FAILED), format!("{e}\n"))
                    .map_err(|e| format!("cannot write {}: {e}", rd.join(FAILED).display()))?;
            }
        }
    }
    let rows = summarize(&dir, &runs)?;
    println!("{}", report_line(&dir, &rows));
    Ok(())
}

/// Continue a stopped run (its latest restart file), or start it again when it stopped
/// before the spin-up's end.
fn continue_run(
    rd: &Path,
    s: &Setup,
    progress: bool,
    stop_after: Option<u64>,
    head: &str,
) -> Result<String, String> {
    super::resume::splice(rd)?;
    let (nspin, total) = s.total_steps();
    match super::resume::latest(rd, (total - nspin) / s.total_chunks().max(1)) {
        Ok(plan) => {
            println!(
                "{head}: continuing from {} (tablet-phase step {})",
                plan.file, plan.step
            );
            study::run_job(s, rd, progress, Some(&plan), stop_after)
        }
        Err(_) => {
            println!("{head}: no restart file yet, starting again");
            std::fs::remove_dir_all(rd)
                .map_err(|e| format!("cannot remove {}: {e}", rd.display()))?;
            study::run_job(s, rd, progress, None, stop_after)
        }
    }
}

/// The arguments without those that belong to one invocation only.
fn strip_invocation(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--no-progress" => i += 1,
            "--stop-after" => i += 2,
            _ => {
                out.push(args[i].clone());
                i += 1;
            }
        }
    }
    out
}

/// The options a batch folder was started with (its batch.txt).
fn saved_opts(dir: &Path) -> Result<Opts, String> {
    let f = dir.join(BATCH_FILE);
    let text = std::fs::read_to_string(&f).map_err(|e| {
        format!(
            "{} is not a dmp study batch folder (cannot read {}: {e})",
            dir.display(),
            f.display()
        )
    })?;
    let args: Vec<String> = text.lines().map(String::from).collect();
    Opts::parse(&args, OPTIONS).map_err(|e| format!("{}: {e}", f.display()))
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
        row.t_end = rel.t.last().copied().unwrap_or(nan);
        row.released = rel.released.last().copied().unwrap_or(nan);
        row.undissolved = rel.undissolved.last().copied().unwrap_or(nan);
        row.t50 = rel.time_to(0.5).unwrap_or(nan);
        row.t90 = rel.time_to(0.9).unwrap_or(nan);
        row.phi = rel.mass_flow(TABLET_MASS).unwrap_or(nan);
        row.curve = rel
            .t
            .iter()
            .copied()
            .zip(rel.released.iter().copied())
            .collect();
        let st = rel.stages().starts;
        row.stages = st.map(|s| s.unwrap_or(nan));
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

fn e(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.3e}")
    } else {
        "–".into()
    }
}

/// The φ* = ε D^α fits per scale and X (the groups with two or more D among the runs with
/// a mass flow): (scale, fit) pairs.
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
            .filter(|r| r.run.scale == s && r.run.rpm == rpm && r.phi > 0.0)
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
        "# dmp study batch: {} runs\n\nOne row per run (its folder: s<scale>_rpm<N>_X<X>_D<D>). Times in s after the tablet's activation; phi: least-squares mass flow before 95 % release (kg/s); stages: where the release rate changes (src/analyze/release.rs); shear: mean over the run of the mean shear rate on the wetted tablet particles (1/s); wall: the last invocation's wall time.\n",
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
            g(r.t50, 3),
            g(r.t90, 3),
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
fn report_line(dir: &Path, rows: &[Row]) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;
    fn opts(s: &str) -> Opts {
        let a: Vec<String> = s.split_whitespace().map(String::from).collect();
        Opts::parse(&a, OPTIONS).unwrap()
    }
    #[test]
    fn the_runs_of_a_batch() {
        let (runs, base) = plan(&opts(
            "--scales 4,3 --D 1e-4,2e-4 --X 0.35 --rpm 50 --until-released 0.9",
        ))
        .unwrap();
        assert_eq!(runs.len(), 4);
        assert_eq!(runs[0].name(), "s4_rpm50_X0.35_D1e-4");
        assert_eq!(runs[3].name(), "s3_rpm50_X0.35_D2e-4");
        assert_eq!(base.until_released, Some(0.9));
        assert_eq!(base.tablet_time, 120.0);
        assert!(!base.exact);
        let (_, base) = plan(&opts("--exact --time 2")).unwrap();
        assert!(base.exact && base.tablet_time == 2.0);
        assert!(plan(&opts("--D 1e-4,x")).is_err());
        assert!(plan(&opts("--until-released 1.5")).is_err());
        assert!(plan(&opts("--scales 0")).is_err());
        assert_eq!(
            strip_invocation(&opts("x").positional),
            Vec::<String>::new()
        );
        let a: Vec<String> = "--out d --no-progress --stop-after 5 --D 1"
            .split_whitespace()
            .map(String::from)
            .collect();
        assert_eq!(strip_invocation(&a), ["--out", "d", "--D", "1"]);
    }
}
