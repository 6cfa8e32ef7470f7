//! What a new user meets on the command line: the help of every subcommand (every option
//! declared, with defaults, units and an example), one text for `dmp -h`/`--help`/`help`,
//! "did you mean" for misspelled subcommands and options, the missing-deck message, the
//! two-dash spellings of lmp's options, and the progress lines of a long run when stderr is
//! not a terminal.

use std::path::PathBuf;
use std::process::{Command, Output};

fn dmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("OMP_NUM_THREADS", "1")
        .env_remove("DMP_PROGRESS")
        .output()
        .expect("dmp runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp(label: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-cli-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SUBS: &[&[&str]] = &[
    &["run"],
    &["check"],
    &["styles"],
    &["compare"],
    &["upgrade"],
    &["study"],
    &["restart2data"],
    &["analyze"],
    &["analyze", "release"],
    &["analyze", "shear"],
    &["analyze", "fit"],
    &["analyze", "midplane"],
];

#[test]
fn every_subcommand_has_full_help() {
    for path in SUBS {
        let mut args: Vec<&str> = path.to_vec();
        args.push("--help");
        let o = dmp(&args);
        let h = stdout(&o);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(
            h.contains(&format!("Usage: dmp {}", path.join(" "))),
            "{args:?}:\n{h}"
        );
        // every declared option is in the text, and the text is the same by -h and dmp help
        for opt in dmp::cli::help::long_options(path) {
            assert!(
                h.contains(&format!("--{opt}")),
                "{args:?} lacks --{opt}:\n{h}"
            );
        }
        if *path != ["analyze"] {
            assert!(h.contains("Example"), "{args:?} has no example:\n{h}");
        }
        let mut short: Vec<&str> = path.to_vec();
        short.push("-h");
        assert_eq!(stdout(&dmp(&short)), h, "{short:?}");
        let mut via_help = vec!["help"];
        via_help.extend(path.iter());
        assert_eq!(stdout(&dmp(&via_help)), h, "{via_help:?}");
        // no line runs past 100 columns (the text is wrapped at 96)
        for l in h.lines() {
            assert!(l.chars().count() <= 100, "{args:?}: long line {l:?}");
        }
    }
}

#[test]
fn help_names_defaults_units_and_options() {
    let run = stdout(&dmp(&["run", "--help"]));
    for want in [
        "--var <NAME> <VALUE>...",
        "[default: log.lammps]",
        "--engine <native|lammps>",
        "--np <N>",
        "--lmp <PATH>",
        "'srun -n {n}'",
        "scripts/install-lammps",
        "-var/-v",
    ] {
        assert!(run.contains(want), "dmp run --help lacks {want:?}:\n{run}");
    }
    let cmp = stdout(&dmp(&["compare", "--help"]));
    for want in [
        "--rtol <R>",
        "[default: 1e-10]",
        "--atol <A>",
        "--stats",
        "--json <FILE>",
    ] {
        assert!(cmp.contains(want), "dmp compare --help lacks {want:?}");
    }
    let study = stdout(&dmp(&["study", "--help"]));
    for want in [
        "in m^2/s [default: 1e-4]",
        "in rev/min [default: 50]",
        "--quick",
        "summary.txt",
    ] {
        assert!(study.contains(want), "dmp study --help lacks {want:?}");
    }
    // `dmp analyze release --help` was `unknown option --help`, exit 2
    let o = dmp(&["analyze", "release", "--help"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("in kg [default: 566e-6]"));
}

#[test]
fn top_help_is_one_text() {
    let h = stdout(&dmp(&["--help"]));
    assert!(h.contains("Usage: dmp <COMMAND>"), "{h}");
    for sub in [
        "run", "check", "compare", "upgrade", "analyze", "study", "styles",
    ] {
        assert!(h.contains(&format!("  {sub} ")), "dmp --help lacks {sub}");
    }
    assert!(h.contains("-in/-i FILE"), "the lmp options are listed: {h}");
    for a in [&["-h"][..], &["-help"], &["help"], &["-in", "x.in", "-h"]] {
        let o = dmp(a);
        assert!(o.status.success(), "{a:?}");
        assert_eq!(stdout(&o), h, "{a:?}");
    }
    // a wrapped subcommand description continues under its first line, not under the name
    let lines: Vec<&str> = h.lines().collect();
    let cmds = lines.iter().position(|l| *l == "Commands:").unwrap();
    for w in lines[cmds + 1..].windows(2) {
        if w[0].is_empty() || !w[0].starts_with("  ") {
            break;
        }
        let col = 2 + w[0][2..].find("  ").unwrap();
        let col = col + w[0][col..].find(|c| c != ' ').unwrap();
        let lead = w[1].len() - w[1].trim_start().len();
        assert!(
            w[1].is_empty() || lead == 2 || lead == col,
            "continuation at column {lead}, description at {col}:\n{}\n{}",
            w[0],
            w[1]
        );
    }
    // `dmp help --help`: help on help
    let o = dmp(&["help", "--help"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("Usage: dmp help [TOPIC]"),
        "{}",
        stdout(&o)
    );
    assert_eq!(
        stdout(&dmp(&["help", "run", "--help"])),
        stdout(&dmp(&["run", "--help"]))
    );
    let v = dmp(&["--version"]);
    assert_eq!(stdout(&v), format!("dmp {}\n", env!("CARGO_PKG_VERSION")));
}

#[test]
fn help_topics_list_styles() {
    let o = dmp(&["help", "pair"]);
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(t.starts_with("pair_style:\n"), "{t}");
    assert!(t.contains("sph/taitwater/morris"), "{t}");
    assert!(!t.contains("fix:"), "only the pair styles: {t}");
    assert!(stdout(&dmp(&["help", "fixes"])).contains("  sph/stationary "));
    assert!(stdout(&dmp(&["help", "input"])).contains("  variable "));
    let o = dmp(&["help", "comput"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("did you mean 'dmp help compute'?"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn misspelled_subcommands_and_options_get_suggestions() {
    for (typo, fix) in [
        ("studdy", "study"),
        ("comapre", "compare"),
        ("chek", "check"),
        ("upgrad", "upgrade"),
        ("rnu", "run"),
        ("stduy", "study"),
    ] {
        let o = dmp(&[typo]);
        assert_eq!(o.status.code(), Some(2), "{typo}");
        let e = stderr(&o);
        assert!(
            e.contains(&format!(
                "ERROR: unknown subcommand '{typo}'; did you mean 'dmp {fix}'?"
            )),
            "{typo}: {e}"
        );
        assert!(
            e.lines().count() <= 3,
            "a short message, not the usage: {e}"
        );
    }
    // a bare deck name: the way to run it
    let d = temp("bare");
    std::fs::write(d.join("my.in"), "print hi\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&d)
        .arg("my.in")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("dmp run my.in  (or, as lmp: dmp -in my.in)"),
        "{}",
        stderr(&o)
    );
    let o = dmp(&["analyze", "relese", "x"]);
    assert!(
        stderr(&o).contains("did you mean 'release'?"),
        "{}",
        stderr(&o)
    );
    let o = dmp(&["compare", "--rtl", "1", "x.in"]);
    assert!(
        stderr(&o).contains("did you mean '--rtol'?"),
        "{}",
        stderr(&o)
    );
    let o = dmp(&["study", "--scal", "2"]);
    assert!(
        stderr(&o).contains("did you mean --scale?"),
        "{}",
        stderr(&o)
    );
    let o = dmp(&["-inn", "x.in"]);
    assert!(stderr(&o).contains("did you mean '-in'?"), "{}", stderr(&o));
}

#[test]
fn a_missing_deck_names_the_file_without_a_line() {
    let d = temp("missing");
    for args in [
        &["-in", "nonexist.in", "-log", "none"][..],
        &["run", "nonexist.in", "-log", "none"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
            .current_dir(&d)
            .args(args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        // on the screen (stdout), as lmp prints its errors, or stderr without a screen
        let e = stdout(&o) + &stderr(&o);
        assert!(e.contains("Cannot open input script nonexist.in"), "{e}");
        assert!(e.contains("--> nonexist.in\n"), "{e}");
        assert!(!e.contains("nonexist.in:0"), "{e}");
    }
}

const LJ: &str = "units lj\nlattice fcc 0.8442\nregion b block 0 6 0 6 0 6\ncreate_box 1 b\n\
create_atoms 1 box\nmass 1 1.0\nvelocity all create 1.0 87287\npair_style soft 1.12\n\
pair_coeff * * 1.0\nfix 1 all nve\nthermo ${nth}\nrun ${n}\n";

#[test]
fn lmp_options_take_two_dashes_too() {
    let d = temp("dashes");
    std::fs::write(d.join("in.lj"), LJ).unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
            .current_dir(&d)
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        // the thermo lines (the banner and timings aside)
        stdout(&o)
            .lines()
            .filter(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                w.len() >= 5 && w.iter().all(|x| x.parse::<f64>().is_ok())
            })
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let a = run(&[
        "-in", "in.lj", "-var", "n", "20", "-var", "nth", "10", "-log", "none",
    ]);
    let b = run(&[
        "run", "in.lj", "--var", "n", "20", "--var", "nth", "10", "--log", "none",
    ]);
    assert_eq!(a.len(), 3, "{a:?}");
    assert_eq!(a, b);
    assert!(!d.join("log.lammps").exists(), "--log none wrote no log");
}

/// A long run with stderr not a terminal prints progress lines (step, %, atom-steps/s, ETA)
/// to stderr; the screen output and the log stay free of them.
#[test]
fn progress_lines_when_not_on_a_terminal() {
    let d = temp("progress");
    std::fs::write(d.join("in.lj"), LJ).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&d)
        .args(["-in", "in.lj", "-var", "n", "3000", "-var", "nth", "1000"])
        .env("DMP_PROGRESS", "0.02")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    let lines: Vec<&str> = e
        .lines()
        .filter(|l| l.starts_with("dmp progress: "))
        .collect();
    assert!(!lines.is_empty(), "no progress lines: {e}");
    let mut last = 0u64;
    for l in &lines {
        // dmp progress: step S (S/3000 steps, P %), R atom-steps/s, elapsed H:MM:SS, ETA H:MM:SS
        let w: Vec<&str> = l.split_whitespace().collect();
        let step: u64 = w[3].parse().unwrap();
        assert!(step > last && step <= 3000, "{l}");
        last = step;
        assert_eq!(w[4], format!("({step}/3000"), "{l}");
        let pct: f64 = w[6].parse().unwrap();
        assert!((pct - 100.0 * step as f64 / 3000.0).abs() < 0.051, "{l}");
        let rate: f64 = w[8].parse().unwrap();
        assert!(rate > 0.0 && w[9] == "atom-steps/s,", "{l}");
        assert!(l.contains(", elapsed 0:") && l.contains(", ETA 0:"), "{l}");
    }
    assert!(!stdout(&o).contains("dmp progress"));
    let log = std::fs::read_to_string(d.join("log.lammps")).unwrap();
    assert!(!log.contains("dmp progress"));
    // DMP_PROGRESS=off: none
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&d)
        .args([
            "-in", "in.lj", "-var", "n", "1000", "-var", "nth", "1000", "-log", "none",
        ])
        .env("DMP_PROGRESS", "off")
        .output()
        .unwrap();
    assert!(!stderr(&o).contains("dmp progress"), "{}", stderr(&o));
}

/// The run summary's build lines as LAMMPS's Finish writes them: the dangerous-build count
/// only under `check yes`, "Dangerous builds not checked" under `check no` (the lines of the
/// committed lmp log of the lost-atoms deck, in order).
#[test]
fn dangerous_builds_line_follows_the_check_setting() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = temp("danger");
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&d)
        .args(["-in"])
        .arg(root.join("tests/decks/equiv/lost_atoms.in"))
        .args(["-log", "log.lammps", "-screen", "none"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let lines = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.starts_with("Dangerous builds"))
            .map(str::to_string)
            .collect()
    };
    let ours = lines(&std::fs::read_to_string(d.join("log.lammps")).unwrap());
    let lmp = lines(
        &std::fs::read_to_string(root.join("reference/equiv/lost_atoms/log.lammps")).unwrap(),
    );
    assert!(!lmp.is_empty());
    assert_eq!(ours, lmp);
}
