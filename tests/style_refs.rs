//! Per-style reference tests in the manner of LAMMPS's `unittest/force-styles` YAML files: for
//! each supported pair style, bond style and integrating fix, a small configuration
//! (tests/decks/styles/<style>/<config>.in, reading a committed data file from
//! tests/decks/styles/data/) runs on the native engine, and its per-atom dump (x, v, f, rho, drho,
//! esph, desph, every step) must match what the real lmp wrote (reference/styles/<style>/<config>.dump,
//! made by scripts/make-style-reference): within 1e-12 of the column's largest magnitude in that
//! snapshot, at setup (step 0) and after steps alike (measured 2026-12-17: worst 2.3e-16 at step 0,
//! 8.0e-15 after steps, fix_rigid/3d_single fz); x/y/z of periodic dimensions
//! by minimum image. No LAMMPS is needed at test time; with `$DMP_LMP` (scripts/test sets it) the
//! live lmp is run too and must still write the committed references.

use dmp::compare::diff::periodic_length;
use dmp::compare::dumpread::{parse_dump, Snapshot};
use dmp::compare::sha256::sha256_hex;
use std::path::PathBuf;
use std::process::Command;

/// The tolerance of every value, relative to its column's magnitude in the snapshot (after
/// setup and after steps: these 10-step decks agree with lmp to 1e-14 and better).
const RTOL: f64 = 1e-12;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The reference file without its `# key: value` header, parsed; and the header lines.
fn reference(name: &str) -> (Vec<Snapshot>, Vec<String>) {
    let p = root().join("reference/styles").join(format!("{name}.dump"));
    let text = std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("{}: {e} (run scripts/make-style-reference)", p.display()));
    let header: Vec<String> = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.to_string())
        .collect();
    let body: String = text
        .lines()
        .skip(header.len())
        .map(|l| format!("{l}\n"))
        .collect();
    (
        parse_dump(&body, &p.display().to_string()).expect("reference dump parses"),
        header,
    )
}

/// Runs the deck natively in a temporary folder holding it and the data files.
fn native(name: &str) -> Vec<Snapshot> {
    run_engine(std::path::Path::new(env!("CARGO_BIN_EXE_dmp")), name)
}

/// The live lmp named by `$DMP_LMP` (scripts/test sets it), if any.
fn live_lmp() -> Option<PathBuf> {
    let p = PathBuf::from(std::env::var_os("DMP_LMP")?);
    p.is_file().then_some(p)
}

/// Runs `program` (dmp or lmp) on the deck in a temporary folder holding it and the data files.
fn run_engine(program: &std::path::Path, name: &str) -> Vec<Snapshot> {
    let deck = root().join("tests/decks/styles").join(format!("{name}.in"));
    let dir = std::env::temp_dir().join(format!(
        "dmp-style-{}-{}-{}",
        std::process::id(),
        program.file_name().unwrap_or_default().to_string_lossy(),
        name.replace('/', "-")
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = deck.file_name().unwrap().to_owned();
    std::fs::copy(&deck, dir.join(&file)).expect("copy deck");
    for e in std::fs::read_dir(root().join("tests/decks/styles/data")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
    }
    let out = Command::new(program)
        .current_dir(&dir)
        .arg("-in")
        .arg(&file)
        .args(["-log", "log.lammps", "-screen", "none"])
        .env("OMP_NUM_THREADS", "1")
        .output()
        .expect("start dmp");
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    assert!(
        out.status.success(),
        "{} failed on {name}:\n{}{}\n--- log ---\n{log}",
        program.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join("style.dump")).expect("style.dump written");
    let _ = std::fs::remove_dir_all(&dir);
    parse_dump(&text, "native style.dump").expect("native dump parses")
}

/// Every value over tolerance, as readable lines (empty when all agree).
fn differences(name: &str, a: &[Snapshot], b: &[Snapshot]) -> Vec<String> {
    let mut bad = Vec::new();
    let sa: Vec<i64> = a.iter().map(|s| s.step).collect();
    let sb: Vec<i64> = b.iter().map(|s| s.step).collect();
    if sa != sb {
        return vec![format!("{name}: steps native {sa:?} vs lmp {sb:?}")];
    }
    for (x, y) in a.iter().zip(b) {
        if x.columns != y.columns {
            bad.push(format!(
                "{name} step {}: columns {:?} vs {:?}",
                x.step, x.columns, y.columns
            ));
            continue;
        }
        if x.bbox != y.bbox {
            bad.push(format!(
                "{name} step {}: box {:?} vs {:?}",
                x.step, x.bbox, y.bbox
            ));
        }
        let (ia, ib) = (x.id_index().unwrap(), y.id_index().unwrap());
        let mut ids: Vec<i64> = ib.keys().copied().collect();
        ids.sort();
        let mut ida: Vec<i64> = ia.keys().copied().collect();
        ida.sort();
        if ida != ids {
            bad.push(format!(
                "{name} step {}: atom ids {ida:?} vs {ids:?}",
                x.step
            ));
            continue;
        }
        let rtol = RTOL;
        for (c, col) in x.columns.iter().enumerate() {
            if col == "id" {
                continue;
            }
            let scale = x
                .rows
                .iter()
                .chain(&y.rows)
                .map(|r| r[c].abs())
                .fold(0.0, f64::max);
            let period = periodic_length(y, col);
            for id in &ids {
                let (va, vb) = (x.rows[ia[id]][c], y.rows[ib[id]][c]);
                let mut d = va - vb;
                if let Some(l) = period {
                    d -= l * (d / l).round();
                }
                let ok = if col == "type" {
                    va == vb
                } else {
                    va == vb || d.abs() <= rtol * scale
                };
                if !ok {
                    bad.push(format!(
                        "{name} step {} column {col} atom {id}: native {va:e} lmp {vb:e} (rel {:.2e} of {scale:.3e}, tol {rtol:e})",
                        x.step,
                        d.abs() / scale
                    ));
                }
            }
        }
    }
    bad
}

/// The worst |native − lmp| / scale over all values after setup and after steps (the ratios
/// `RTOL` bounds), with where it is, for the log of what was measured.
fn worst(a: &[Snapshot], b: &[Snapshot]) -> [(f64, String); 2] {
    let mut w = [(0.0, String::new()), (0.0, String::new())];
    for (x, y) in a.iter().zip(b) {
        let (Ok(ia), Ok(ib)) = (x.id_index(), y.id_index()) else {
            continue;
        };
        for (c, col) in x.columns.iter().enumerate() {
            if col == "id" || col == "type" || x.columns != y.columns {
                continue;
            }
            let scale = x
                .rows
                .iter()
                .chain(&y.rows)
                .map(|r| r[c].abs())
                .fold(0.0, f64::max);
            let period = periodic_length(y, col);
            for (id, &kb) in &ib {
                let Some(&ka) = ia.get(id) else { continue };
                let mut d = x.rows[ka][c] - y.rows[kb][c];
                if let Some(l) = period {
                    d -= l * (d / l).round();
                }
                let r = if d == 0.0 { 0.0 } else { d.abs() / scale };
                let k = usize::from(x.step != 0);
                if r > w[k].0 {
                    w[k] = (r, format!("step {} {col} atom {id}", x.step));
                }
            }
        }
    }
    w
}

fn check(name: &str) {
    let (b, _) = reference(name);
    // with $DMP_LMP, the live lmp must still write the committed reference
    if let Some(lmp) = live_lmp() {
        let live = run_engine(&lmp, name);
        let bad = differences(name, &live, &b);
        assert!(
            bad.is_empty(),
            "live lmp no longer gives the reference:\n{}",
            bad.join("\n")
        );
    }
    let a = native(name);
    let [w0, w1] = worst(&a, &b);
    eprintln!(
        "{name}: worst step 0 {:.2e} ({}), steps 1-10 {:.2e} ({})",
        w0.0, w0.1, w1.0, w1.1
    );
    let bad = differences(name, &a, &b);
    assert!(
        bad.is_empty(),
        "{} value(s) differ from lmp:\n{}",
        bad.len(),
        bad.iter()
            .take(if std::env::var_os("DMP_STYLE_ALL").is_some() {
                usize::MAX
            } else {
                40
            })
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

/// Every deck under tests/decks/styles, as `style/config`.
fn all_decks() -> Vec<String> {
    let base = root().join("tests/decks/styles");
    let mut v = Vec::new();
    for s in std::fs::read_dir(&base).unwrap() {
        let s = s.unwrap();
        if !s.path().is_dir() || s.file_name() == "data" {
            continue;
        }
        for f in std::fs::read_dir(s.path()).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|e| e == "in") {
                v.push(format!(
                    "{}/{}",
                    s.file_name().to_string_lossy(),
                    f.file_stem().unwrap().to_string_lossy()
                ));
            }
        }
    }
    v.sort();
    v
}

macro_rules! style_tests {
    ($($(#[$m:meta])* $f:ident => $name:literal,)*) => {
        $( #[test] $(#[$m])* fn $f() { check($name); } )*
        const LISTED: &[&str] = &[$($name),*];
    };
}

style_tests! {
    sph_taitwater_2d_types => "sph_taitwater/2d_types",
    sph_taitwater_3d => "sph_taitwater/3d",
    sph_taitwater_morris_2d_types => "sph_taitwater_morris/2d_types",
    sph_taitwater_morris_3d => "sph_taitwater_morris/3d",
    sph_taitwater_morris_golden_two => "sph_taitwater_morris/golden_two",
    sph_rhosum_2d_types => "sph_rhosum/2d_types",
    // pins LAMMPS's half-from-full pair ownership under hybrid with a full-list sub-style: the
    // periodic pair 13-40 is stored at 40 (13 the ghost), which the setup ghost-vest quirk shows
    sph_rhosum_3d_overlay_tait => "sph_rhosum/3d_overlay_tait",
    sph_rhosum_3d_overlay_tait_fixed => "sph_rhosum/3d_overlay_tait_fixed",
    sph_heatconduction_2d_types => "sph_heatconduction/2d_types",
    sph_heatconduction_3d => "sph_heatconduction/3d",
    sph_idealgas_2d => "sph_idealgas/2d",
    sph_idealgas_3d => "sph_idealgas/3d",
    soft_2d_types => "soft/2d_types",
    soft_3d => "soft/3d",
    hybrid_overlay_2d_types => "hybrid_overlay/2d_types",
    hybrid_overlay_3d => "hybrid_overlay/3d",
    // sph/taitwater + lj/cut (shift through `pair_modify pair lj/cut`) + morse on 1-2
    hybrid_overlay_2d_lj => "hybrid_overlay/2d_lj",
    lj_cut_3d_types => "lj_cut/3d_types",
    lj_cut_2d_arith => "lj_cut/2d_arith",
    morse_3d => "morse/3d",
    morse_2d_noshift => "morse/2d_noshift",
    bond_harmonic_2d_lsm => "bond_harmonic/2d_lsm",
    bond_harmonic_3d_nve => "bond_harmonic/3d_nve",
    fix_sph_2d_monaghan => "fix_sph/2d_monaghan",
    fix_sph_stationary_2d => "fix_sph_stationary/2d",
    fix_sph_stationary_3d => "fix_sph_stationary/3d",
    fix_nve_2d => "fix_nve/2d",
    fix_move_2d_linear => "fix_move/2d_linear",
    fix_move_2d_wiggle => "fix_move/2d_wiggle",
    fix_move_3d_rotate => "fix_move/3d_rotate",
    // in 2D lmp keeps z and vz of the rigid body's atoms exactly 0, and so does dmp
    fix_rigid_2d_single => "fix_rigid/2d_single",
    fix_rigid_3d_single => "fix_rigid/3d_single",
}

#[test]
fn every_deck_is_tested_and_has_a_current_reference() {
    let decks = all_decks();
    let mut listed: Vec<String> = LISTED.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(
        decks, listed,
        "add new decks to style_tests! in tests/style_refs.rs"
    );
    for d in &decks {
        let (snaps, header) = reference(d);
        assert!(
            header[0].starts_with("# LAMMPS (22 Jul 2025"),
            "{d}: {}",
            header[0]
        );
        assert!(
            header.iter().any(|l| l.starts_with("# command: lmp -in ")),
            "{d}"
        );
        // the deck has not changed since its reference was made
        let deck =
            std::fs::read(root().join("tests/decks/styles").join(format!("{d}.in"))).unwrap();
        let sha = sha256_hex(&deck);
        assert!(
            header.iter().any(|l| *l == format!("# deck sha256: {sha}")),
            "{d}: deck changed since its reference was made; run scripts/make-style-reference {d}"
        );
        // nor the data file it reads: `# data: PATH sha256 HEX`, one line per file read
        let data: Vec<&String> = header
            .iter()
            .filter(|l| l.starts_with("# data: "))
            .collect();
        // (a deck that creates its atoms, golden_two, reads none: the check below covers the rest)
        for l in data {
            let w: Vec<&str> = l["# data: ".len()..].split_whitespace().collect();
            assert!(w.len() == 3 && w[1] == "sha256", "{d}: malformed '{l}'");
            let bytes =
                std::fs::read(root().join(w[0])).unwrap_or_else(|e| panic!("{d}: {}: {e}", w[0]));
            assert_eq!(
                sha256_hex(&bytes),
                w[2],
                "{d}: {} changed since its reference was made; run scripts/make-style-reference {d}",
                w[0]
            );
        }
        // the deck reads exactly the data files the header names
        let text = String::from_utf8_lossy(&deck).into_owned();
        for l in text
            .lines()
            .filter(|l| l.trim_start().starts_with("read_data"))
        {
            let f = l.split_whitespace().nth(1).unwrap_or("");
            let name = f.rsplit('/').next().unwrap_or(f);
            assert!(
                header
                    .iter()
                    .any(|h| h.starts_with("# data: ") && h.contains(&format!("/{name} "))),
                "{d}: reads {f} but its reference has no '# data:' line for it"
            );
        }
        assert!(
            !header
                .iter()
                .any(|l| l.contains("/work/") || l.contains("/home/") || l.contains("/tmp/")),
            "{d}: machine path in the reference header"
        );
        // a real configuration: something interacts after setup
        let s0 = &snaps[0];
        assert!(s0.natoms >= 2, "{d}");
        assert!(snaps.len() <= 11, "{d}: at most 10 steps");
    }
}

/// spec §12.1: the golden two-particle Morris case, as lmp wrote it and as dmp computes it.
#[test]
fn golden_two_particle_morris() {
    let (b, _) = reference("sph_taitwater_morris/golden_two");
    let a = native("sph_taitwater_morris/golden_two");
    for (who, s) in [("lmp", &b[0]), ("dmp", &a[0])] {
        let v = |id, c| s.value(id, c).unwrap();
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-15 * y.abs();
        assert!(
            close(v(1, "fx"), -0.0010732918367269445),
            "{who} fx {}",
            v(1, "fx")
        );
        assert!(
            close(v(1, "fy"), -0.00030547054134839017),
            "{who} fy {}",
            v(1, "fy")
        );
        assert!(close(v(2, "fx"), 0.0010732918367269445), "{who}");
        for id in [1, 2] {
            assert!(
                close(v(id, "c_p[2]"), 11.145637278509641),
                "{who} drho {}",
                v(id, "c_p[2]")
            );
            assert!(
                close(v(id, "c_p[4]"), 0.00024541266858060687),
                "{who} desph {}",
                v(id, "c_p[4]")
            );
        }
    }
}

/// The yardstick of these references: a 1e-9 relative change of any one column (every value
/// of it in every snapshot) of any reference is caught, and only that column is reported.
#[test]
fn every_style_reference_column_is_caught_at_1e_9() {
    let mut checked = 0;
    for name in all_decks() {
        let (b, _) = reference(&name);
        assert!(
            differences(&name, &b, &b).is_empty(),
            "{name} against itself"
        );
        for (c, col) in b[0].columns.iter().enumerate() {
            if col == "id" || col == "type" {
                continue;
            }
            let mut p = b.clone();
            let mut changed = 0;
            for snap in &mut p {
                for r in &mut snap.rows {
                    if r[c] != 0.0 {
                        r[c] *= 1.0 + 1e-9;
                        changed += 1;
                    }
                }
            }
            if changed == 0 {
                continue; // zero everywhere (vz, fz of a 2-D deck): nothing to scale
            }
            let bad = differences(&name, &p, &b);
            let tag = format!(" column {col} ");
            assert!(
                !bad.is_empty() && bad.iter().all(|l| l.contains(&tag)),
                "{name}: a 1e-9 change of {col} gave {:?}",
                bad.iter().take(3).collect::<Vec<_>>()
            );
            checked += 1;
        }
    }
    assert!(checked >= 300, "{checked} columns");
}
