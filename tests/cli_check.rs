//! `dmp check` findings, golden: tests/decks/check/findings.in (one marked problem a line:
//! argument counts, unknown and misnamed hybrid sub-styles, a LAMMPS-only fix, undefined and
//! late variables) against findings.expected (`DMP_BLESS=1` rewrites it); the old USER-SPH
//! names that `dmp run` accepts are no finding; the decks the suites run on lmp give none;
//! `dmp run` and `dmp check` report a style dmp lacks in the same words
//! (tests/decks/check/unsupported/*.in against unsupported.expected).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(dir: &Path, args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(dir)
        .arg("check")
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr),
    )
}

#[test]
fn findings_golden() {
    let dir = root().join("tests/decks/check");
    let (rc, out) = check(&dir, &["findings.in"]);
    assert_eq!(rc, 1);
    let golden = dir.join("findings.expected");
    if std::env::var_os("DMP_BLESS").is_some() {
        std::fs::write(&golden, &out).unwrap();
    }
    let want = std::fs::read_to_string(&golden).expect("findings.expected (DMP_BLESS=1 writes it)");
    assert_eq!(out, want);
    // every line marked with a comment in the deck has its finding, and no other line has one
    let deck = std::fs::read_to_string(dir.join("findings.in")).unwrap();
    for (k, l) in deck.lines().enumerate().skip(2) {
        let marked = l.contains("  # ") || l.trim() == "run";
        let found = out.contains(&format!("--> findings.in:{}\n", k + 1));
        assert_eq!(marked, found, "line {}: {l}", k + 1);
    }
    for want in [
        "Illegal pair_coeff sph/taitwater/morris command: missing argument(s)",
        "Unrecognized pair style 'sph/heatconduktion'; did you mean 'sph/heatconduction'?",
        "pair_coeff names 'lj/cut', which is no sub-style",
        "fix style 'nvt' exists in LAMMPS but is not supported by dmp; `dmp run --engine lammps` runs the deck on LAMMPS",
        "variable 'rhosum' is not defined",
        "variable 'late' is used before it is defined",
        "variable 'dxx' is not defined; did you mean 'dx'?",
    ] {
        assert!(out.contains(want), "no {want:?} in:\n{out}");
    }
    assert!(!out.contains("did you mean 'nve'"), "{out}");
    // -var defines a name
    let (_, out) = check(&dir, &["findings.in", "-var", "dxx", "1"]);
    assert!(!out.contains("'dxx'"), "{out}");
}

#[test]
fn legacy_names_are_accepted_with_a_warning() {
    let dir = root().join("tests/decks/check");
    let (rc, out) = check(&dir, &["legacy.in"]);
    assert_eq!((rc, out.trim()), (0, "legacy.in: OK"));
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["-in", "legacy.in", "-log", "none", "-var", "n", "2"])
        .output()
        .unwrap();
    let screen = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{screen}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for (old, new) in [
        ("atom_style meso", "sph"),
        ("compute meso_rho/atom", "sph/rho/atom"),
        ("compute meso_e/atom", "sph/e/atom"),
        ("compute meso/t/atom", "sph/t/atom"),
        ("fix meso/stationary", "sph/stationary"),
        ("fix meso", "sph"),
    ] {
        let w = format!("WARNING: '{old}' is the pre-2020 USER-SPH name of '{new}'");
        assert!(screen.contains(&w), "no {w:?} in:\n{screen}");
    }
}

/// Valid decks (each runs on lmp in the suites) give no finding, given the -var names their
/// tests pass.
#[test]
fn no_findings_on_valid_decks() {
    let mut n = 0;
    for dir in [
        "tests/decks/equiv",
        "tests/decks/study",
        "tests/decks/restart",
        "tests/decks/runs",
        "decks/examples",
        "decks/miniusp2",
        "decks/colon",
        "decks/validation",
    ] {
        let d = root().join(dir);
        let mut decks: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "in"))
            .collect();
        decks.sort();
        for p in decks {
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            let (rc, out) = check(&d, &[&name, "-var", "out", ".", "-var", "dir", "."]);
            assert_eq!(rc, 0, "{dir}/{name}:\n{out}");
            n += 1;
        }
    }
    assert!(n >= 20, "only {n} decks");
}

/// What a static pass might take for a problem but lmp runs: a formula naming a variable
/// defined later, v_ words in print text, a variable an if defines, an include of a file the
/// deck writes, names from an include whose file name is a substitution (lazy.in).
#[test]
fn lazy_references_and_written_includes_are_no_findings() {
    let dir = root().join("tests/decks/check");
    let _ = std::fs::remove_file(dir.join("lazy_written.inc"));
    let (rc, out) = check(&dir, &["lazy.in"]);
    assert_eq!(rc, 0, "{out}");
    assert!(out.contains("lazy.in: OK"), "{out}");
}

/// The argument-count table names styles the engine registers.
#[test]
fn argc_table_names_registered_styles() {
    let engine = dmp::engine::new_engine();
    let styles = engine.styles();
    for key in dmp::input::check::argc_keys() {
        let Some((cmd, style)) = key.split_once(' ') else {
            continue;
        };
        let kind = match cmd {
            "pair_coeff" => "pair_style",
            "bond_coeff" => "bond_style",
            k => k,
        };
        assert!(
            styles.iter().any(|s| s.kind == kind && s.name == style),
            "{key}: no {kind} {style} registered"
        );
    }
}

/// A style dmp does not have gets the same message from `dmp run` as from `dmp check` (one
/// function makes both): a LAMMPS style is said to be one, with no "did you mean" (`fix nvt`
/// is no typo of `nve`); a typo gets the nearest name. Golden: unsupported.expected holds the
/// run's report of every deck in tests/decks/check/unsupported (`DMP_BLESS=1` rewrites it).
#[test]
fn run_and_check_report_unsupported_styles_alike() {
    let dir = root().join("tests/decks/check/unsupported");
    let mut decks: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".in"))
        .collect();
    decks.sort();
    assert!(decks.len() >= 8, "{decks:?}");
    let mut all = String::new();
    for d in &decks {
        let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
            .current_dir(&dir)
            .args(["-in", d, "-log", "none", "-screen", "none"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{d}");
        let run =
            String::from_utf8_lossy(&o.stderr).into_owned() + &String::from_utf8_lossy(&o.stdout);
        let (rc, chk) = check(&dir, &[d]);
        assert_eq!(rc, 1, "{d}: {chk}");
        // the error, its place and the caret line: word for word the same
        let block = |t: &str| -> String {
            let s = &t[t
                .find("ERROR: ")
                .unwrap_or_else(|| panic!("{d}: no ERROR in {t}"))..];
            s.lines().take(4).collect::<Vec<_>>().join("\n")
        };
        assert_eq!(block(&run), block(&chk), "{d}: dmp run vs dmp check");
        if d.as_str() == "fix_nvt.in" {
            assert!(!block(&run).contains("did you mean"), "{}", block(&run));
        }
        all.push_str(&format!("== {d}\n{}\n", block(&run)));
    }
    let golden = dir.with_extension("expected");
    if std::env::var_os("DMP_BLESS").is_some() {
        std::fs::write(&golden, &all).unwrap();
    }
    let want = std::fs::read_to_string(&golden).expect("unsupported.expected (DMP_BLESS=1)");
    assert_eq!(all, want);
}
