//! Thermo output, dumps, computes and group functions against the real LAMMPS (22 Jul 2025).
//!
//! The decks are in tests/decks/output/*.in; what lmp printed and wrote for them is in
//! tests/decks/output/lmp/<deck>/ (thermo blocks from log.lammps, and the dump files), made with
//! `lmp -in <deck>.in -var dir <tmp>`. The decks have no pair forces so the trajectories are
//! exact, and the native outputs must agree byte for byte (except the multi-line CPU time).

use dmp::input::Interpreter;
use dmp::output::{Output, SharedBuf};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run a deck natively with `-var dir <tmp>`; returns the screen/log text.
fn run_deck(deck: &str, dir: &Path) -> String {
    let buf = SharedBuf::default();
    {
        dmp::output::set_allow_write_anywhere(true); // decks write to temp folders
        let mut it = Interpreter::new(dmp::engine::new_engine(), Output::capture(buf.clone()));
        it.set_command_line_var("dir", vec![dir.display().to_string()]);
        let path = root().join("tests/decks/output").join(format!("{deck}.in"));
        match it.run_file(path.to_str().unwrap()) {
            Ok(()) => it.finish(),
            Err(e) => panic!("deck {deck} failed: {e}"),
        }
    }
    buf.text()
}

fn run_text(text: &str) -> Result<String, String> {
    let buf = SharedBuf::default();
    let r = {
        dmp::output::set_allow_write_anywhere(true); // decks write to temp folders
        let mut it = Interpreter::new(dmp::engine::new_engine(), Output::capture(buf.clone()));
        let r = it.run_string("t", text);
        if r.is_ok() {
            it.finish();
        }
        r
    };
    match r {
        Ok(()) => Ok(buf.text()),
        Err(e) => Err(format!("{e}")),
    }
}

/// The thermo blocks of a log (header through the line before "Loop time"), warnings dropped,
/// with the CPU time of multi-line headers masked.
fn thermo_blocks(log: &str) -> String {
    let mut out = String::new();
    let mut on = false;
    for l in log.lines() {
        let t = l.trim_start();
        if t.starts_with("Step ") || l == "---" || l.starts_with("------------ Step") {
            on = true;
        }
        if l.starts_with("Loop time") {
            on = false;
        }
        if on && !l.starts_with("WARNING") {
            let l = match l.find("CPU = ") {
                Some(p) if l.starts_with("------------ Step") => format!("{}CPU = <t>", &l[..p]),
                _ => l.to_string(),
            };
            out.push_str(&l);
            out.push('\n');
        }
    }
    out
}

fn expected(deck: &str, file: &str) -> String {
    std::fs::read_to_string(root().join("tests/decks/output/lmp").join(deck).join(file)).unwrap()
}

fn check_deck(deck: &str) {
    let dir = tempfile::tempdir().unwrap();
    let log = run_deck(deck, dir.path());
    let want = thermo_blocks(&expected(deck, "thermo.txt"));
    let got = thermo_blocks(&log);
    assert_eq!(got, want, "thermo output of {deck}");
    let lmpdir = root().join("tests/decks/output/lmp").join(deck);
    for e in std::fs::read_dir(&lmpdir).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if name == "thermo.txt" {
            continue;
        }
        let got = std::fs::read_to_string(dir.path().join(&name))
            .unwrap_or_else(|_| panic!("{deck}: {name} not written"));
        assert_eq!(got, expected(deck, &name), "{deck}: file {name}");
    }
}

/// thermo one/custom/multi/yaml, norm yes/no, thermo_modify format, compute ke/reduce/
/// reduce/region/property/atom/com/count/type/temp/pressure/ke/atom/sph/*/atom, group functions
/// with and without regions, dump custom (sort id) and dump atom.
#[test]
fn thermo_computes_group_functions_and_dumps_match_lmp_lj() {
    check_deck("thermo_lj");
}

/// si units: thermo one without normalisation; dump_modify pad/sort/format float/thresh/colname/
/// first, scale no/image yes/units/time, element/sort -N/every/format N/format int; write_dump.
#[test]
fn dump_modify_options_match_lmp_si() {
    check_deck("dump_si");
}

const BOX: &str = "units lj\ndimension 2\natom_style sph\nlattice sq 1.0\nregion box block 0 4 0 3 -0.5 0.5\ncreate_box 2 box\ncreate_atoms 1 box\nmass * 1.0\n";

#[test]
fn one_line_header_and_first_line_layout() {
    // lmp: "   Step          Temp          E_pair         E_mol          TotEng         Press     "
    //      "         0   0              0              0              0              0            "
    let out = run_text(&format!("{BOX}run 0\n")).unwrap();
    let b = thermo_blocks(&out);
    let mut l = b.lines();
    assert_eq!(
        l.next().unwrap(),
        "   Step          Temp          E_pair         E_mol          TotEng         Press     "
    );
    assert_eq!(
        l.next().unwrap(),
        "         0   0              0              0              0              0            "
    );
}

#[test]
fn keyword_in_variable_before_box_is_an_error() {
    let e = run_text("variable a equal temp\nprint ${a}\n").unwrap_err();
    assert!(
        e.contains("Variable evaluation before simulation box is defined"),
        "{e}"
    );
}

#[test]
fn thermo_keyword_needs_thermo_temperature() {
    // lmp: ERROR: Thermo keyword ke in variable requires thermo to use/init temperature
    let e = run_text(&format!(
        "{BOX}thermo_style custom step\nvariable k equal ke\nthermo_style custom step v_k\nrun 0\n"
    ))
    .unwrap_err();
    assert!(
        e.contains("Thermo keyword ke in variable requires thermo to use/init temperature"),
        "{e}"
    );
}

#[test]
fn compute_and_thermo_errors_name_the_word() {
    let e = run_text(&format!("{BOX}compute r all reduce sum v_nope\n")).unwrap_err();
    assert!(
        e.contains("Variable name nope for compute reduce does not exist"),
        "{e}"
    );
    let e = run_text(&format!("{BOX}compute p all property/atom vest\n")).unwrap_err();
    assert!(e.contains("vest"), "{e}");
    let e = run_text(&format!("{BOX}compute t all sph/t/atom extra\n")).unwrap_err();
    assert!(e.contains("sph/t/atom"), "{e}");
    let e = run_text(&format!("{BOX}thermo_style custom step c_nope\n")).unwrap_err();
    assert!(e.contains("c_nope") || e.contains("nope"), "{e}");
    let e = run_text(&format!("{BOX}thermo_modify lost sometimes\n")).unwrap_err();
    assert!(
        e.contains("Unknown thermo_modify lost argument: sometimes"),
        "{e}"
    );
    let e = run_text(&format!("{BOX}compute a all ke\ncompute a all ke\n")).unwrap_err();
    assert!(e.contains("Reuse of compute ID 'a'"), "{e}");
}

#[test]
fn old_meso_compute_names_are_accepted() {
    let out = run_text(&format!(
        "{BOX}compute r all meso/rho/atom\ncompute e all meso/e/atom\ncompute t all meso/t/atom\ncompute s all reduce sum c_r c_e c_t\nthermo_style custom step c_s[1] c_s[2] c_s[3]\nrun 0\n"
    ))
    .unwrap();
    assert!(thermo_blocks(&out).contains("c_s[1]"));
}

#[test]
fn gzip_dump_is_readable_and_complete() {
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("d.gz");
    run_text(&format!(
        "{BOX}dump 1 all custom 1 {} id x y\nrun 2\n",
        f.display()
    ))
    .unwrap();
    let mut s = String::new();
    flate2::read::MultiGzDecoder::new(std::fs::File::open(&f).unwrap())
        .read_to_string(&mut s)
        .unwrap();
    assert_eq!(s.matches("ITEM: TIMESTEP").count(), 3);
    assert!(
        s.starts_with("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n12\nITEM: BOX BOUNDS pp pp pp\n")
    );
}

#[test]
fn group_functions_on_a_small_lattice() {
    // lmp (same deck) prints "G 12 12 1.5 2 6" (region left holds the x = 0 and x = 1 columns)
    let out = run_text(&format!(
        "{BOX}region left block 0 1.5 INF INF INF INF\nvariable a equal count(all)\nvariable b equal mass(all)\nvariable c equal xcm(all,x)\nvariable d equal bound(all,ymax)\nvariable e equal count(all,left)\nprint \"G $a $b $c $d $e\"\n"
    ))
    .unwrap();
    assert!(out.contains("G 12 12 1.5 2 6"), "{out}");
}

/// 3D shrink-wrapped box: thermo_modify temp/press/colname/format float|int|N|line|none,
/// line multi/yaml, norm no; compute temp with extra/dof, compute pressure (temp-ID, NULL
/// virial, ke), enthalpy/density/box/pressure-tensor keywords, run start/stop (elaplong).
#[test]
fn thermo_modify_options_match_lmp() {
    check_deck("thermo_modify");
}

/// Dump timing: multiples of N, at setup, `first yes` (lmp writes 5 7 14), never twice for one
/// step across runs, undump, `*` files with pad and `every`; thermo every N and last step.
#[test]
fn dump_and_thermo_timing_match_lmp() {
    check_deck("dump_timing");
}
