//! The exact engine to the last bit: on these equivalence decks every value of every dump
//! snapshot that dmp writes is the same text as LAMMPS's committed dump (reference/equiv/), not
//! merely within the suite's tolerance. Each deck pins a piece of LAMMPS's operation order:
//! - `langevin2d`: a periodic 2-D box whose corner atoms have edge and corner ghost images;
//!   LAMMPS's reverse communication adds the swaps in reverse, each ghost into the atom it was
//!   copied from (f_s + f_y) + (f_x + f_xy), which is what makes the corner atoms' forces
//!   bit-identical (summed ghost by ghost into the owner it was off by an ulp on 22 values);
//! - `heat2d`, `chunk_bins3d`, `chunk_soft2d`: the SPH and soft pair loops in LAMMPS's list order;
//! - `random_atom`, `random_fix`, `lost_atoms`: the random streams and the lost-atom path.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Snapshots of a dump: step → atom id → the values' text.
fn snapshots(path: &Path) -> HashMap<i64, HashMap<String, Vec<String>>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let mut out = HashMap::new();
    let mut k = 0;
    while k < lines.len() {
        if !lines[k].starts_with("ITEM: TIMESTEP") {
            k += 1;
            continue;
        }
        let step: i64 = lines[k + 1].trim().parse().expect("step");
        let n: usize = lines[k + 3].trim().parse().expect("atom count");
        let mut a = k + 4;
        while !lines[a].starts_with("ITEM: ATOMS") {
            a += 1;
        }
        let rows = lines[a + 1..a + 1 + n]
            .iter()
            .map(|l| {
                let mut w = l.split_whitespace().map(str::to_string);
                let id = w.next().expect("id");
                (id, w.collect())
            })
            .collect();
        out.insert(step, rows);
        k = a + 1 + n;
    }
    out
}

fn bit_identical(deck: &str, dumps: &[&str]) {
    let dir = std::env::temp_dir().join(format!("dmp-bitwise-{}-{deck}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = format!("{deck}.in");
    std::fs::copy(
        root().join("tests/decks/equiv").join(&file),
        dir.join(&file),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args([
            "-in",
            &file,
            "-log",
            "log.lammps",
            "-screen",
            "none",
            "-var",
            "lib",
        ])
        .arg(root().join("decks/fragments"))
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .expect("run dmp");
    assert!(
        out.status.success(),
        "{deck}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    for d in dumps {
        let ours = snapshots(&dir.join(d));
        let lmp = snapshots(&root().join("reference/equiv").join(deck).join(d));
        assert!(!lmp.is_empty(), "{deck}/{d}: the reference has no snapshot");
        let mut compared = 0;
        for (step, rows) in &lmp {
            let mine = ours
                .get(step)
                .unwrap_or_else(|| panic!("{deck}/{d}: no step {step} in dmp's dump"));
            assert_eq!(mine.len(), rows.len(), "{deck}/{d} step {step}: atom count");
            for (id, vals) in rows {
                let m = mine
                    .get(id)
                    .unwrap_or_else(|| panic!("{deck}/{d}: no atom {id}"));
                assert_eq!(
                    m, vals,
                    "{deck}/{d} step {step} atom {id}: not LAMMPS's bits"
                );
                compared += vals.len();
            }
        }
        assert!(compared > 0);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn langevin2d_corner_ghosts() {
    bit_identical("langevin2d", &["dump.langevin2d"]);
}

#[test]
fn heat2d() {
    bit_identical("heat2d", &["dump.final"]);
}

#[test]
fn chunk_decks() {
    bit_identical("chunk_bins3d", &["dump.bins3d"]);
    bit_identical("chunk_soft2d", &["dump.soft2d"]);
}

#[test]
fn random_and_lost() {
    bit_identical("random_atom", &["dump.random_atom"]);
    bit_identical("random_fix", &["dump.rfix"]);
    bit_identical("lost_atoms", &["dump.lost.txt"]);
}
