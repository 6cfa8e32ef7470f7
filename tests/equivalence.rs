//! Equivalence with LAMMPS: each deck under tests/decks/equiv/ runs on the native engine and
//! its thermo (every column, every output step, every run) and its dumps (every column, atoms
//! matched by id, scaled by the column's largest magnitude) must match the committed output
//! of the pinned LAMMPS in reference/equiv/<deck>/ within rtol 1e-10 (atol 1e-14).
//! With DMP_LMP set (scripts/test sets it), the live lmp is also run and checked against the
//! same references, so they are proven to still hold.

use dmp::compare::diff::{compare_dumps, compare_logs, Report, Tolerance};
use dmp::compare::{dumpread, logread};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_in_temp(program: &Path, deck: &str, label: &str) -> PathBuf {
    let src = root().join("tests/decks/equiv").join(deck);
    let dir = std::env::temp_dir().join(format!("dmp-equiv-{label}-{}-{deck}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::copy(&src, dir.join(deck)).expect("copy deck");
    let out = Command::new(program)
        .current_dir(&dir)
        .args([
            "-in",
            deck,
            "-log",
            "log.lammps",
            "-screen",
            "none",
            "-var",
            "lib",
        ])
        // decks that include a reusable fragment find it through `lib` (decks/fragments/)
        .arg(root().join("decks/fragments"))
        .env("OMP_NUM_THREADS", "1")
        .output()
        .expect("start engine");
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    assert!(
        out.status.success(),
        "{label} failed on {deck}:\n{}\n{}\n--- log tail ---\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
        log.lines()
            .rev()
            .take(15)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("\n")
    );
    dir
}

fn dump_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with("dump."))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Text outputs a deck writes (fix print, fix ave/time files): `*.txt` in the reference.
fn text_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".txt"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Line by line, word by word: numbers within rtol 1e-10 (atol 1e-14), other words equal.
fn compare_text(a: &str, b: &str) -> Result<(), String> {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    if la.len() != lb.len() {
        return Err(format!("{} lines against {}", la.len(), lb.len()));
    }
    for (k, (x, y)) in la.iter().zip(&lb).enumerate() {
        let (wx, wy): (Vec<&str>, Vec<&str>) = (
            x.split_whitespace().collect(),
            y.split_whitespace().collect(),
        );
        let same = wx.len() == wy.len()
            && wx
                .iter()
                .zip(&wy)
                .all(|(p, q)| match (p.parse::<f64>(), q.parse::<f64>()) {
                    (Ok(u), Ok(v)) => (u - v).abs() <= 1e-10 * u.abs().max(v.abs()) + 1e-14,
                    _ => p == q,
                });
        if !same {
            return Err(format!("line {}: '{x}' against '{y}'", k + 1));
        }
    }
    Ok(())
}

/// Compare a run directory with the reference directory; panics with the report on mismatch.
fn check_against_reference(run: &Path, reference: &Path, what: &str) {
    let tol = Tolerance::default();
    let mut rep = Report::new("per-step", tol, what, "reference lmp");
    let a = logread::read_log(run.join("log.lammps")).expect("read run log");
    let b = logread::read_log(reference.join("log.lammps")).expect("read reference log");
    assert!(!b.runs.is_empty(), "reference log has no thermo");
    compare_logs(&a, &b, &tol, None, &mut rep);
    let names = dump_files(reference);
    for n in &names {
        let sa =
            dumpread::read_dump(run.join(n)).unwrap_or_else(|e| panic!("{what}: dump {n}: {e}"));
        let sb = dumpread::read_dump(reference.join(n)).expect("reference dump");
        compare_dumps(n, &sa, &sb, &tol, false, &mut rep);
    }
    for n in text_files(reference) {
        let a = std::fs::read_to_string(run.join(&n))
            .unwrap_or_else(|e| panic!("{what}: {n} was not written: {e}"));
        let b = std::fs::read_to_string(reference.join(&n)).expect("reference text file");
        if let Err(e) = compare_text(&a, &b) {
            panic!("{what}: {n} differs from the LAMMPS reference: {e}");
        }
    }
    rep.finish();
    assert!(
        rep.pass,
        "{what} differs from the LAMMPS reference in {}:\n{}",
        reference.display(),
        rep.render()
    );
}

fn equivalence(deck: &str) {
    let name = deck.trim_end_matches(".in");
    let reference = root().join("reference/equiv").join(name);
    assert!(
        reference.join("log.lammps").exists(),
        "no reference for {deck}: run scripts/make-reference"
    );
    let dir = run_in_temp(Path::new(env!("CARGO_BIN_EXE_dmp")), deck, "dmp");
    check_against_reference(&dir, &reference, "dmp");
    let _ = std::fs::remove_dir_all(&dir);
    if let Ok(lmp) = std::env::var("DMP_LMP") {
        if Path::new(&lmp).exists() {
            let dir = run_in_temp(Path::new(&lmp), deck, "lmp");
            check_against_reference(&dir, &reference, "live lmp");
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

macro_rules! deck_tests {
    ($($t:ident => $f:literal),* $(,)?) => { $( #[test] fn $t() { equivalence($f); } )* };
}

deck_tests! {
    heat_conduction_2d => "heat2d.in",
    heat_conduction_3d => "heat3d.in",
    shock_tube_2d => "shock2d.in",
    shock_tube_2d_two_types => "shock2d_twotype.in",
    lid_driven_cavity => "cavity.in",
    dam_break_3d => "dambreak3d.in",
    tait_box_dt_reset => "taitbox_dtreset.in",
    sph_lj_fluid => "sphlj.in",
    lsm_block_in_fluid => "lsm_block.in",
    lsm_dissolve_loop => "lsm_dissolve.in",
    membrane_ring_band => "membrane.in",
    paddle_noslip_and_stock => "paddle.in",
    virial_tallied_on_reading_steps => "virial_schedule.in",
    random_drawn_for_fix_groups => "random_fix.in",
    pe_atom_soft_bond_hybrid_periodic => "pe_atom.in",
    random_normal_atom_and_equal_streams => "random_atom.in",
}
