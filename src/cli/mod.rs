//! The command line: `lmp`-compatible single-dash options walked by hand (`-in`, `-var`,
//! `-log`, `-screen`, `-echo`, `-nocite`, `-skiprun`, `-help`), and dmp's own subcommands
//! (`run`, `check`, `styles`, `compare`, `upgrade`, `analyze`, `study`); their help is
//! clap's, from the declarations in `help.rs`.

pub mod help;

use crate::input::Interpreter;
use crate::output::Output;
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

/// lmp's options that dmp also accepts with two dashes (`--var`, `--log`, ...), as
/// `dmp run --help` lists them.
pub const LMP_LONG: &[&str] = &[
    "var",
    "log",
    "screen",
    "echo",
    "suffix",
    "skiprun",
    "nocite",
    "allow-shell",
];

/// The text of `dmp -h`, `dmp -help`, `dmp --help` and `dmp help` (one text for all).
pub fn top_help() -> String {
    help::render(&[]).unwrap_or_default()
}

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
        // `--var` = `-var` (lmp's options with two dashes, as dmp's subcommands spell them)
        let s = match s.strip_prefix("--") {
            Some(l) if LMP_LONG.contains(&l) && l != "allow-shell" => &s[1..],
            _ => s,
        };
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
        say(&top_help());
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
    {
        use std::io::IsTerminal;
        let screen_on_tty = a.screen.is_none() && std::io::stdout().is_terminal();
        crate::engine::output::progress::enable(screen_on_tty);
    }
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

fn is_help(a: &str) -> bool {
    matches!(a, "-h" | "--help" | "-help")
}

/// `dmp help TOPIC…` / `dmp SUB --help`: the clap help of a subcommand path, or the styles of
/// one kind (`dmp help pair`).
fn help_main(topic: &[String]) -> i32 {
    let path: Vec<&str> = topic.iter().map(String::as_str).collect();
    if path.is_empty() {
        say(&top_help());
        return 0;
    }
    if let Some(h) = help::render(&path) {
        say(&h);
        return 0;
    }
    if path.len() == 1 {
        if let Some(t) = styles_topic(path[0]) {
            say(&t);
            return 0;
        }
    }
    let mut names = help::subcommands();
    names.extend(TOPICS.iter().map(|t| t.0.to_string()));
    let mut m = format!("ERROR: no help on '{}'", path.join(" "));
    if let Some(s) = crate::api::suggest(path[0], names.iter().map(String::as_str)) {
        m.push_str(&format!("; did you mean 'dmp help {s}'?"));
    }
    eprintln!(
        "{m}\nTopics: the subcommands ({}) and the style kinds ({})",
        help::subcommands().join(", "),
        TOPICS.iter().map(|t| t.0).collect::<Vec<_>>().join(", ")
    );
    2
}

/// `dmp help KIND`: the words a topic accepts, and the `dmp styles` section(s) it prints.
const TOPICS: &[(&str, &[&str])] = &[
    ("pair", &["pair_style"]),
    ("bond", &["bond_style"]),
    ("fix", &["fix"]),
    ("compute", &["compute"]),
    ("atom", &["atom_style"]),
    ("region", &["region"]),
    ("dump", &["dump"]),
    ("command", &["command"]),
    ("input", &["input commands (handled by the input language)"]),
];

/// The sections of `dmp styles` a topic names (None: not a topic).
fn styles_topic(topic: &str) -> Option<String> {
    let t = topic.strip_suffix("_style").unwrap_or(topic);
    // `pair`, `pairs`, `fixes`, `pair_style`
    let (_, heads) = [Some(t), t.strip_suffix('s'), t.strip_suffix("es")]
        .into_iter()
        .flatten()
        .find_map(|w| TOPICS.iter().find(|x| x.0 == w))?;
    let text = styles_text();
    let mut out = String::new();
    for sec in text.split("\n\n") {
        let head = sec.lines().next().unwrap_or("").trim_end_matches(':');
        if heads.contains(&head) {
            out.push_str(sec.trim_end());
            out.push_str("\n\n");
        }
    }
    (!out.is_empty()).then_some(out)
}

/// `dmp WORD` where WORD is no subcommand: a suggestion, exit 2.
fn unknown_subcommand(word: &str) -> i32 {
    let names = help::subcommands();
    let mut m = format!("ERROR: unknown subcommand '{word}'");
    if let Some(s) = crate::api::suggest(word, names.iter().map(String::as_str)) {
        m.push_str(&format!("; did you mean 'dmp {s}'?"));
    } else if std::path::Path::new(word).is_file() {
        m.push_str(&format!(
            "; to run the deck: dmp run {word}  (or, as lmp: dmp -in {word})"
        ));
    }
    eprintln!(
        "{m}\nSubcommands: {}. Without one dmp takes lmp's options (dmp -in deck.in). dmp --help for more.",
        names.join(", ")
    );
    2
}

/// `dmp` entry point (args without the program name); returns the exit status.
pub fn main_with(args: Vec<String>) -> i32 {
    let first = args.first().map(String::as_str).unwrap_or("");
    let rest = args.get(1..).unwrap_or(&[]);
    match first {
        "--version" | "-V" => {
            say(&format!("dmp {}\n", env!("CARGO_PKG_VERSION")));
            return 0;
        }
        "help" => {
            // `dmp help --help` is help on help; `dmp help run -h` the help of run
            let topic: Vec<String> = rest.iter().filter(|a| !is_help(a)).cloned().collect();
            if topic.is_empty() && !rest.is_empty() {
                return help_main(&["help".to_string()]);
            }
            return help_main(&topic);
        }
        _ if is_help(first) => return help_main(&[]),
        _ => {}
    }
    if first.starts_with('-') || first.is_empty() {
        return match parse_lmp_args(&args, false) {
            Ok(a) => run_lmp(&a),
            Err(e) => {
                eprintln!("ERROR: {e}\n(dmp --help lists the options)");
                1
            }
        };
    }
    if !help::subcommands().iter().any(|s| s == first) {
        return unknown_subcommand(first);
    }
    if rest.iter().any(|a| is_help(a)) {
        if first == "study" && rest.first().map(String::as_str) == Some("batch") {
            say(&format!("{}\n", crate::analyze::batch::USAGE));
            return 0;
        }
        // `dmp analyze release --help`: the analysis's own help
        let mut path = vec![first.to_string()];
        if first == "analyze" {
            if let Some(an) = rest.first().filter(|a| help::analyses().contains(a)) {
                path.push(an.clone());
            }
        }
        return help_main(&path);
    }
    match first {
        "run" => {
            if let Some(p) = rest.iter().position(|a| a == "--engine") {
                match rest.get(p + 1).map(String::as_str) {
                    Some("lammps") => return crate::compare::run_lammps_main(rest),
                    Some("native") | Some("dmp") => {
                        let mut r = rest.to_vec();
                        r.drain(p..p + 2);
                        return run_subcommand(&r);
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
            run_subcommand(rest)
        }
        "check" => check(rest),
        "styles" => {
            if let Some(a) = rest.first() {
                eprintln!("ERROR: dmp styles takes no arguments (got '{a}'); dmp help pair|bond|fix|compute|command|input lists one kind");
                return 2;
            }
            say(&styles_text());
            0
        }
        "compare" => crate::compare::compare_main(rest),
        "upgrade" => crate::compare::upgrade_main(rest),
        "analyze" => crate::analyze::main(rest),
        "study" if rest.first().map(String::as_str) == Some("batch") => {
            crate::analyze::batch::cli_main(&rest[1..])
        }
        "study" => crate::analyze::study::main(rest),
        "restart2data" => match rest {
            [i, o] => restart2data(i, o),
            _ => {
                eprintln!("ERROR: usage: dmp restart2data IN.restart OUT.data");
                2
            }
        },
        _ => unknown_subcommand(first),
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
    // decks, and -var/--var NAME VALUE… (names the command line defines)
    let mut decks = Vec::new();
    let mut vars = Vec::new();
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "-var" | "-v" | "--var" => {
                let Some(n) = args.get(k + 1) else {
                    eprintln!("ERROR: {} needs a name and a value", args[k]);
                    return 2;
                };
                vars.push(n.clone());
                k += 2;
                while k < args.len() && !args[k].starts_with('-') {
                    k += 1;
                }
            }
            a if a.starts_with('-') && a.len() > 1 => {
                eprintln!("ERROR: dmp check: unknown option '{a}' (dmp check --help)");
                return 2;
            }
            a => {
                decks.push(a.to_string());
                k += 1;
            }
        }
    }
    if decks.is_empty() {
        eprintln!("ERROR: dmp check needs a deck: dmp check deck.in [-var NAME VALUE]");
        return 2;
    }
    let mut it = Interpreter::new(crate::engine::new_engine(), Output::silent());
    let mut bad = 0;
    for f in &decks {
        let errs = it.check_file_with(f, &vars);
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
    use crate::api::words as v;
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
