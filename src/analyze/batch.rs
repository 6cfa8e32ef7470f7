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
//! folder to run it again. SIGTERM/SIGINT stops the batch with the line that continues it; so
//! does a run whose engine process was killed by a signal (it is stopped, not failed).

use super::batch_summary::{report_line, FAILED};
pub use super::batch_summary::{summarize, Row, Run};
use super::study::{self, Setup};
use super::Opts;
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
released fraction, times to 50 % and 90 % (t50, t90: interpolated between the release rows,
the run's last step from its log counting as the last row, so a run stopped at
--until-released 0.9 has its t90 even where release.txt ends just below 90 %; `> T` where
the run ended at T below that release), the release stages' start times, mass flow phi,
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
    // a run to a released fraction: --time is only its longest
    let mut base = study::job_options(o, Some(120.0))?;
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
    let scales = list(o, "scales", base.scale)?;
    let ds = list(o, "D", base.d)?;
    let xs = list(o, "X", base.x)?;
    let rpms = list(o, "rpm", base.rpm)?;
    for (k, v) in [("scales", &scales), ("D", &ds)] {
        if let Some(bad) = v.iter().find(|x| x.is_nan() || **x <= 0.0) {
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
    let Some(o) = study::parse_args(args, USAGE, OPTIONS)? else {
        return Ok(());
    };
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
    let (stop_after, progress) = study::invocation(&o, "a batch")?;
    let (dir, o) = match o.get("resume") {
        Some(d) => {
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
            let own: Vec<String> = strip_invocation(&study::var_spelling(args));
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
    match super::resume::latest(rd, (total - nspin) / s.total_chunks().max(1))? {
        Some(plan) => {
            println!(
                "{head}: continuing from {} (tablet-phase step {})",
                plan.file, plan.step
            );
            study::run_job(s, rd, progress, Some(&plan), stop_after)
        }
        None => {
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
        let a: Vec<String> = "--out d --no-progress --stop-after 5 --D 1"
            .split_whitespace()
            .map(String::from)
            .collect();
        assert_eq!(strip_invocation(&a), ["--out", "d", "--D", "1"]);
    }
}
