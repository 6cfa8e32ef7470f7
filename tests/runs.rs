//! Whole-run behaviour that is not about agreeing with LAMMPS: a blown-up run stops with a
//! message and leaves complete outputs behind.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn blown_up_run_stops_with_a_message_and_valid_outputs() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("dmp-blowup-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        root.join("tests/decks/runs/blowup.in"),
        dir.join("blowup.in"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["-in", "blowup.in", "-log", "log.lammps", "-screen", "none"])
        .output()
        .expect("run dmp");
    assert!(!out.status.success(), "a blown-up run must fail");
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        log.contains("blew up at step") || stderr.contains("blew up at step"),
        "message missing:\n{log}\n{stderr}"
    );
    // every snapshot written before the stop is complete and finite
    let snaps = dmp::compare::read_dump(dir.join("dump.blowup")).expect("dump stays readable");
    assert!(!snaps.is_empty());
    assert_eq!(snaps[0].step, 0);
    for s in &snaps {
        assert_eq!(s.rows.len(), 36);
        assert!(
            s.rows.iter().flatten().all(|v| v.is_finite()),
            "step {} has non-finite values",
            s.step
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn property_atom_nbonds_counts_bonds_stored_per_atom_as_lmp() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("dmp-nbonds-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(root.join("tests/decks/runs/nbonds.in"), dir.join("nb.in")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["-in", "nb.in", "-log", "none", "-screen", "none"])
        .output()
        .expect("run dmp");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let snaps = dmp::compare::read_dump(dir.join("nb.txt")).expect("dump");
    let s = &snaps[0];
    // values printed by lmp 22Jul2025 for the same deck
    for (id, want) in [(1, 1.0), (2, 1.0), (3, 0.0)] {
        assert_eq!(s.value(id, "c_nb"), Some(want), "atom {id}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
