//! `dmp study miniusp2`: the main job. The coarse mini-USP II dissolution end to end on the
//! embedded deck (decks/miniusp2/miniusp2.in, decks/fragments/disintegrate.in and sink.in,
//! compiled in), run by this binary in a child process with a progress bar and ETA, then the
//! release profile (CSV + PNG + SVG), the shear-rate series and an OVITO-readable dump in an
//! output folder whose name is printed.

use super::release::{write_release, Release, RELEASED, TIME};
use super::shear;
use super::{read_table, Opts};
use crate::engine::output::progress::{self, Meter};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

pub const DECK: &str = include_str!("../../decks/miniusp2/miniusp2.in");
pub const FRAGMENT: &str = include_str!("../../decks/fragments/disintegrate.in");
pub const SINK: &str = include_str!("../../decks/fragments/sink.in");

/// The embedded defaults of the main job (a coarse run that fits 10 minutes on 2 cores).
#[derive(Debug, Clone)]
pub struct Setup {
    pub scale: f64,
    pub spinup_time: f64,
    pub tablet_time: f64,
    pub chunk_time: f64,
    pub out_every: u64,
    pub dump_every: u64,
    pub d: f64,
    pub x: f64,
    pub rpm: f64,
    /// Stop after the chunk at which the released fraction reaches this (the deck's
    /// `until_released`); `tablet_time` is then the longest the run may go.
    pub until_released: Option<f64>,
    /// Extra `-var name value` pairs passed through.
    pub extra: Vec<(String, String)>,
    /// Run the exact (LAMMPS-order) engine, not the opt engine (`-sf opt`, the default: the
    /// fastest engine; within 1e-9 of exact on every equivalence deck, tests/opt.rs).
    pub exact: bool,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            scale: 3.0,
            spinup_time: 0.5,
            tablet_time: 4.0,
            chunk_time: 0.05,
            out_every: 50,
            dump_every: 1000,
            d: 1e-4,
            x: 0.35,
            rpm: 50.0,
            until_released: None,
            extra: vec![],
            exact: false,
        }
    }
}

impl Setup {
    /// The test-suite setting.
    pub fn quick() -> Self {
        Setup {
            scale: 4.0,
            spinup_time: 0.01,
            tablet_time: 0.02,
            chunk_time: 0.005,
            out_every: 10,
            dump_every: 20,
            ..Default::default()
        }
    }
    pub fn dt(&self) -> f64 {
        6.0e-5 * self.scale
    }
    /// Steps of the whole job, with the deck's own rounding.
    pub fn total_steps(&self) -> (u64, u64) {
        let dt = self.dt();
        let nspin = (self.spinup_time / dt).round() as u64;
        let nchunk = if self.chunk_time > dt {
            (self.chunk_time / dt).round() as u64
        } else {
            1
        };
        let nloops = if self.tablet_time > self.chunk_time {
            (self.tablet_time / self.chunk_time).round() as u64
        } else {
            1
        };
        (nspin, nspin + nloops * nchunk)
    }
    /// The setup a job in `dir` was started with (its command.txt), for --resume.
    pub fn from_command(dir: &Path) -> Result<Setup, String> {
        let (exact, vars) = super::resume::command_of(dir)?;
        let mut s = Setup {
            exact,
            ..Setup::default()
        };
        let num = |k: &str, v: &str| -> Result<f64, String> {
            v.parse().map_err(|_| {
                format!(
                    "{}/command.txt: -var {k} {v} is not a number",
                    dir.display()
                )
            })
        };
        for (k, v) in vars {
            match k.as_str() {
                "scale" => s.scale = num(&k, &v)?,
                "spinup_time" => s.spinup_time = num(&k, &v)?,
                "tablet_time" => s.tablet_time = num(&k, &v)?,
                "chunk_time" => s.chunk_time = num(&k, &v)?,
                "D" => s.d = num(&k, &v)?,
                "X" => s.x = num(&k, &v)?,
                "rpm" => s.rpm = num(&k, &v)?,
                "out_every" => s.out_every = num(&k, &v)? as u64,
                "dump_every" => s.dump_every = num(&k, &v)? as u64,
                "until_released" => s.until_released = Some(num(&k, &v)?),
                // set by vars() itself
                "shear_every" | "lib" | "lost" | "ckpt" | "ckdir" => {}
                _ => s.extra.push((k, v)),
            }
        }
        Ok(s)
    }
    /// Chunks of the tablet phase (the deck's nloops).
    pub fn total_chunks(&self) -> u64 {
        if self.tablet_time > self.chunk_time {
            (self.tablet_time / self.chunk_time).round() as u64
        } else {
            1
        }
    }
    pub fn vars(&self) -> Vec<(String, String)> {
        let mut v: Vec<(String, String)> = [
            ("scale", self.scale),
            ("spinup_time", self.spinup_time),
            ("tablet_time", self.tablet_time),
            ("chunk_time", self.chunk_time),
            ("D", self.d),
            ("X", self.x),
            ("rpm", self.rpm),
        ]
        .iter()
        .map(|(k, v)| (k.to_string(), format!("{v}")))
        .collect();
        if let Some(u) = self.until_released {
            v.push(("until_released".into(), format!("{u}")));
        }
        v.push(("out_every".into(), self.out_every.to_string()));
        v.push(("dump_every".into(), self.dump_every.to_string()));
        v.push(("shear_every".into(), (5 * self.out_every).to_string()));
        v.push(("lib".into(), "fragments".into()));
        v.push(("lost".into(), "warn".into()));
        // restart files at run boundaries, for --resume (they change nothing in the run)
        v.push(("ckpt".into(), "1".into()));
        v.push(("ckdir".into(), super::resume::CKDIR.into()));
        v.extend(self.extra.iter().cloned());
        v
    }
}

/// The last thermo step in a log and whether the tablet phase (after `reset_timestep`) began.
#[cfg(test)]
fn progress_of(log: &str) -> (bool, u64) {
    let (phase2, step, _) = progress_atoms(log);
    (phase2, step)
}

/// `progress_of` and the atom count of that thermo row (its `Atoms` column; 0 without one).
fn progress_atoms(log: &str) -> (bool, u64, u64) {
    let phase2 = log.contains("\nreset_timestep");
    let start = if phase2 {
        log.rfind("\nreset_timestep").unwrap_or(0)
    } else {
        0
    };
    let text = &log[start..];
    let mut last = 0;
    let mut atoms = 0;
    let mut atoms_col: Option<usize> = None;
    let mut in_thermo = false;
    for l in text.lines() {
        let t = l.trim_start();
        if t.starts_with("Step ") {
            in_thermo = true;
            atoms_col = t.split_whitespace().position(|w| w == "Atoms");
            continue;
        }
        if in_thermo {
            let w: Vec<&str> = t.split_whitespace().collect();
            match w.first().and_then(|w| w.parse::<u64>().ok()) {
                Some(s) if s >= last => {
                    last = s;
                    if let Some(n) = atoms_col.and_then(|c| w.get(c)?.parse().ok()) {
                        atoms = n;
                    }
                }
                Some(_) => {}
                None => in_thermo = false,
            }
        }
    }
    if atoms == 0 && start > 0 {
        // the tablet phase has no thermo row yet (its set-up between the runs): the spin-up's
        atoms = progress_atoms(&log[..start]).2;
    }
    (phase2, last, atoms)
}

/// The last thermo row of a log, with its column names (the header line `Step …` of its
/// block): the run's final step (LAMMPS prints a thermo row at every run's last step).
pub(super) fn last_thermo(log: &str) -> Option<(Vec<String>, Vec<f64>)> {
    let mut cols: Vec<String> = Vec::new();
    let mut last = None;
    let mut in_thermo = false;
    for l in log.lines() {
        let t = l.trim_start();
        if t.starts_with("Step ") {
            in_thermo = true;
            cols = t.split_whitespace().map(String::from).collect();
            continue;
        }
        if in_thermo && !t.starts_with("WARNING") {
            let row: Option<Vec<f64>> = t.split_whitespace().map(|w| w.parse().ok()).collect();
            match row {
                Some(r) if r.len() == cols.len() && !r.is_empty() => {
                    last = Some((cols.clone(), r));
                }
                _ => in_thermo = false,
            }
        }
    }
    last
}

/// The steps a job's log shows it ran: the spin-up's (its last thermo step before the first
/// `reset_timestep`) plus the tablet phase's (the log's last thermo step after it; a run
/// continued from a chunk's restart file goes on counting from there). None without a row.
pub fn steps_done(log: &str) -> Option<u64> {
    let step = |text: &str| -> Option<u64> {
        let (cols, row) = last_thermo(text)?;
        let i = cols.iter().position(|c| c == "Step")?;
        Some(row[i] as u64)
    };
    match log.find("\nreset_timestep") {
        None => step(log),
        Some(first) => {
            let spin = step(&log[..first]).unwrap_or(0);
            let last = log.rfind("\nreset_timestep").unwrap_or(first);
            Some(spin + step(&log[last..]).unwrap_or(0))
        }
    }
}

/// Every file the job left in `out` (sub-folders with a trailing `/`), sorted.
fn files_in(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(out)
        .map(|d| {
            d.flatten()
                .map(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    if e.path().is_dir() {
                        format!("{n}/")
                    } else {
                        n
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn stamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (d, s) = (secs / 86400, secs % 86400);
    // civil date from days since 1970-01-01 (Howard Hinnant's algorithm)
    let z = d as i64 + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        s / 3600,
        s / 60 % 60,
        s % 60
    )
}

/// Run the job in `out` (created); returns a summary line.
pub fn run(setup: &Setup, out: &Path, progress: bool) -> Result<String, String> {
    run_job(setup, out, progress, None, None)
}

/// Run the job in `out`, or continue it from `resume` (the folder's own deck, outputs
/// spliced in afterwards); `stop_after`: the test hook that stops the run as SIGTERM does
/// once its log shows that tablet-phase step.
pub fn run_job(
    setup: &Setup,
    out: &Path,
    progress: bool,
    resume: Option<&super::resume::Plan>,
    stop_after: Option<u64>,
) -> Result<String, String> {
    let w = |p: PathBuf, s: &str| {
        std::fs::write(&p, s).map_err(|e| format!("cannot write {}: {e}", p.display()))
    };
    if resume.is_none() {
        std::fs::create_dir_all(out.join("fragments"))
            .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
        w(out.join("miniusp2.in"), DECK)?;
        w(out.join("fragments/disintegrate.in"), FRAGMENT)?;
        w(out.join("fragments/sink.in"), SINK)?;
    }
    std::fs::create_dir_all(out.join(super::resume::CKDIR))
        .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let log_name = match resume {
        Some(p) => {
            super::resume::begin(out, p)?;
            format!("{}/log.lammps", super::resume::PARTDIR)
        }
        None => "log.lammps".to_string(),
    };
    let exe = std::env::current_exe().map_err(|e| format!("cannot find dmp itself: {e}"))?;
    let mut cmd = Command::new(exe);
    cmd.current_dir(out)
        .args(["-in", "miniusp2.in", "-log", &log_name, "-screen", "none"]);
    if !setup.exact {
        // the fast engine: every style of the study deck has an opt loop
        cmd.args(["-sf", "opt"]);
    }
    for (k, v) in setup.vars() {
        cmd.args(["-var", &k, &v]);
    }
    if let Some(p) = resume {
        cmd.args(["-var", "outdir", super::resume::PARTDIR]);
        cmd.args(["-var", "resume_loop", &p.resume_loop.to_string()]);
        cmd.args(["-var", "resume", &p.file]);
    }
    let (nspin, total) = setup.total_steps();
    let args: Vec<String> = cmd
        .get_args()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    // the job's command on the first line (--resume reads its settings there), continuations after
    let line = format!("dmp {}\n", args.join(" "));
    if resume.is_none() {
        std::fs::write(out.join("command.txt"), line).map_err(|e| e.to_string())?;
    } else {
        use std::io::Write;
        std::fs::OpenOptions::new()
            .append(true)
            .open(out.join("command.txt"))
            .and_then(|mut f| f.write_all(line.as_bytes()))
            .map_err(|e| format!("cannot append to command.txt: {e}"))?;
    }
    let t_start = Instant::now();
    // the child reports no progress of its own: this process does, over the whole job
    cmd.env("DMP_PROGRESS", "off");
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the run: {e}"))?;
    // a bar on a terminal, a line every few seconds otherwise (DMP_PROGRESS sets the interval)
    let mut meter = progress.then(|| Meter::new(total, true));
    let log_path = out.join(&log_name);
    // SIGTERM/SIGINT (a batch scheduler's time limit): stop the run, say how to continue
    let _guard = crate::engine::setup::restart::signal::Guard::install();
    let mut stopped: Option<&str> = None;
    let poll = progress::interval()
        .unwrap_or(Duration::from_millis(500))
        .min(Duration::from_millis(500));
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        let sig = crate::engine::setup::restart::signal::caught();
        let log = if meter.is_some() || stop_after.is_some() {
            std::fs::read_to_string(&log_path).ok()
        } else {
            None
        };
        let (phase2, step, atoms) = log.as_deref().map_or((false, 0, 0), progress_atoms);
        // a run continued in the tablet phase has no reset_timestep in its log
        let phase2 = phase2 || resume.is_some_and(|p| p.resume_loop > 0);
        let hook = stop_after.is_some_and(|n| phase2 && step >= n);
        if let Some(why) = sig.or(hook.then_some("--stop-after")) {
            if stopped.is_none() {
                // SAFETY: kill(2) on our own child's pid
                unsafe {
                    libc::kill(child.id() as libc::pid_t, libc::SIGTERM);
                }
                stopped = Some(why);
            }
        }
        if let (Some(m), Some(_)) = (meter.as_mut(), log.as_ref()) {
            let pos = if phase2 { nspin + step } else { step };
            m.phase = if phase2 { "dissolution" } else { "spin-up" }.to_string();
            if pos > 0 {
                // nothing to report before the first thermo row after step 0
                m.update(pos.min(total), pos, atoms);
            }
        }
        std::thread::sleep(poll);
    };
    if let Some(m) = meter.as_mut() {
        m.finish();
    }
    let wall = t_start.elapsed().as_secs_f64();
    if let Some(why) = stopped {
        return Err(format!(
            "stopped ({why}): continue with `dmp study miniusp2 --resume {}`",
            out.display()
        ));
    }
    // killed from outside (a signal to the engine itself, not to this job): stopped, not
    // failed; its restart files continue it (`--resume`), as after a stop of this job
    if let Some(sig) = std::os::unix::process::ExitStatusExt::signal(&status)
        .filter(|&s| [libc::SIGTERM, libc::SIGINT, libc::SIGHUP, libc::SIGKILL].contains(&s))
    {
        return Err(format!(
            "stopped (the engine got signal {sig}): continue with `dmp study miniusp2 --resume {}`",
            out.display()
        ));
    }
    if !status.success() {
        let mut err = String::new();
        if let Some(mut e) = child.stderr.take() {
            use std::io::Read;
            let _ = e.read_to_string(&mut err);
        }
        return Err(format!(
            "the run failed ({status}) in {}: {}",
            out.display(),
            err.trim()
        ));
    }
    if resume.is_some() {
        super::resume::splice(out)?;
    }
    // analysis
    let table = read_table(&out.join("release.txt"), &[TIME, RELEASED])?;
    let rel = Release::from_table(&table)?;
    let t0 = rel.t0(None);
    // the figures' subtitle: the run's parameters, from the command line written above
    let subtitle = super::runinfo::subtitle_in(out);
    write_release(&rel, t0, 566e-6, out, &subtitle)?;
    let snaps =
        crate::compare::dumpread::read_dump(out.join("shear.dump")).map_err(|e| e.to_string())?;
    let st = shear::Settings {
        tablet: vec![4],
        // type 5: converted tablet particles (fluid with the tablet particle's mass)
        fluid: vec![1, 5],
        h: Some(2.45e-3 * setup.scale),
        min_neigh: 6,
    };
    let (_, rows) = shear::analyse(&snaps, &st, Some(setup.dt()))?;
    shear::write_shear(&rows, Some(t0.value()), out, &subtitle)?;
    // ParaView: the OVITO dump's snapshots as a VTK time series (paraview/ovito.pvd)
    let ovito =
        crate::compare::dumpread::read_dump(out.join("ovito.dump")).map_err(|e| e.to_string())?;
    super::paraview::write_series(&ovito, setup.dt(), out)?;
    let means: Vec<f64> = rows
        .iter()
        .map(|r| r.mean)
        .filter(|v| v.is_finite())
        .collect();
    let gmean = means.iter().sum::<f64>() / means.len().max(1) as f64;
    let phi = rel.mass_flow(566e-6).unwrap_or(f64::NAN);
    let log = std::fs::read_to_string(out.join("log.lammps")).unwrap_or_default();
    // atoms lost over the run (thermo_modify lost warn): first "original" to last "current"
    let counts: Vec<(u64, u64)> = log
        .lines()
        .filter_map(|l| l.strip_prefix("WARNING: Lost atoms: original "))
        .filter_map(|r| {
            let w: Vec<&str> = r.split_whitespace().collect();
            Some((w.first()?.parse().ok()?, w.get(2)?.parse().ok()?))
        })
        .collect();
    // said in every summary, 0 included (the job runs with `lost warn`, so a loss does not stop it)
    let lost = match (counts.first(), counts.last()) {
        (Some(a), Some(b)) => format!(
            "; {} atoms lost (of {}; see log.lammps)",
            a.0.saturating_sub(b.1),
            a.0
        ),
        _ => "; 0 atoms lost".to_string(),
    };
    // the steps run, from the log: a run stopped at --until-released ends before `total`
    let steps = steps_done(&log).unwrap_or(total);
    let summary = format!(
        "wall time {wall:.1} s for {steps} steps{lost}; released {:.2} % after {:.3} s, {} tablet particles left; mean flow {phi:.3e} kg/s; mean shear rate on the tablet {gmean:.3} 1/s",
        100.0 * rel.released.last().copied().unwrap_or(0.0),
        rel.t.last().copied().unwrap_or(0.0),
        rel.undissolved.last().copied().unwrap_or(f64::NAN),
    );
    std::fs::write(out.join("summary.txt"), format!("{summary}\n")).map_err(|e| e.to_string())?;
    Ok(summary)
}

pub const USAGE: &str = "\
Usage: dmp study miniusp2 [--out DIR] [--quick] [--scale S] [--time T] [--spinup T] [--D D]
                          [--X X] [--rpm N] [--until-released F] [--var NAME VALUE]... [--exact]
       dmp study miniusp2 --resume DIR
       dmp study batch --scales S,.. --D D,.. --X X,.. --rpm N,.. --out DIR ...  (dmp study batch --help)
Runs the coarse mini-USP II dissolution (embedded deck) on the fast engine (-sf opt; --exact:
the exact, LAMMPS-order engine) with a progress bar and writes
release.csv/.png/.svg, shear.csv/.png/.svg, ovito.dump, paraview/ovito.pvd and the log into DIR
(default study-miniusp2-YYYYMMDD-HHMMSS). The job writes restart files into DIR/restart at
the spin-up's end and at every chunk's start; stopped (SIGTERM, SIGINT, a crash), it continues
with --resume DIR from the latest of them, with the settings it was started with, and gives
the outputs of an uninterrupted job. A job stopped in its spin-up, before the first restart
file, is run again from the beginning by --resume.";

/// The options of `dmp study` with their value counts (`-var` is taken as `--var`).
pub const OPTIONS: &[(&str, usize)] = &[
    ("out", 1),
    ("quick", 0),
    ("scale", 1),
    ("time", 1),
    ("spinup", 1),
    ("D", 1),
    ("X", 1),
    ("rpm", 1),
    ("until-released", 1),
    ("var", 2),
    ("no-progress", 0),
    ("exact", 0),
    ("opt", 0),
    ("resume", 1),
    ("stop-after", 1),
];

/// `dmp study …` (args after `study`).
pub fn main(args: &[String]) -> i32 {
    exit_status(main_inner(args))
}

/// The exit status of `dmp study` (and `dmp study batch`) for its outcome, the error said.
pub fn exit_status(r: Result<(), String>) -> i32 {
    match r {
        Ok(()) => 0,
        // stopped by a signal: the folder is to be continued, no usage text
        Err(e) if e.starts_with("stopped (") => {
            eprintln!("{e}");
            3
        }
        // the run itself failed: its error, no usage text
        Err(e) if e.starts_with("the run failed") => {
            eprintln!("ERROR: {e}");
            1
        }
        Err(e) => {
            eprintln!("ERROR: {e}\n(dmp study --help lists the options)");
            2
        }
    }
}

/// The options of a `dmp study` form, lmp's `-var`/`-v` taken for `--var` (as `dmp run`
/// takes it); `None` when `-h`/`--help` printed the usage.
pub(super) fn parse_args(
    args: &[String],
    usage: &str,
    options: &[(&str, usize)],
) -> Result<Option<Opts>, String> {
    if args.iter().any(|a| a == "-h" || a == "--help") {
        println!("{usage}");
        return Ok(None);
    }
    Opts::parse(&var_spelling(args), options).map(Some)
}

/// lmp's `-var`/`-v` as `--var`.
pub(super) fn var_spelling(args: &[String]) -> Vec<String> {
    args.iter()
        .map(|a| match a.as_str() {
            "-var" | "-v" => "--var".to_string(),
            _ => a.clone(),
        })
        .collect()
}

fn main_inner(args: &[String]) -> Result<(), String> {
    let Some(o) = parse_args(args, USAGE, OPTIONS)? else {
        return Ok(());
    };
    let (stop_after, progress) = invocation(&o, "a job")?;
    if let Some(dir) = o.get("resume") {
        return resume_main(Path::new(dir), progress, stop_after);
    }
    match o.positional.first().map(String::as_str) {
        Some("miniusp2") | None => {}
        Some(other) => {
            return Err(format!(
                "unknown study '{other}': the main job is miniusp2 (the colon and validation decks run with dmp -in)"
            ))
        }
    }
    let mut s = job_options(&o, None)?;
    for (key, field) in [
        ("scale", &mut s.scale),
        ("D", &mut s.d),
        ("X", &mut s.x),
        ("rpm", &mut s.rpm),
    ] {
        if let Some(v) = o.num(key)? {
            *field = v;
        }
    }
    let out = PathBuf::from(
        o.get("out")
            .map(String::from)
            .unwrap_or_else(|| format!("study-miniusp2-{}", stamp())),
    );
    let (_, total) = s.total_steps();
    println!(
        "mini-USP II dissolution: scale {}, {} s spin-up + {} s with the tablet (X = {}, D = {} m^2/s, {} rpm), {total} steps\noutput folder: {}",
        s.scale, s.spinup_time, s.tablet_time, s.x, s.d, s.rpm, out.display()
    );
    let summary = run_job(&s, &out, progress, None, stop_after)?;
    println!("{summary}");
    println!(
        "output folder: {}  ({})",
        out.display(),
        files_in(&out).join(" ")
    );
    Ok(())
}

/// The per-invocation options of `dmp study miniusp2` and `dmp study batch`: `--stop-after N`
/// (the tests' stand-in for a kill) and whether to show progress (no `--no-progress`). With
/// `--resume` there may be no other option: `what` (a job, a batch) continues with the
/// settings it was started with.
pub(super) fn invocation(o: &Opts, what: &str) -> Result<(Option<u64>, bool), String> {
    let stop_after = o
        .get("stop-after")
        .map(|v| {
            v.parse::<u64>()
                .map_err(|_| format!("--stop-after {v}: expected a step count"))
        })
        .transpose()?;
    if o.get("resume").is_some() {
        if let Some((k, _)) =
            o.kv.iter()
                .find(|(k, _)| !matches!(k.as_str(), "resume" | "no-progress" | "stop-after"))
        {
            return Err(format!(
                "--{k} with --resume: {what} continues with the settings it was started with"
            ));
        }
    }
    Ok((stop_after, o.kv.iter().all(|k| k.0 != "no-progress")))
}

/// The job options that `dmp study miniusp2` and `dmp study batch` share, over the quick
/// (`--quick`) or the default setup: `--until-released` (a fraction in (0, 1]), `--time`,
/// `--spinup`, `--var` and `--exact`. `longest`: what `--time` defaults to with
/// `--until-released` (it is then only the longest the run may go).
pub(super) fn job_options(o: &Opts, longest: Option<f64>) -> Result<Setup, String> {
    let mut s = if o.kv.iter().any(|k| k.0 == "quick") {
        Setup::quick()
    } else {
        Setup::default()
    };
    s.until_released = o.num("until-released")?;
    if let Some(u) = s.until_released {
        if u <= 0.0 || u > 1.0 || u.is_nan() {
            return Err(format!(
                "--until-released {u}: a released fraction in (0, 1]"
            ));
        }
        if let Some(t) = longest {
            s.tablet_time = t;
        }
    }
    for (key, field) in [("time", &mut s.tablet_time), ("spinup", &mut s.spinup_time)] {
        if let Some(v) = o.num(key)? {
            *field = v;
        }
    }
    for v in o.all("var") {
        s.extra.push((v[0].clone(), v[1].clone()));
    }
    // the fast engine unless --exact (--opt: the default, kept for older command lines)
    s.exact = o.kv.iter().any(|k| k.0 == "exact");
    Ok(s)
}

/// `dmp study miniusp2 --resume DIR`.
fn resume_main(dir: &Path, progress: bool, stop_after: Option<u64>) -> Result<(), String> {
    let s = Setup::from_command(dir)?;
    if dir.join("summary.txt").exists() {
        return Err(format!(
            "{} holds a finished job (summary.txt): nothing to continue",
            dir.display()
        ));
    }
    // a continued run that was itself stopped: its outputs first
    super::resume::splice(dir)?;
    let (nspin, total) = s.total_steps();
    let Some(plan) = super::resume::latest(dir, (total - nspin) / s.total_chunks().max(1))? else {
        // stopped in the spin-up, before its first checkpoint (and before any dump frame):
        // nothing to continue from, so the job runs again from its start with its settings
        println!(
            "no restart file in {}: the job stopped in its spin-up, before its first checkpoint; starting it again from the beginning, with the settings of {}",
            dir.join(super::resume::CKDIR).display(),
            dir.join("command.txt").display()
        );
        super::resume::clear_for_restart(dir)?;
        let summary = run_job(&s, dir, progress, None, stop_after)?;
        println!("{summary}");
        println!(
            "output folder: {}  ({})",
            dir.display(),
            files_in(dir).join(" ")
        );
        return Ok(());
    };
    println!(
        "continuing {} from {} (tablet-phase step {}{})",
        dir.display(),
        plan.file,
        plan.step,
        if plan.resume_loop == 0 {
            ", the spin-up's end".to_string()
        } else {
            format!(", chunk {}", plan.resume_loop)
        }
    );
    let summary = run_job(&s, dir, progress, Some(&plan), stop_after)?;
    println!("{summary}");
    println!(
        "output folder: {}  ({})",
        dir.display(),
        files_in(dir).join(" ")
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn steps_and_progress() {
        let s = Setup::default();
        let (nspin, total) = s.total_steps();
        assert_eq!(nspin, (0.5 / 1.8e-4f64).round() as u64);
        assert_eq!(total, nspin + 80 * (0.05 / 1.8e-4f64).round() as u64);
        let log = "x\n   Step Time\n 0 0\n 50 0.1\nLoop time\nreset_timestep  0\n  Step Time\n 0 0\n 20 0.1\n";
        assert_eq!(progress_of(log), (true, 20));
        assert_eq!(progress_of("  Step Time\n 0 0\n 70 1\n"), (false, 70));
        assert_eq!(stamp().len(), 15);
    }

    /// The steps of a job are those its log shows, not the planned total: a spin-up of 1667
    /// steps and a tablet phase stopped (until_released) after 15,290 of its 666,667.
    #[test]
    fn steps_done_from_the_log() {
        let log = "  Step Time Atoms\n 0 0 10\n 1650 0.297 10\n 1667 0.30006 10\nLoop time of 1 on 1 procs for 1667 steps with 10 atoms\n\
reset_timestep 0\n  Step Time Atoms\n 0 0 10\n 278 0.05004 10\nLoop time\nminiusp2: released 0.91 >= 0.9 at step 15290: stopping\n   Step Time Atoms\n 15012 2.70216 10\n 15290 2.7522 10\nLoop time of 2 on 1 procs for 278 steps with 10 atoms\n";
        assert_eq!(steps_done(log), Some(1667 + 15290));
        assert_eq!(steps_done("  Step Time\n 0 0\n 70 1\n"), Some(70));
        assert_eq!(steps_done("no thermo"), None);
        // continued from the spin-up's end: the spliced log has a second reset_timestep
        let resumed = format!("{log}reset_timestep 0\n  Step Time Atoms\n 0 0 10\n 300 0.054 10\n");
        assert_eq!(steps_done(&resumed), Some(1667 + 300));
        let (cols, row) = last_thermo(log).unwrap();
        assert_eq!((cols[1].as_str(), row[1]), ("Time", 2.7522));
    }
}
