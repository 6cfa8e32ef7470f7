//! compute stress/atom beyond the equivalence decks (tests/equivalence.rs compares its dumps,
//! reductions and fix ave/chunk profile with lmp at rtol 1e-12):
//! - the sum over atoms is the total virial: −Σ(c_s[1..d])/(d·V) equals thermo `press` on dmp's
//!   own runs of the decks whose forces are all central (every force tallied);
//! - under `-sf opt` a deck with stress/atom runs its pair styles exact, says so in the log,
//!   and writes the exact run's dump byte for byte;
//! - `dmp styles` lists it and `dmp check` accepts its decks.

use dmp::compare::logread::read_log;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run(label: &str, deck: &str, extra: &[&str]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dmp-stress-{}-{label}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::copy(root().join("tests/decks/equiv").join(deck), dir.join(deck)).expect("copy");
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["-in", deck, "-log", "log.lammps", "-screen", "none"])
        .args(extra)
        .output()
        .expect("start dmp");
    assert!(
        out.status.success(),
        "{label}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// Every thermo row's `Press` against the deck's `v_pcheck` = −Σ diag(c_s)/(d·V).
fn pressure_is_the_summed_stress(deck: &str, label: &str) {
    let dir = run(label, deck, &[]);
    let log = read_log(dir.join("log.lammps")).expect("log");
    let mut rows = 0;
    for r in &log.runs {
        let (p, c) = (r.column("Press").unwrap(), r.column("v_pcheck").unwrap());
        for (a, b) in p.iter().zip(&c) {
            let rel = (a - b).abs() / a.abs().max(1e-300);
            assert!(
                rel < 1e-12,
                "{deck}: press {a} vs summed stress {b} ({rel:e})"
            );
            rows += 1;
        }
    }
    assert!(rows >= 6, "{deck}: only {rows} thermo rows");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn summed_stress_is_the_pressure_3d_periodic_soft_bonds() {
    pressure_is_the_summed_stress("stress_periodic.in", "press3d");
}

#[test]
fn summed_stress_is_the_pressure_2d_tait_heatconduction() {
    pressure_is_the_summed_stress("stress_heat2d.in", "press2d");
}

#[test]
fn opt_runs_exact_pair_loops_with_stress_atom() {
    let deck = "stress_sph.in";
    let exact = run("exact", deck, &[]);
    let opt = run("opt", deck, &["-sf", "opt"]);
    let log = std::fs::read_to_string(opt.join("log.lammps")).expect("log");
    assert!(
        log.contains("dmp -sf opt: compute stress/atom s needs the per-atom virial, which only the exact pair loops tally: the pair styles run exact"),
        "{log}"
    );
    assert!(log.contains("  sph/taitwater/morris: exact\n"), "{log}");
    assert!(log.contains("  soft: exact\n"), "{log}");
    let dump = "dump.stress_sph";
    assert_eq!(
        std::fs::read(exact.join(dump)).unwrap(),
        std::fs::read(opt.join(dump)).unwrap(),
        "the opt run's dump differs from the exact run's"
    );
    for d in [exact, opt] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn styles_and_check_know_stress_atom() {
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .arg("styles")
        .output()
        .expect("dmp styles");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.lines()
            .any(|l| l.contains("stress/atom") && l.contains("per-atom stress")),
        "{text}"
    );
    for deck in ["stress_sph.in", "stress_heat2d.in", "stress_periodic.in"] {
        let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
            .arg("check")
            .arg(Path::new(&root()).join("tests/decks/equiv").join(deck))
            .output()
            .expect("dmp check");
        assert!(
            out.status.success(),
            "dmp check {deck}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
