//! The command line: `lmp`-compatible single-dash options walked by hand (`-in`, `-var`,
//! `-log`, `-screen`, `-echo`, `-nocite`, `-skiprun`, `-help`), and dmp's own subcommands
//! (`run`, `check`, `styles`, `compare`, `upgrade`, `analyze`, `study`) through clap.

use crate::input::Interpreter;
use crate::output::Output;
use clap::{Parser, Subcommand};
use std::io::Write;

/// Print to stdout, ignoring a closed pipe (`dmp styles | head`).
fn say(s: &str) {
    let _ = std::io::stdout().write_all(s.as_bytes());
}

/// Options of an `lmp`-style invocation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LmpArgs {
    pub input: Option<String>,
    pub vars: Vec<(String, Vec<String>)>,
    /// `None`: `log.lammps`; `Some("none")`: no log.
    pub log: Option<String>,
    /// `None`: stdout; `Some("none")`: no screen output.
    pub screen: Option<String>,
    pub echo: Option<String>,
    pub nocite: bool,
    pub skiprun: bool,
    pub help: bool,
    pub allow_shell: bool,
    /// `--allow-write-anywhere`: lift the write sandbox (writes outside the working folder).
    pub allow_write_anywhere: bool,
    /// `-sf/-suffix NAME`: the accelerator suffix (dmp: `opt`).
    pub suffix: Option<String>,
    /// `-restart2data in out`: convert a restart file to a data file and exit.
    pub restart2data: Option<(String, String)>,
}

pub const LMP_USAGE: &str = "\
Usage: dmp [options]              (reads the deck from stdin without -in)
       dmp run deck.in [options]
Options (as lmp):
  -in/-i file              input deck
  -var/-v name v1 v2 ...   define an index-style variable before the deck runs
  -log/-l file|none        log file (default log.lammps)
  -screen/-sc file|none    screen output to a file, or none
  -echo/-e none|screen|log|both   echo input lines (default log)
  -nocite/-nc              accepted and ignored (dmp prints no citations)
  -skiprun/-sr             run and minimize do nothing
  -sf/-suffix opt          fast engine: styles with an opt loop run it (gather over full
                           neighbor lists, SIMD; the same bits on any thread count)
  -pk/-package NAME ...    accepted (no package options apply to dmp)
  -help/-h                 this text
  --allow-shell            let the deck run the shell command
  --allow-write-anywhere   let the deck write files outside the working folder (logs, dumps,
                           print files, write_data, write_restart); also DMP_ALLOW_WRITE_ANYWHERE=1
  -restart2data/-r2data in out   convert a binary restart file to a data file
Subcommands: run, check, styles, compare, upgrade, analyze, study (dmp help <subcommand>)";

/// Walk an `lmp` argv (without the program name). `positional`: accept one bare word as
/// the deck (for `dmp run deck.in`).
pub fn parse_lmp_args(args: &[String], positional: bool) -> Result<LmpArgs, String> {
    let mut a = LmpArgs::default();
    let mut i = 0;
    let need = |i: usize, opt: &str| -> Result<String, String> {
        args.get(i + 1)
            .cloned()
            .ok_or_else(|| format!("Invalid command-line argument: {opt} needs a value"))
    };
    while i < args.len() {
        let s = args[i].as_str();
        match s {
            "-in" | "-i" => {
                a.input = Some(need(i, s)?);
                i += 2;
            }
            "-var" | "-v" => {
                let name = need(i, s)?;
                if args.get(i + 2).is_none() {
                    return Err(format!(
                        "Invalid command-line argument: {s} {name} needs at least one value"
                    ));
                }
                let mut j = i + 3;
                while j < args.len() && !args[j].starts_with('-') {
                    j += 1;
                }
                a.vars.push((name, args[i + 2..j].to_vec()));
                i = j;
            }
            "-log" | "-l" => {
                a.log = Some(need(i, s)?);
                i += 2;
            }
            "-screen" | "-sc" => {
                a.screen = Some(need(i, s)?);
                i += 2;
            }
            "-echo" | "-e" => {
                let v = need(i, s)?;
                if !["none", "screen", "log", "both"].contains(&v.as_str()) {
                    return Err(format!(
                        "Invalid command-line argument: -echo {v} (expected none, screen, log or both)"
                    ));
                }
                a.echo = Some(v);
                i += 2;
            }
            "-sf" | "-suffix" => {
                a.suffix = Some(need(i, s)?);
                i += 2;
            }
            "-pk" | "-package" => {
                // `-pk style args...`: the args run up to the next option
                let style = need(i, s)?;
                if style == "gpu" {
                    return Err("-pk gpu: this dmp build has no GPU engine; -sf opt is dmp's fast CPU engine".into());
                }
                i += 2;
                while i < args.len() && !args[i].starts_with('-') {
                    i += 1;
                }
            }
            "-nocite" | "-nc" => {
                a.nocite = true;
                i += 1;
            }
            "-skiprun" | "-sr" => {
                a.skiprun = true;
                i += 1;
            }
            "-help" | "-h" | "--help" => {
                a.help = true;
                i += 1;
            }
            "--allow-shell" => {
                a.allow_shell = true;
                i += 1;
            }
            "--allow-write-anywhere" => {
                a.allow_write_anywhere = true;
                i += 1;
            }
            "-restart2data" | "-r2data" => {
                let input = need(i, s)?;
                let output = need(i + 1, s)?;
                a.restart2data = Some((input, output));
                i += 3;
            }
            _ if positional && !s.starts_with('-') && a.input.is_none() => {
                a.input = Some(s.to_string());
                i += 1;
            }
            _ => {
                let known = [
                    "-in",
                    "-var",
                    "-log",
                    "-screen",
                    "-echo",
                    "-nocite",
                    "-skiprun",
                    "-sf",
                    "-pk",
                    "-help",
                    "--allow-shell",
                    "--allow-write-anywhere",
                ];
                let mut m = format!("Invalid command-line argument: {s}");
                if let Some(k) = crate::api::suggest(s, known) {
                    m.push_str(&format!("; did you mean '{k}'?"));
                } else if matches!(
                    s,
                    "-partition"
                        | "-p"
                        | "-kokkos"
                        | "-k"
                        | "-restart2dump"
                        | "-r2dump"
                        | "-mpicolor"
                        | "-cite"
                        | "-plog"
                        | "-pscreen"
                        | "-reorder"
                        | "-nonbuf"
                        | "-nb"
                ) {
                    m.push_str(" (an lmp option dmp does not support)");
                }
                return Err(m);
            }
        }
    }
    Ok(a)
}

/// Run a deck as `lmp` would; returns the exit status.
pub fn run_lmp(a: &LmpArgs) -> i32 {
    if a.help {
        say(&format!("{LMP_USAGE}\n"));
        return 0;
    }
    if let Some((input, output)) = &a.restart2data {
        return restart2data(input, output);
    }
    if a.allow_write_anywhere {
        crate::output::set_allow_write_anywhere(true);
    }
    let mut out = Output::default();
    match a.screen.as_deref() {
        Some("none") => out.screen = None,
        Some(f) => match crate::output::create_file(f, false) {
            Ok(file) => {
                out.screen = Some(Box::new(std::io::BufWriter::new(file)));
                out.screen_name = f.to_string();
            }
            Err(e) => {
                eprintln!("ERROR: Cannot open screen file {f}: {e}");
                return 1;
            }
        },
        None => {}
    }
    let log = a.log.clone().unwrap_or_else(|| "log.lammps".into());
    if let Err(e) = out.open_log(&log, false) {
        eprintln!("ERROR: Cannot open logfile {log}: {e}");
        return 1;
    }
    let has_screen = out.screen.is_some();
    let mut it = Interpreter::new(crate::engine::new_engine(), out);
    if let Some(sf) = &a.suffix {
        if let Err(e) = it
            .engine()
            .command_line_switch("suffix", std::slice::from_ref(sf))
        {
            eprintln!("ERROR: -sf {sf}: {e}");
            return 1;
        }
    }
    for (n, v) in &a.vars {
        it.set_command_line_var(n, v.clone());
    }
    if let Some(e) = &a.echo {
        let _ = it.set_echo(e);
    }
    it.set_skiprun(a.skiprun);
    it.set_allow_shell(a.allow_shell);
    let r = match &a.input {
        Some(f) => it.run_file(f),
        None => it.run_reader("-", std::io::BufReader::new(std::io::stdin())),
    };
    let r = r.and_then(|()| {
        it.finish();
        it.out.check().map_err(crate::input::DeckError::bare)
    });
    match r {
        Ok(()) => it.quit_status().unwrap_or(0),
        Err(e) => {
            let msg = format!("{e}\n");
            it.out.both(&msg);
            it.out.flush();
            if !has_screen || it.out.screen_failed {
                eprint!("{msg}");
            }
            1
        }
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "dmp",
    version,
    about = "Runs LAMMPS input decks (SPH + lattice-spring solids) natively, and checks itself against LAMMPS",
    after_help = "Without a subcommand dmp takes lmp's options: dmp -in deck.in -var n 10 -log none"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// Run a deck: dmp run deck.in [-var name v…]… [-log f] [--allow-shell] [--engine lammps …]
    Run {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Check a deck for commands and styles dmp does not support (runs nothing)
    Check {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// List the supported commands and styles, grouped by kind
    Styles,
    /// Compare two runs' logs and dumps
    Compare {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Upgrade a pre-2020 USER-SPH deck
    Upgrade {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Post-process a study run: dmp analyze release|shear|fit|midplane ... (dmp analyze --help)
    #[command(disable_help_flag = true)]
    Analyze {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Convert a binary restart file (dmp's or lmp's) to a data file: dmp restart2data in out
    Restart2data { input: String, output: String },
    /// The main job: the coarse mini-USP II dissolution end to end (dmp study miniusp2)
    #[command(disable_help_flag = true)]
    Study {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
}

const SUBCOMMANDS: &[&str] = &[
    "run",
    "check",
    "styles",
    "compare",
    "upgrade",
    "analyze",
    "study",
    "restart2data",
    "help",
    "--help",
    "--version",
    "-V",
];

/// `dmp` entry point (args without the program name); returns the exit status.
pub fn main_with(args: Vec<String>) -> i32 {
    let first = args.first().map(String::as_str).unwrap_or("");
    if !SUBCOMMANDS.contains(&first) {
        return match parse_lmp_args(&args, false) {
            Ok(a) => run_lmp(&a),
            Err(e) => {
                eprintln!("ERROR: {e}\n{LMP_USAGE}");
                1
            }
        };
    }
    let mut argv = vec!["dmp".to_string()];
    argv.extend(args);
    let cli = match Cli::try_parse_from(&argv) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match cli.cmd {
        Cmd::Run { args } => {
            if let Some(p) = args.iter().position(|a| a == "--engine") {
                match args.get(p + 1).map(String::as_str) {
                    Some("lammps") => return crate::compare::run_lammps_main(&args),
                    Some("native") | Some("dmp") => {
                        let mut rest = args.clone();
                        rest.drain(p..p + 2);
                        return run_subcommand(&rest);
                    }
                    other => {
                        eprintln!(
                            "ERROR: unknown engine '{}': expected native or lammps",
                            other.unwrap_or("")
                        );
                        return 2;
                    }
                }
            }
            run_subcommand(&args)
        }
        Cmd::Check { args } => check(&args),
        Cmd::Styles => {
            say(&styles_text());
            0
        }
        Cmd::Compare { args } => crate::compare::compare_main(&args),
        Cmd::Upgrade { args } => crate::compare::upgrade_main(&args),
        Cmd::Analyze { args } => crate::analyze::main(&args),
        Cmd::Study { args } => crate::analyze::study::main(&args),
        Cmd::Restart2data { input, output } => restart2data(&input, &output),
    }
}

/// lmp -restart2data: read the restart file, write it as a data file.
fn restart2data(input: &str, output: &str) -> i32 {
    match crate::engine::setup::restart::restart2data(input, output) {
        Ok(text) => {
            say(&text);
            say(&format!("Wrote data file {output}\n"));
            0
        }
        Err(e) => {
            eprintln!("ERROR: {e}");
            1
        }
    }
}

fn run_subcommand(args: &[String]) -> i32 {
    match parse_lmp_args(args, true) {
        Ok(a) if a.input.is_none() && !a.help => {
            eprintln!("ERROR: dmp run needs a deck: dmp run deck.in [-var name value …]");
            2
        }
        Ok(a) => run_lmp(&a),
        Err(e) => {
            eprintln!("ERROR: {e}");
            2
        }
    }
}

fn check(args: &[String]) -> i32 {
    if args.is_empty() {
        eprintln!("ERROR: dmp check needs a deck: dmp check deck.in");
        return 2;
    }
    let mut it = Interpreter::new(crate::engine::new_engine(), Output::silent());
    let mut bad = 0;
    for f in args {
        let errs = it.check_file(f);
        for e in &errs {
            say(&format!("{e}\n\n"));
        }
        if errs.is_empty() {
            say(&format!("{f}: OK\n"));
        } else {
            say(&format!("{f}: {} problem(s)\n", errs.len()));
        }
        bad += errs.len();
    }
    i32::from(bad > 0)
}

/// `dmp styles`: the input commands and every engine style with its one-line doc.
pub fn styles_text() -> String {
    let engine = crate::engine::new_engine();
    let mut s = String::from("input commands (handled by the input language):\n");
    for (n, d) in crate::input::commands::INPUT_COMMANDS {
        s.push_str(&format!("  {n:<24} {d}\n"));
    }
    s.push_str(&format!(
        "  {:<24} {}\n",
        "run … every", "split into runs of M steps, each followed by the commands"
    ));
    let styles = engine.styles();
    let mut kinds: Vec<&str> = Vec::new();
    for st in &styles {
        if !kinds.contains(&st.kind) {
            kinds.push(st.kind);
        }
    }
    for k in kinds {
        s.push_str(&format!("\n{k}:\n"));
        let mut of: Vec<_> = styles.iter().filter(|x| x.kind == k).collect();
        of.sort_by_key(|x| x.name);
        for st in of {
            s.push_str(&format!("  {:<24} {}\n", st.name, st.doc));
        }
    }
    if styles.is_empty() {
        let mut names = engine.command_names();
        names.sort();
        if !names.is_empty() {
            s.push_str("\nengine commands:\n");
            for n in names {
                s.push_str(&format!("  {n}\n"));
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    fn v(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }
    #[test]
    fn lmp_argv() {
        let a = parse_lmp_args(
            &v("-in x.in -var a 1 2 -v b 3 -log none -sc none -echo both -nc -sr"),
            false,
        )
        .unwrap();
        assert_eq!(a.input.as_deref(), Some("x.in"));
        assert_eq!(a.vars, vec![("a".into(), v("1 2")), ("b".into(), v("3"))]);
        assert_eq!(a.log.as_deref(), Some("none"));
        assert_eq!(a.screen.as_deref(), Some("none"));
        assert_eq!(a.echo.as_deref(), Some("both"));
        assert!(a.nocite && a.skiprun);
        // a first value starting with '-' is taken, as lmp does
        let a = parse_lmp_args(&v("-var n -1 -in x"), false).unwrap();
        assert_eq!(a.vars, vec![("n".into(), v("-1"))]);
        assert!(parse_lmp_args(&v("-bogus"), false).is_err());
        assert!(parse_lmp_args(&v("-in"), false).is_err());
        assert!(parse_lmp_args(&v("-echo loud"), false).is_err());
        let e = parse_lmp_args(&v("-inn x"), false).unwrap_err();
        assert!(e.contains("did you mean"), "{e}");
        let a = parse_lmp_args(&v("deck.in -var x 1 --allow-shell"), true).unwrap();
        assert_eq!(a.input.as_deref(), Some("deck.in"));
        assert!(a.allow_shell);
    }
}
