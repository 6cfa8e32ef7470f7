//! Geometry, atom creation, data files and per-atom setup against the real LAMMPS
//! (22 Jul 2025). Each deck under tests/decks/setup/ ends with `write_data ${out}/out.data`;
//! the `<deck>.data` next to it is what lmp wrote for the same deck
//! (`lmp -in <deck>.in -var out DIR -var dir tests/decks/setup`), and dmp must write the
//! identical file: positions, velocities (RanPark streams, temperature scaling), types,
//! image flags, storage order and IDs all included.

use dmp::input::Interpreter;
use dmp::output::{Output, SharedBuf};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/decks/setup")
}

/// Run a deck natively with `out` and `dir` variables; return (screen text, written data file).
fn run(name: &str) -> (String, String) {
    let out = std::env::temp_dir().join(format!("dmp-setup-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let buf = SharedBuf::default();
    {
        dmp::output::set_allow_write_anywhere(true); // decks write to temp folders
        let mut it = Interpreter::new(dmp::engine::new_engine(), Output::capture(buf.clone()));
        it.set_command_line_var("out", vec![out.to_string_lossy().into_owned()]);
        it.set_command_line_var("dir", vec![dir().to_string_lossy().into_owned()]);
        let deck = dir().join(format!("{name}.in"));
        match it.run_file(&deck.to_string_lossy()) {
            Ok(()) => it.finish(),
            Err(e) => panic!("deck {name} failed: {e}\n{}", buf.text()),
        }
    }
    let data = std::fs::read_to_string(out.join("out.data")).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&out);
    (buf.text(), data)
}

fn golden(name: &str) -> String {
    std::fs::read_to_string(dir().join(format!("{name}.data"))).unwrap()
}

fn same_as_lmp(name: &str) -> String {
    let (screen, data) = run(name);
    let want = golden(name);
    if data != want {
        let diff: Vec<String> = want
            .lines()
            .zip(data.lines())
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .take(8)
            .map(|(i, (a, b))| format!("line {}: lmp `{a}` dmp `{b}`", i + 1))
            .collect();
        panic!(
            "{name}: data file differs from lmp ({} vs {} lines)\n{}\n--- screen ---\n{screen}",
            want.lines().count(),
            data.lines().count(),
            diff.join("\n")
        );
    }
    screen
}

fn has(screen: &str, line: &str) {
    assert!(
        screen.lines().any(|l| l.trim_end() == line),
        "missing line `{line}` in:\n{screen}"
    );
}

/// sc lattice with origin, `s s s` box pre-expansion (includes the hi faces), basis types,
/// velocity create loop geom dist gaussian.
#[test]
fn lattice_sc_shrinkwrap_basis_velocity_geom() {
    let s = same_as_lmp("t1");
    has(&s, "Lattice spacing in x,y,z = 1.259921 1.259921 1.259921");
    has(&s, "Created 24 atoms");
}

/// 2D hex lattice, cylinder with INF ends, set region type, velocity loop local rot yes,
/// delete_atoms region (swap-with-last, compress), displace_atoms rotate.
#[test]
fn hex_2d_cylinder_delete_rotate_velocity_local() {
    let s = same_as_lmp("t2");
    has(&s, "Created 40 atoms");
    has(&s, "  7 settings made for type");
    has(&s, "Deleted 7 atoms, new total = 33");
}

/// bcc lattice; union/intersect/side out/EDGE/INF regions; cone; velocity create mom no,
/// set with NULL and sum, ramp; displace move and ramp; delete_atoms overlap.
#[test]
fn bcc_regions_velocity_set_ramp_displace_overlap() {
    same_as_lmp("t3");
}

/// fcc reduced density, set type/fraction, set with an atom-style variable, group styles,
/// velocity create loop all (the default).
#[test]
fn fcc_set_group_velocity_all() {
    let s = same_as_lmp("sets");
    has(
        &s,
        "Lattice spacing in x,y,z = 1.6795962 1.6795962 1.6795962",
    );
    has(&s, "Created 108 atoms");
    has(&s, "  37 settings made for type/fraction");
    has(&s, "  5 settings made for sph/e");
    for l in [
        "37 atoms in group two",
        "8 atoms in group lo",
        "43 atoms in group un",
        "2 atoms in group in",
        "71 atoms in group sub",
        "0 atoms in group e",
    ] {
        has(&s, l);
    }
}

/// create_atoms random (RanPark with LAMMPS's warm-up), tags continuing after the lattice atoms.
#[test]
fn create_atoms_random() {
    let s = same_as_lmp("random");
    has(&s, "Created 5 atoms");
}

/// displace_atoms random (per-atom reseeded RanPark) with image flags from the remap.
#[test]
fn displace_random_remap() {
    same_as_lmp("displace");
}

/// hybrid sph bond write_data column order (x y z rho esph cv molecule) and Bonds section.
#[test]
fn hybrid_sph_bond_layout() {
    same_as_lmp("hybrid");
}

/// read_data of a file lmp wrote, written back unchanged.
#[test]
fn read_data_roundtrip_sph() {
    let s = same_as_lmp("read_sph");
    has(&s, "  37 atoms");
    has(&s, "  37 velocities");
}

#[test]
fn read_data_roundtrip_hybrid_bonds() {
    let s = same_as_lmp("read_hybrid");
    has(&s, "  2 bonds");
}

/// read_data add append + shift (box grows) + offset + group.
#[test]
fn read_data_add_append_shift_offset() {
    let s = same_as_lmp("read_add");
    has(&s, "37 atoms in group new2");
}

/// v_c = count(d) each step, from lmp's thermo output.
fn counts(screen: &str) -> Vec<i64> {
    let mut v = Vec::new();
    let mut on = false;
    for l in screen.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            on = true;
            continue;
        }
        if on {
            match w.first().and_then(|s| s.parse::<i64>().ok()) {
                Some(_) if w.len() >= 2 => v.push(w[1].parse().unwrap()),
                _ => on = false,
            }
        }
    }
    v
}

/// Dynamic group by region, every step: lmp's counts are 144 108 108 108 144 108 — on a
/// reneighboring step membership follows the wrapped positions.
#[test]
fn dynamic_group_counts() {
    let (s, _) = run("dynamic");
    assert_eq!(counts(&s), vec![144, 108, 108, 108, 144, 108], "{s}");
    let (s, _) = run("dynamic_norebuild");
    assert_eq!(counts(&s), vec![144, 108, 108, 108, 108, 72], "{s}");
}

/// Errors name the offending word or file line.
#[test]
fn errors() {
    let bad = std::env::temp_dir().join(format!("dmp-setup-bad-{}.data", std::process::id()));
    std::fs::write(&bad, "title\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 0.5 0.5\n2 1 0.1 0.1 0.1\n").unwrap();
    let buf = SharedBuf::default();
    dmp::output::set_allow_write_anywhere(true); // decks write to temp folders
    let mut it = Interpreter::new(dmp::engine::new_engine(), Output::capture(buf.clone()));
    let e = it
        .run_string("bad", &format!("read_data {}\n", bad.to_string_lossy()))
        .expect_err("malformed data file must fail");
    let msg = e.to_string();
    assert!(msg.contains("line 11"), "{msg}");
    let _ = std::fs::remove_file(&bad);

    dmp::output::set_allow_write_anywhere(true); // decks write to temp folders

    let mut it = Interpreter::new(
        dmp::engine::new_engine(),
        Output::capture(SharedBuf::default()),
    );
    let e = it
        .run_string(
            "v",
            "atom_style sph\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\ncreate_atoms 1 single 0.5 0.5 0.5\nvariable q equal 2\nset atom 1 sph/cv v_q\n",
        )
        .expect_err("equal-style variable rejected");
    assert!(
        e.to_string()
            .contains("Variable v_q for set command is invalid style"),
        "{e}"
    );
}

/// fcc with orient x [110] y [-110] z [001] and origin; metal units; gaussian velocities.
#[test]
fn lattice_orient_origin() {
    same_as_lmp("o1");
}

/// custom lattice (a1 a2 a3, basis, spacing) in lj units.
#[test]
fn lattice_custom_spacing() {
    same_as_lmp("o2");
}

/// hcp then diamond in one box; displace move with an equal-style variable; velocity create,
/// scale and zero angular (real units: tfactor = mvv2e/(dof·boltz)).
#[test]
fn hcp_diamond_scale_zero_angular() {
    same_as_lmp("o3");
}

/// 2D sq2; group id a:b:c; set image with NULL, set x/y; velocity ramp sum yes.
#[test]
fn sq2_set_image_ramp() {
    same_as_lmp("o4");
}

/// delete_atoms on a molecular system: compress ignored (warning), `bond yes` removes the bonds
/// of deleted atoms ("Deleted 2 bonds, new total = 1"); without it the dangling bond stays.
#[test]
fn delete_atoms_bonds() {
    let s = same_as_lmp("delete_b1");
    has(&s, "Deleted 2 atoms, new total = 10");
    has(&s, "Deleted 2 bonds, new total = 1");
    same_as_lmp("delete_b2");
}

/// create_atoms random ×2 and delete_atoms overlap (group pairs, then all-all with compress
/// no): lmp deletes 1141 then 841 atoms.
#[test]
fn delete_atoms_overlap_random() {
    let s = same_as_lmp("overlap");
    has(&s, "Deleted 1141 atoms, new total = 2359");
    has(&s, "Deleted 841 atoms, new total = 1518");
}

/// Rows of a data file's Velocities section: (id, vx, vy, vz).
fn velocities(data: &str) -> Vec<(i64, [f64; 3])> {
    let mut rows = Vec::new();
    let mut inside = false;
    for l in data.lines() {
        let t = l.trim();
        if t == "Velocities" {
            inside = true;
            continue;
        }
        if inside {
            if t.is_empty() {
                if rows.is_empty() {
                    continue;
                }
                break;
            }
            let w: Vec<&str> = t.split_whitespace().collect();
            let id: i64 = w[0].parse().unwrap();
            let v = [1, 2, 3].map(|k| w[k].parse::<f64>().unwrap());
            rows.push((id, v));
        }
    }
    rows
}

/// `velocity zero angular` on two atoms and on three collinear atoms (a singular inertia
/// tensor): lmp diagonalises it and removes the rotation about the other two axes. The
/// eigen-solver differs from lmp's, so the velocities agree to round-off, not bit for bit.
#[test]
fn zero_angular_singular_inertia() {
    let (screen, data) = run("zero_angular_pair");
    let got = velocities(&data);
    let want = velocities(&golden("zero_angular_pair"));
    assert_eq!(got.len(), 4, "{screen}\n{data}");
    assert_eq!(got.len(), want.len());
    for ((gi, gv), (wi, wv)) in got.iter().zip(&want) {
        assert_eq!(gi, wi);
        for d in 0..3 {
            assert!(
                (gv[d] - wv[d]).abs() < 1e-13,
                "atom {gi} v[{d}]: dmp {} lmp {}",
                gv[d],
                wv[d]
            );
        }
    }
    // and the velocities did change: the pair's own angular momentum is gone
    assert!((got[0].1[0] - 0.3).abs() > 0.05, "{:?}", got[0]);
}

/// A small region in a 4000^3 fcc lattice box: only the region's bounding box is scanned,
/// and the atoms (IDs, order, positions) are exactly lmp's.
#[test]
fn create_atoms_small_region_in_huge_box() {
    let t = std::time::Instant::now();
    let s = same_as_lmp("region_small_big_box");
    let secs = t.elapsed().as_secs_f64();
    assert!(secs < 5.0, "took {secs:.1} s: the whole box was scanned?");
    assert!(s.contains("Created "), "{s}");
}
