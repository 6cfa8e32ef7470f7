//! The exact engine gives the same bits on any thread count: bench decks big enough to pass
//! the pair loop's and the virial fold's thread thresholds (over 20,000 list entries and over
//! 20,000 atoms, ghosts included) run a few steps on 1 and on 2 threads, and their logs
//! (timings aside; thermo printed with %.17g) and dumps (%.17g, sorted by id) must be
//! byte-identical.

use std::path::PathBuf;
use std::process::Command;

mod common;
use common::log_body;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bench deck `name` with full-precision thermo every step, a dump of positions,
/// velocities and forces every 5 steps and `extra` commands, all put just before its `run`.
fn deck_text(name: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(root().join("decks/bench").join(name)).expect("deck");
    let add = format!(
        "{extra}thermo 1\nthermo_modify format float %.17g\n\
         dump d all custom 5 dump.txt id type x y z vx vy vz fx fy fz\n\
         dump_modify d format float %.17g sort id\n"
    );
    let mut out = String::new();
    let mut done = false;
    for l in text.lines() {
        if !done && l.trim_start().starts_with("run ") {
            out.push_str(&add);
            done = true;
        }
        out.push_str(l);
        out.push('\n');
    }
    assert!(done, "{name}: no run command");
    out
}

/// Run `text` in a fresh folder on `threads` threads with `vars` (name, value) set.
fn run(name: &str, text: &str, threads: usize, vars: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "dmp-threads-{}-{name}-{threads}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join(name), text).expect("write deck");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_dmp"));
    cmd.current_dir(&dir)
        .args(["-in", name, "-log", "log.lammps", "-screen", "none"]);
    for (k, v) in vars {
        cmd.args(["-var", k, v]);
    }
    let out = cmd
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("start dmp");
    assert!(
        out.status.success(),
        "{name} on {threads} threads failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// The value of `Total # of neighbors = N` in the log.
fn neighbors(log: &str) -> usize {
    log.lines()
        .find_map(|l| l.strip_prefix("Total # of neighbors = "))
        .and_then(|v| v.trim().parse().ok())
        .expect("neighbor count in the log")
}

fn check(name: &str, extra: &str, vars: &[(&str, &str)]) {
    let text = deck_text(name, extra);
    let one = run(name, &text, 1, vars);
    let two = run(name, &text, 2, vars);
    let (a, b) = (log_body(&one), log_body(&two));
    assert!(
        neighbors(&a) > 20_000,
        "{name}: too small to pass the pair loop's threshold"
    );
    assert!(a.contains("Step"), "{name}: no thermo in the log");
    if a != b {
        let diff: Vec<String> = a
            .lines()
            .zip(b.lines())
            .filter(|(x, y)| x != y)
            .take(4)
            .map(|(x, y)| format!("1: {x}\n2: {y}"))
            .collect();
        panic!(
            "{name}: the log differs between 1 and 2 threads:\n{}",
            diff.join("\n")
        );
    }
    let (da, db) = (
        std::fs::read(one.join("dump.txt")).expect("dump"),
        std::fs::read(two.join("dump.txt")).expect("dump"),
    );
    assert!(!da.is_empty(), "{name}: empty dump");
    assert!(da == db, "{name}: the dump differs between 1 and 2 threads");
    for d in [one, two] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// sph/rhosum + sph/idealgas (hybrid/overlay), 16,064 atoms and as many ghosts again.
#[test]
fn shock3d_same_bits_on_1_and_2_threads() {
    check("shock3d.in", "", &[("steps", "10")]);
}

/// sph/taitwater/morris, 87,773 atoms.
#[test]
fn dambreak_same_bits_on_1_and_2_threads() {
    check("dambreak.in", "", &[("steps", "10")]);
}

/// sph/heatconduction.
#[test]
fn heat3d_same_bits_on_1_and_2_threads() {
    check("heat3d.in", "", &[("steps", "10")]);
}

/// sph/taitwater/morris + soft (hybrid/overlay, soft's energy in pe) with bonds.
#[test]
fn bonded_same_bits_on_1_and_2_threads() {
    check(
        "bonded.in",
        "thermo_style custom step atoms ke pe ebond press\n",
        &[("steps", "10")],
    );
}

/// sph/rhosum + sph/taitwater (2-D).
#[test]
fn water_collapse_same_bits_on_1_and_2_threads() {
    check("water_collapse.in", "", &[("steps", "10")]);
}
