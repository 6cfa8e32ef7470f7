//! `dmp compare`: run a deck on the native engine and on the reference LAMMPS, or compare files
//! the user brings (`dmp run --engine lammps` is in run_lammps.rs).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Instant, SystemTime};

use super::diff::{compare_dumps, compare_logs, Report, Timing, Tolerance};
use super::dumpread::group_dumps;
use super::dumpread::{is_dump_file, read_dump, read_dump_pattern, Snapshot};
use super::lmp;
use super::logread::{read_log, Log};
use super::upgrade::upgrade_deck;
use super::windows::{compare_log_windows, WindowKey, WindowSpec};

const USAGE: &str = "\
usage: dmp compare deck.in [-var NAME VALUE...] [--var-native NAME VALUE...] [--var-lmp NAME VALUE...]
                   [--lmp PATH] [--np N] [--rtol R] [--atol A] [--json FILE] [--stats [--windows W]]
                   [--keep DIR] [--native PATH] [--sf opt]
       dmp compare --logs A.log B.log [--dumps 'A.*' 'B.*'] [--rtol R] [--atol A] [--json FILE] [--stats]
       dmp compare --logs A.log B.log (--window-steps N | --window-time T) [--spread K]
       dmp compare --dumps A B ...

Runs the deck on the native engine (this dmp, or --native / $DMP_NATIVE) and on the reference
LAMMPS (--lmp, $DMP_LMP, .lammps/bin/lmp, PATH; under the venv's mpirun with --np), each in a
temporary copy of the deck's folder, and compares every thermo column of every run and every
dump file both wrote (atoms matched by id). A value passes if |a-b| <= atol or
|a-b| <= rtol * (the column's largest magnitude: over the run for thermo, over the snapshot for
dumps). Default rtol 1e-10, atol 0.
-var applies to both engines, --var-native / --var-lmp to one only.
--stats compares means and standard deviations over W windows per run (default 4).
--window-steps N / --window-time T join the thermo rows of all runs (in order, the repeated row
of each run boundary dropped; a run that starts below the last step, after reset_timestep, starts
a new part) and compare the mean and standard deviation of every column in windows of N steps
(Step column) or T time units (Time column: thermo keyword time), aligned to multiples of N or T,
over the range both logs cover. A window's mean or sd agrees within tolerance, or within K pooled
standard deviations |a-b| <= K*sqrt((sd_a^2+sd_b^2)/2) (--spread K, default 2). Dumps: as --stats.
--sf opt runs the native side on the fast engine (`dmp -sf opt`: reordered, vectorised sums),
which agrees with LAMMPS to rounding, not to the bit: the default rtol is then 1e-8.
Exit: 0 within tolerance, 1 not, 2 when an engine failed or the outputs cannot be compared.";

/// The long options `parse_opts` takes (`dmp compare --help` declares the same).
pub const OPTIONS: &[&str] = &[
    "--var",
    "--var-native",
    "--var-lmp",
    "--lmp",
    "--native",
    "--np",
    "--rtol",
    "--atol",
    "--json",
    "--stats",
    "--windows",
    "--window-steps",
    "--window-time",
    "--spread",
    "--keep",
    "--logs",
    "--dumps",
    "--sf",
];

#[derive(Default)]
struct Opts {
    deck: Option<String>,
    vars: Vec<Vec<String>>,
    vars_native: Vec<Vec<String>>,
    vars_lmp: Vec<Vec<String>>,
    lmp: Option<String>,
    native: Option<String>,
    np: Option<u32>,
    tol: Tolerance,
    json: Option<String>,
    stats: bool,
    windows: usize,
    /// `--windows W` given (it cannot go with --window-steps/--window-time)
    windows_given: bool,
    /// `--window-steps` / `--window-time`
    window: Option<WindowSpec>,
    spread: Option<f64>,
    keep: Option<String>,
    logs: Option<(String, String)>,
    dumps: Vec<(String, String)>,
    /// `--sf opt`: the native run uses the opt engine
    opt: bool,
}

/// Takes `NAME VALUE...` after a -var flag: values run until the next argument starting with '-'
/// (the same rule as lmp's own -var).
fn take_var(args: &[String], k: &mut usize) -> Result<Vec<String>, String> {
    let flag = &args[*k];
    let mut v = Vec::new();
    while *k + 1 < args.len() && (v.is_empty() || !args[*k + 1].starts_with('-')) {
        *k += 1;
        v.push(args[*k].clone());
    }
    if v.len() < 2 {
        return Err(format!("{flag} needs a name and at least one value"));
    }
    Ok(v)
}

fn parse_opts(args: &[String]) -> Result<Opts, String> {
    let mut o = Opts {
        windows: 4,
        ..Default::default()
    };
    let mut k = 0;
    let mut rtol_given = false;
    let val = |k: &mut usize, n: usize| -> Result<Vec<String>, String> {
        let flag = args[*k].clone();
        let v: Vec<String> = args
            .get(*k + 1..*k + 1 + n)
            .map(|s| s.to_vec())
            .unwrap_or_default();
        if v.len() != n {
            return Err(format!(
                "{flag} needs {n} argument{}",
                if n > 1 { "s" } else { "" }
            ));
        }
        *k += n;
        Ok(v)
    };
    let num = |s: &str, flag: &str| -> Result<f64, String> {
        s.parse::<f64>()
            .ok()
            .filter(|v| *v >= 0.0)
            .ok_or_else(|| format!("{flag}: '{s}' is not a non-negative number"))
    };
    while k < args.len() {
        let a = args[k].as_str();
        match a {
            "-h" | "--help" => return Err(String::new()),
            "-var" | "-v" | "--var" => o.vars.push(take_var(args, &mut k)?),
            "--var-native" => o.vars_native.push(take_var(args, &mut k)?),
            "--var-lmp" => o.vars_lmp.push(take_var(args, &mut k)?),
            "--lmp" => o.lmp = Some(val(&mut k, 1)?.remove(0)),
            "--native" => o.native = Some(val(&mut k, 1)?.remove(0)),
            "--np" => {
                let v = val(&mut k, 1)?.remove(0);
                o.np = Some(
                    v.parse()
                        .ok()
                        .filter(|n| *n >= 1)
                        .ok_or(format!("--np: '{v}' is not a positive integer"))?,
                );
            }
            "--rtol" => {
                o.tol.rtol = num(&val(&mut k, 1)?[0], a)?;
                rtol_given = true;
            }
            "--sf" | "-sf" | "--suffix" | "-suffix" => {
                let v = val(&mut k, 1)?.remove(0);
                match v.as_str() {
                    "opt" => o.opt = true,
                    "off" | "none" => o.opt = false,
                    _ => {
                        return Err(format!(
                        "{a}: '{v}' is not a suffix dmp has (opt; the GPU engine is not built yet)"
                    ))
                    }
                }
            }
            "--atol" => o.tol.atol = num(&val(&mut k, 1)?[0], a)?,
            "--json" => o.json = Some(val(&mut k, 1)?.remove(0)),
            "--stats" => o.stats = true,
            "--window-steps" | "--window-time" => {
                let v = val(&mut k, 1)?.remove(0);
                if o.window.is_some() {
                    return Err("give one of --window-steps and --window-time, once".into());
                }
                let key = if a == "--window-steps" {
                    WindowKey::Step
                } else {
                    WindowKey::Time
                };
                let width = match key {
                    WindowKey::Step => v
                        .parse::<u64>()
                        .ok()
                        .filter(|n| *n >= 1)
                        .map(|n| n as f64)
                        .ok_or(format!(
                            "{a}: '{v}' is not a positive whole number of steps"
                        ))?,
                    WindowKey::Time => v
                        .parse::<f64>()
                        .ok()
                        .filter(|t| t.is_finite() && *t > 0.0)
                        .ok_or(format!("{a}: '{v}' is not a positive time"))?,
                };
                o.window = Some(WindowSpec {
                    key,
                    width,
                    spread: 2.0,
                });
            }
            "--spread" => o.spread = Some(num(&val(&mut k, 1)?[0], a)?),
            "--windows" => {
                o.windows_given = true;
                let v = val(&mut k, 1)?.remove(0);
                o.windows = v
                    .parse()
                    .ok()
                    .filter(|n| *n >= 1)
                    .ok_or(format!("--windows: '{v}' is not a positive integer"))?;
            }
            "--keep" => o.keep = Some(val(&mut k, 1)?.remove(0)),
            "--logs" => {
                let mut v = val(&mut k, 2)?;
                let b = v.pop().unwrap_or_default();
                o.logs = Some((v.pop().unwrap_or_default(), b));
            }
            "--dumps" => {
                let mut v = val(&mut k, 2)?;
                let b = v.pop().unwrap_or_default();
                o.dumps.push((v.pop().unwrap_or_default(), b));
            }
            "-in" | "-i" => o.deck = Some(val(&mut k, 1)?.remove(0)),
            _ if !a.starts_with('-') && o.deck.is_none() => o.deck = Some(a.to_string()),
            _ => {
                let mut m = format!("unknown argument '{a}'");
                if let Some(s) = crate::api::suggest(a, OPTIONS.iter().copied()) {
                    m.push_str(&format!("; did you mean '{s}'?"));
                }
                return Err(m);
            }
        }
        k += 1;
    }
    if let Some(w) = o.window.as_mut() {
        if o.windows_given {
            return Err(
                "--windows W (windows per run, with --stats) cannot go with --window-steps/--window-time"
                    .into(),
            );
        }
        if let Some(k) = o.spread {
            w.spread = k;
        }
        // dumps are compared snapshot by snapshot as with --stats
        o.stats = true;
    } else if o.spread.is_some() {
        return Err("--spread K goes with --window-steps N or --window-time T".into());
    }
    if o.opt && !rtol_given {
        o.tol.rtol = 1e-8;
    }
    if o.opt && o.deck.is_none() {
        return Err("--sf opt needs a deck (it selects the engine dmp runs it on)".into());
    }
    if o.deck.is_some() && (o.logs.is_some() || !o.dumps.is_empty()) {
        return Err("give either a deck or --logs/--dumps, not both".into());
    }
    if o.deck.is_none() && o.logs.is_none() && o.dumps.is_empty() {
        return Err("no deck given".into());
    }
    Ok(o)
}

/// `dmp compare ...` writing its report to stdout and explanations to stderr.
pub fn compare_main(args: &[String]) -> i32 {
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    compare_with(args, &mut stdout.lock(), &mut stderr.lock())
}

/// `dmp compare` with its output streams given (for tests and embedding).
pub fn compare_with(args: &[String], out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let o = match parse_opts(args) {
        Ok(o) => o,
        Err(e) if e.is_empty() => {
            let _ = writeln!(out, "{USAGE}");
            return 0;
        }
        Err(e) => {
            let _ = writeln!(err, "dmp compare: {e}\n\n{USAGE}");
            return 2;
        }
    };
    let mode = if o.window.is_some() {
        "windows"
    } else if o.stats {
        "stats"
    } else {
        "per-step"
    };
    let stats = o.stats.then_some(o.windows);
    let mut rep;
    if let Some(deck) = o.deck.clone() {
        rep = Report::new(mode, o.tol, "native", "lammps");
        if let Err(code) = run_both(&o, &deck, &mut rep, out, err) {
            return code;
        }
    } else {
        let (la, lb) = match &o.logs {
            Some((a, b)) => (a.clone(), b.clone()),
            None => (o.dumps[0].0.clone(), o.dumps[0].1.clone()),
        };
        rep = Report::new(mode, o.tol, &la, &lb);
        if let Some((a, b)) = &o.logs {
            match (read_log(a), read_log(b)) {
                (Ok(x), Ok(y)) => thermo(&o, &x, &y, stats, &mut rep),
                (Err(e), _) | (_, Err(e)) => rep.problems.push(e.to_string()),
            }
        }
        for (a, b) in &o.dumps {
            match (read_dump_pattern(a), read_dump_pattern(b)) {
                (Ok(x), Ok(y)) => {
                    compare_dumps(&format!("{a} | {b}"), &x, &y, &o.tol, o.stats, &mut rep)
                }
                (Err(e), _) | (_, Err(e)) => rep.problems.push(e.to_string()),
            }
        }
    }
    rep.finish();
    let _ = write!(out, "{}", rep.render());
    if let Some(j) = &o.json {
        match serde_json::to_string_pretty(&rep) {
            Ok(s) => {
                if let Err(e) = std::fs::write(j, s + "\n") {
                    let _ = writeln!(err, "dmp compare: cannot write {j}: {e}");
                    return 2;
                }
            }
            Err(e) => {
                let _ = writeln!(err, "dmp compare: cannot encode the report: {e}");
                return 2;
            }
        }
    }
    rep.exit_code
}

/// The thermo comparison the options ask for: windows over the joined runs, or run by run.
fn thermo(o: &Opts, a: &Log, b: &Log, stats: Option<usize>, rep: &mut Report) {
    match &o.window {
        Some(w) => compare_log_windows(a, b, &o.tol, w, rep),
        None => compare_logs(a, b, &o.tol, stats, rep),
    }
}

/// A working directory, removed on drop unless kept.
struct WorkDir {
    path: PathBuf,
    keep: bool,
}

impl Drop for WorkDir {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

fn unique_temp(tag: &str) -> PathBuf {
    let nanos = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    std::env::temp_dir().join(format!("dmp-{tag}-{}-{nanos}", std::process::id()))
}

const COPY_LIMIT: u64 = 512 << 20;

/// Copies `src` (a deck's folder) into `dst`, skipping hidden entries and `target/`.
fn copy_tree(src: &Path, dst: &Path, budget: &mut u64, skip: Option<&Path>) -> Result<(), String> {
    std::fs::create_dir_all(dst).map_err(|e| format!("cannot create {}: {e}", dst.display()))?;
    let rd = std::fs::read_dir(src).map_err(|e| format!("cannot list {}: {e}", src.display()))?;
    for e in rd.flatten() {
        let name = e.file_name();
        let n = name.to_string_lossy();
        if n.starts_with('.') || n == "target" {
            continue;
        }
        let p = e.path();
        if skip.is_some_and(|s| p.canonicalize().ok().as_deref() == Some(s)) {
            continue;
        }
        let ft = match e.file_type() {
            Ok(t) => t,
            Err(_) => continue,
        };
        if ft.is_dir() {
            copy_tree(&p, &dst.join(&name), budget, skip)?;
        } else if ft.is_file() || ft.is_symlink() && p.is_file() {
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            if len > *budget {
                return Err(format!(
                    "the deck's folder {} holds more than {} MiB; move the deck and its data files to a folder of their own",
                    src.display(),
                    COPY_LIMIT >> 20
                ));
            }
            *budget -= len;
            std::fs::copy(&p, dst.join(&name))
                .map_err(|e| format!("cannot copy {}: {e}", p.display()))?;
        }
    }
    Ok(())
}

type FileStamp = BTreeMap<String, (u64, Option<SystemTime>)>;

fn stamp(dir: &Path) -> FileStamp {
    fn walk(base: &Path, dir: &Path, m: &mut FileStamp) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(base, &p, m);
            } else if let Ok(md) = e.metadata() {
                let rel = p
                    .strip_prefix(base)
                    .unwrap_or(&p)
                    .to_string_lossy()
                    .replace('\\', "/");
                m.insert(rel, (md.len(), md.modified().ok()));
            }
        }
    }
    let mut m = BTreeMap::new();
    walk(dir, dir, &mut m);
    m
}

/// Files that are new or changed since `before`.
fn written(dir: &Path, before: &FileStamp) -> Vec<String> {
    stamp(dir)
        .into_iter()
        .filter(|(k, v)| before.get(k) != Some(v))
        .map(|(k, _)| k)
        .collect()
}

struct EngineRun {
    ok: bool,
    seconds: f64,
    explain: String,
}

fn var_args(sets: &[&[Vec<String>]]) -> Vec<String> {
    let mut v = Vec::new();
    for set in sets {
        for var in set.iter() {
            v.push("-var".to_string());
            v.extend(var.iter().cloned());
        }
    }
    v
}

fn run_engine(mut cmd: Command, dir: &Path, label: &str) -> EngineRun {
    cmd.current_dir(dir)
        .stdin(Stdio::null())
        .env("OMP_NUM_THREADS", "1");
    let t0 = Instant::now();
    let out = cmd.output();
    let seconds = t0.elapsed().as_secs_f64();
    let log_tail = std::fs::read_to_string(dir.join("log.lammps"))
        .map(|t| lmp::tail_lines(&t, 15))
        .unwrap_or_default();
    match out {
        Err(e) => EngineRun {
            ok: false,
            seconds,
            explain: format!("{label}: cannot start {:?}: {e}", cmd.get_program()),
        },
        Ok(o) => {
            let stderr = String::from_utf8_lossy(&o.stderr);
            let stdout = String::from_utf8_lossy(&o.stdout);
            let has_error = log_tail.lines().any(|l| l.starts_with("ERROR"));
            let ok = o.status.success() && !has_error;
            let mut explain = String::new();
            if !ok {
                explain = format!(
                    "{label} failed (exit {}):\n--- last lines of its log.lammps ---\n{}\n--- its stdout/stderr ---\n{}",
                    o.status.code().map_or("by signal".into(), |c| c.to_string()),
                    if log_tail.is_empty() { "(no log.lammps)".to_string() } else { log_tail },
                    lmp::tail_lines(&format!("{stdout}{stderr}"), 15)
                );
            }
            EngineRun {
                ok,
                seconds,
                explain,
            }
        }
    }
}

/// The literal `include` files of a deck (relative to its folder).
fn include_files(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let w: Vec<&str> = l
                .split('#')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .collect();
            (w.len() >= 2 && w[0] == "include" && !w[1].contains('$'))
                .then(|| w[1].trim_matches(['"', '\'']).to_string())
        })
        .collect()
}

/// Upgrades legacy meso names in `deck` and its literal includes inside `dir`; returns what changed.
fn upgrade_copy(dir: &Path, deck: &str) -> Vec<String> {
    let mut done = Vec::new();
    let mut todo = vec![deck.to_string()];
    let mut seen = std::collections::BTreeSet::new();
    while let Some(f) = todo.pop() {
        if !seen.insert(f.clone()) {
            continue;
        }
        let p = dir.join(&f);
        let Ok(text) = std::fs::read_to_string(&p) else {
            continue;
        };
        todo.extend(include_files(&text));
        let up = upgrade_deck(&text);
        if !up.renames.is_empty() && std::fs::write(&p, &up.text).is_ok() {
            for r in up.renames {
                done.push(format!("{f}:{}: {} -> {}", r.line, r.old, r.new));
            }
        }
    }
    done
}

fn read_outputs(dir: &Path, files: &[String]) -> Result<Vec<(String, Vec<Snapshot>)>, String> {
    let mut v = Vec::new();
    for f in files {
        let p = dir.join(f);
        if f != "log.lammps" && is_dump_file(&p) {
            v.push((f.clone(), read_dump(&p).map_err(|e| e.to_string())?));
        }
    }
    Ok(v)
}

fn run_both(
    o: &Opts,
    deck: &str,
    rep: &mut Report,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), i32> {
    let fail = |err: &mut dyn Write, msg: &str| {
        let _ = writeln!(err, "dmp compare: {msg}");
        2
    };
    let deck_path = PathBuf::from(deck);
    let text = std::fs::read_to_string(&deck_path)
        .map_err(|e| fail(err, &format!("cannot read {deck}: {e}")))?;
    let deck_dir = match deck_path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let deck_name = deck_path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();

    // 1. the reference binary and what it can do
    let lmp_path = lmp::find_lmp(o.lmp.as_deref()).map_err(|e| fail(err, &e))?;
    let caps = lmp::query(&lmp_path).map_err(|e| fail(err, &e))?;
    let up = upgrade_deck(&text);
    let needs = lmp::scan_deck(&up.text, deck, &deck_dir);
    let lacks = lmp::missing(&caps, &needs);
    if !lacks.is_empty() {
        return Err(fail(err, &lmp::explain_missing(&lmp_path, &caps, &lacks)));
    }
    if !caps.version().contains(lmp::PINNED_VERSION) {
        rep.notes.push(format!(
            "reference binary {} is LAMMPS {}, not the pinned {}",
            lmp_path.display(),
            caps.version(),
            lmp::PINNED_VERSION
        ));
    }

    // 2. working copies
    let keep_root = o.keep.as_ref().map(PathBuf::from);
    let (dir_a, dir_b) = match &keep_root {
        Some(k) => (k.join("native"), k.join("lammps")),
        None => {
            let t = unique_temp("compare");
            (t.join("native"), t.join("lammps"))
        }
    };
    for d in [&dir_a, &dir_b] {
        if d.exists()
            && std::fs::read_dir(d)
                .map(|mut r| r.next().is_some())
                .unwrap_or(false)
        {
            return Err(fail(
                err,
                &format!("--keep: {} exists and is not empty", d.display()),
            ));
        }
    }
    let root = dir_a.parent().map(Path::to_path_buf).unwrap_or_default();
    let _guard = WorkDir {
        path: root.clone(),
        keep: keep_root.is_some(),
    };
    let skip = root.canonicalize().ok();
    for d in [&dir_a, &dir_b] {
        let mut budget = COPY_LIMIT;
        std::fs::create_dir_all(&root)
            .map_err(|e| fail(err, &format!("cannot create {}: {e}", root.display())))?;
        let skip = skip.clone().or_else(|| root.canonicalize().ok());
        copy_tree(&deck_dir, d, &mut budget, skip.as_deref()).map_err(|e| fail(err, &e))?;
    }
    let upgraded = upgrade_copy(&dir_b, &deck_name);
    if !upgraded.is_empty() {
        let _ = writeln!(
            out,
            "note: the deck uses pre-2020 USER-SPH names that LAMMPS 22Jul2025 rejects; the copy given to lmp was upgraded ({}):",
            upgraded.len()
        );
        for u in &upgraded {
            let _ = writeln!(out, "  {u}");
        }
        rep.notes.push(format!(
            "lmp ran an upgraded copy of the deck ({} legacy names renamed)",
            upgraded.len()
        ));
    }

    // 3. can the native engine run it? (`dmp check` takes deck files only, no -var)
    let native = match o
        .native
        .clone()
        .or_else(|| std::env::var("DMP_NATIVE").ok().filter(|s| !s.is_empty()))
    {
        Some(p) => PathBuf::from(p),
        None => std::env::current_exe()
            .map_err(|e| fail(err, &format!("cannot find dmp itself: {e}")))?,
    };
    let native_vars = var_args(&[&o.vars, &o.vars_native]);
    let lmp_vars = var_args(&[&o.vars, &o.vars_lmp]);
    let chk = Command::new(&native)
        .arg("check")
        .arg(&deck_name)
        .current_dir(&dir_a)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| fail(err, &format!("cannot run {} check: {e}", native.display())))?;
    // `dmp check` is a static pass and can flag what a run accepts (a name an include with a
    // substitution defines, ...): its findings are reported, and both engines run all the same
    let checked = chk.status.success();
    let findings = format!(
        "{}{}",
        String::from_utf8_lossy(&chk.stdout),
        String::from_utf8_lossy(&chk.stderr)
    );
    if !checked {
        let _ = writeln!(
            out,
            "note: `dmp check {deck}` reports problems (exit {}); both engines run all the same:\n{findings}",
            chk.status.code().unwrap_or(-1),
        );
        rep.notes.push(format!(
            "dmp check reported problems on {deck}; both engines were run"
        ));
    }

    // 4. run both, one after the other so the timings are fair
    let before_a = stamp(&dir_a);
    let before_b = stamp(&dir_b);
    let mut cmd_a = Command::new(&native);
    if o.opt {
        cmd_a.args(["-sf", "opt"]);
        rep.notes
            .push("native side: the opt engine (-sf opt)".into());
    }
    cmd_a.args(["-in", &deck_name]).args(&native_vars).args([
        "-log",
        "log.lammps",
        "-screen",
        "none",
    ]);
    let run_a = run_engine(cmd_a, &dir_a, "native engine");
    // a deck `dmp check` flagged that the native engine then could not run: as before, lmp
    // is not run for nothing
    if !checked && !run_a.ok {
        let _ = writeln!(
            err,
            "dmp compare: the native engine cannot run this deck (`dmp check {deck}` exit {}):\n{findings}",
            chk.status.code().unwrap_or(-1)
        );
        let _ = writeln!(err, "dmp compare: {}", run_a.explain);
        return Err(2);
    }
    let mut cmd_b = match o.np {
        Some(n) => {
            let mut c = Command::new(lmp::mpirun_for(&lmp_path));
            c.arg("-np").arg(n.to_string()).arg(&lmp_path);
            c
        }
        None => Command::new(&lmp_path),
    };
    cmd_b
        .args(["-in", &deck_name])
        .args(&lmp_vars)
        .args(["-log", "log.lammps", "-screen", "none"]);
    let run_b = run_engine(cmd_b, &dir_b, "lammps");
    if !run_a.ok || !run_b.ok {
        for r in [&run_a, &run_b] {
            if !r.ok {
                let _ = writeln!(err, "dmp compare: {}", r.explain);
            }
        }
        return Err(2);
    }
    rep.timing = Some(Timing {
        a_seconds: run_a.seconds,
        b_seconds: run_b.seconds,
        ratio: if run_a.seconds > 0.0 {
            run_b.seconds / run_a.seconds
        } else {
            f64::INFINITY
        },
    });
    if keep_root.is_some() {
        rep.notes.push(format!(
            "working folders kept: {} and {}",
            dir_a.display(),
            dir_b.display()
        ));
    }

    // 5. compare
    let stats = o.stats.then_some(o.windows);
    match (
        read_log(dir_a.join("log.lammps")),
        read_log(dir_b.join("log.lammps")),
    ) {
        (Ok(a), Ok(b)) => thermo(o, &a, &b, stats, rep),
        (Err(e), _) | (_, Err(e)) => rep.problems.push(format!("cannot read a log: {e}")),
    }
    let wa = written(&dir_a, &before_a);
    let wb = written(&dir_b, &before_b);
    let (da, db) = match (read_outputs(&dir_a, &wa), read_outputs(&dir_b, &wb)) {
        (Ok(a), Ok(b)) => (group_dumps(a), group_dumps(b)),
        (Err(e), _) | (_, Err(e)) => {
            rep.problems.push(format!("cannot read a dump: {e}"));
            (BTreeMap::new(), BTreeMap::new())
        }
    };
    for (name, sa) in &da {
        match db.get(name) {
            Some(sb) => compare_dumps(name, sa, sb, &o.tol, o.stats, rep),
            None => rep
                .problems
                .push(format!("dump {name} was written by the native engine only")),
        }
    }
    for name in db.keys().filter(|n| !da.contains_key(*n)) {
        rep.problems
            .push(format!("dump {name} was written by lammps only"));
    }
    let other = |w: &[String], d: &BTreeMap<String, Vec<Snapshot>>| -> Vec<String> {
        w.iter()
            .filter(|f| {
                *f != "log.lammps"
                    && !d.contains_key(*f)
                    && !d.keys().any(|k| k.contains('*') && glob_match(k, f))
            })
            .cloned()
            .collect()
    };
    let (oa, ob) = (other(&wa, &da), other(&wb, &db));
    if !oa.is_empty() || !ob.is_empty() {
        rep.notes.push(format!(
            "other files written (not compared): native [{}], lammps [{}]",
            oa.join(" "),
            ob.join(" ")
        ));
    }
    Ok(())
}

fn glob_match(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        Some((a, b)) => name.len() >= a.len() + b.len() && name.starts_with(a) && name.ends_with(b),
        None => pattern == name,
    }
}
