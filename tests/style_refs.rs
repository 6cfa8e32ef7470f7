//! Per-style reference tests in the manner of LAMMPS's `unittest/force-styles` YAML files: for
//! each supported pair style, bond style and integrating fix, a small configuration
//! (tests/decks/styles/<style>/<config>.in, reading a committed data file from
//! tests/decks/styles/data/) runs on the native engine, and its per-atom dump (x, v, f, rho, drho,
//! esph, desph, every step) must match what the real lmp wrote (reference/styles/<style>/<config>.dump,
//! made by scripts/make-style-reference): after setup (step 0) within 1e-12 and after steps within
//! 1e-10, relative to the column's largest magnitude in that snapshot; x/y/z of periodic dimensions
//! by minimum image. No LAMMPS is needed at test time; with `$DMP_LMP` (scripts/test sets it) the
//! live lmp is run too and must still write the committed references.

use dmp::compare::diff::periodic_length;
use dmp::compare::dumpread::{parse_dump, Snapshot};
use std::path::PathBuf;
use std::process::Command;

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
        let rtol = if x.step == 0 { 1e-12 } else { 1e-10 };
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

/// SHA-256 (FIPS 180-4) of a small file, to tie each reference to its deck.
fn sha256_hex(data: &[u8]) -> String {
    const K: [u32; 64] = [
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2,
    ];
    let mut h: [u32; 8] = [
        0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab,
        0x5be0cd19,
    ];
    let mut m = data.to_vec();
    m.push(0x80);
    while m.len() % 64 != 56 {
        m.push(0);
    }
    m.extend_from_slice(&((data.len() as u64) * 8).to_be_bytes());
    for chunk in m.chunks(64) {
        let mut w = [0u32; 64];
        for i in 0..16 {
            w[i] = u32::from_be_bytes(chunk[4 * i..4 * i + 4].try_into().unwrap());
        }
        for i in 16..64 {
            let s0 = w[i - 15].rotate_right(7) ^ w[i - 15].rotate_right(18) ^ (w[i - 15] >> 3);
            let s1 = w[i - 2].rotate_right(17) ^ w[i - 2].rotate_right(19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16]
                .wrapping_add(s0)
                .wrapping_add(w[i - 7])
                .wrapping_add(s1);
        }
        let mut v = h;
        for i in 0..64 {
            let s1 = v[4].rotate_right(6) ^ v[4].rotate_right(11) ^ v[4].rotate_right(25);
            let ch = (v[4] & v[5]) ^ (!v[4] & v[6]);
            let t1 = v[7]
                .wrapping_add(s1)
                .wrapping_add(ch)
                .wrapping_add(K[i])
                .wrapping_add(w[i]);
            let s0 = v[0].rotate_right(2) ^ v[0].rotate_right(13) ^ v[0].rotate_right(22);
            let maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
            let t2 = s0.wrapping_add(maj);
            v = [
                t1.wrapping_add(t2),
                v[0],
                v[1],
                v[2],
                v[3].wrapping_add(t1),
                v[4],
                v[5],
                v[6],
            ];
        }
        for (a, b) in h.iter_mut().zip(v) {
            *a = a.wrapping_add(b);
        }
    }
    h.iter().map(|x| format!("{x:08x}")).collect()
}

#[test]
fn sha256_known_value() {
    assert_eq!(
        sha256_hex(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}
