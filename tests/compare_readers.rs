//! The LAMMPS log and dump readers on real LAMMPS 22Jul2025 outputs (tests/data/lammps-outputs/,
//! made by its make-outputs script), and on truncated/corrupt variants made here.

use std::path::PathBuf;

use dmp::compare::dumpread::{
    is_dump_file, parse_dump, pattern_files, read_dump, read_dump_pattern,
};
use dmp::compare::logread::{parse_log, read_log, LineStyle};

fn data(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/lammps-outputs")
        .join(p)
}

fn text(p: &str) -> String {
    std::fs::read_to_string(data(p)).expect("test data present")
}

#[test]
fn log_all_runs_and_styles() {
    let log = read_log(data("lj_runs/log.lammps")).unwrap();
    assert_eq!(log.version.as_deref(), Some("22 Jul 2025 - Update 4"));
    assert_eq!(log.program.as_deref(), Some("LAMMPS"));
    assert_eq!(log.total_wall_time, Some(0.0));
    assert!(log.error.is_none());
    use LineStyle::*;
    let styles: Vec<LineStyle> = log.runs.iter().map(|r| r.style).collect();
    assert_eq!(styles, [One, One, Multi, Yaml, Multi, Yaml, One, One, One]);
    let steps: Vec<Vec<i64>> = log.runs.iter().map(|r| r.steps().unwrap()).collect();
    assert_eq!(
        steps,
        vec![
            vec![0, 10, 20],
            vec![20, 30, 40],
            vec![40, 50, 60],
            vec![60, 70, 80],
            vec![80, 90],
            vec![90, 100],
            vec![100, 105, 110],
            vec![110, 115, 120],
            vec![120],
        ]
    );
    // default style one
    assert_eq!(
        log.runs[0].columns,
        ["Step", "Temp", "E_pair", "E_mol", "TotEng", "Press"]
    );
    // custom with computes, variables, cpu, thermo_modify format float %20.15g
    let r2 = &log.runs[1];
    assert_eq!(
        r2.columns,
        ["Step", "Time", "Temp", "PotEng", "KinEng", "TotEng", "Press", "c_myke", "v_e", "CPU"]
    );
    // the same step ends run 1 and starts run 2; run 2 prints more digits
    let t1 = log.runs[0].value("Temp", 20).unwrap();
    let t2 = r2.value("Temp", 20).unwrap();
    assert!((t1 - t2).abs() < 1e-7 * t2.abs(), "{t1} vs {t2}");
    assert_eq!(log.runs[0].value("Temp", 0), Some(3.0));
    // v_e = etotal*atoms is not normalised, TotEng is (lj): v_e = 108 TotEng
    let (e, v) = (
        r2.value("TotEng", 30).unwrap(),
        r2.value("v_e", 30).unwrap(),
    );
    assert!((v - 108.0 * e).abs() < 1e-9 * v.abs());
    // multi: Step and CPU first, then the Key = value names
    assert_eq!(
        log.runs[2].columns[..4],
        ["Step", "CPU", "TotEng", "KinEng"]
    );
    assert_eq!(log.runs[2].columns.len(), 14);
    assert_eq!(
        log.runs[4].columns,
        ["Step", "CPU", "Temp", "PotEng", "Press"]
    );
    // yaml
    assert_eq!(
        log.runs[5].columns,
        ["Step", "Temp", "PotEng", "Press", "Volume"]
    );
    assert!((log.runs[5].value("Volume", 90).unwrap() - 127.931769722814).abs() < 1e-9);
    // int format %8d, float %.10g; pre no / post no / run 0
    assert_eq!(log.runs[6].columns, ["Step", "Atoms", "Temp", "TotEng"]);
    assert_eq!(log.runs[6].value("Atoms", 105), Some(108.0));
    let lt: Vec<(u64, u64, u64)> = log
        .runs
        .iter()
        .map(|r| r.loop_time.map(|l| (l.procs, l.steps, l.atoms)).unwrap())
        .collect();
    assert_eq!(lt[0], (1, 20, 108));
    assert_eq!(lt[4], (1, 10, 108));
    assert_eq!(lt[8], (1, 0, 108));
    assert!(log.runs.iter().all(|r| r.loop_time.unwrap().seconds >= 0.0));
    assert!(log
        .warnings
        .iter()
        .any(|(_, w)| w.contains("New thermo_style command")));
    assert_eq!(log.n_rows(), 23);
}

#[test]
fn echo_log_and_screen_capture_read_the_same_thermo() {
    let plain = read_log(data("lj_runs/log.lammps")).unwrap();
    let screen = read_log(data("lj_runs/screen.txt")).unwrap();
    let echo = read_log(data("lj_runs/log.echo.lammps")).unwrap();
    for other in [&screen, &echo] {
        assert_eq!(plain.runs.len(), other.runs.len());
        for (a, b) in plain.runs.iter().zip(&other.runs) {
            assert_eq!(a.columns, b.columns);
            assert_eq!(a.rows.len(), b.rows.len());
            let skip = a.col("CPU");
            for (ra, rb) in a.rows.iter().zip(&b.rows) {
                for k in 0..ra.len() {
                    if Some(k) != skip {
                        assert_eq!(ra[k], rb[k], "column {}", a.columns[k]);
                    }
                }
            }
        }
    }
    let sph = read_log(data("sph2d/log.lammps")).unwrap();
    let sph_echo = read_log(data("sph2d/log.echo.lammps")).unwrap();
    assert_eq!(sph.runs[0].rows, sph_echo.runs[0].rows);
    assert_eq!(
        sph.runs[0].columns,
        ["Step", "Temp", "KinEng", "c_ke", "c_sumrho", "c_esum", "v_etot", "Press"]
    );
    assert_eq!(sph.runs[0].value("c_sumrho", 0), Some(100.0));
}

#[test]
fn warnings_and_prints_interleaved_with_thermo() {
    let log = read_log(data("lost/log.lammps")).unwrap();
    assert_eq!(log.runs.len(), 1);
    let r = &log.runs[0];
    assert_eq!(r.steps().unwrap(), [0, 5, 10, 15, 20]);
    assert_eq!(r.loop_time.unwrap().atoms, 43);
    assert!(log
        .warnings
        .iter()
        .any(|(_, w)| w.starts_with("WARNING: Lost atoms")));
}

#[test]
fn truncated_and_corrupt_logs_are_errors_with_line_numbers() {
    let t = text("lj_runs/log.lammps");
    let lines: Vec<&str> = t.lines().collect();
    // cut inside the first thermo block (header at line 47, rows 48..50)
    let cut = lines[..49].join("\n");
    let e = parse_log(&cut, "cut.log").unwrap_err();
    assert!(e.msg.contains("Loop time"), "{e}");
    assert!(e.to_string().starts_with("cut.log:"), "{e}");
    // cut in the middle of a row
    let mid = format!("{}\n{}", lines[..48].join("\n"), &lines[48][..20]);
    let e = parse_log(&mid, "mid.log").unwrap_err();
    assert_eq!(e.line, 49, "{e}");
    assert!(e.msg.contains("values, expected 6"), "{e}");
    // a corrupt number
    let bad = t.replacen("2.1290026 ", "2.12x90026 ", 1);
    let e = parse_log(&bad, "bad.log").unwrap_err();
    assert!(
        e.msg.contains("Temp") && e.msg.contains("expected a number"),
        "{e}"
    );
    // yaml row cut short
    let y = t.replacen(
        "  - [70, 1.54063163949402, 2.28954979758139,",
        "  - [70, 1.54063163949402",
        1,
    );
    let e = parse_log(&y, "y.log").unwrap_err();
    assert!(e.msg.contains("yaml"), "{e}");
    // a log that stops on an ERROR is not an error to read: the run is kept, unfinished
    let err = format!(
        "{}\nERROR: Lost atoms: original 108 current 107 (src/thermo.cpp:1)\n",
        lines[..49].join("\n")
    );
    let log = parse_log(&err, "err.log").unwrap();
    assert!(log.error.as_ref().unwrap().1.contains("Lost atoms"));
    assert!(log.runs[0].loop_time.is_none());
    assert_eq!(log.runs[0].rows.len(), 2);
    // every prefix of every log: Ok or Err, never a panic
    for f in [
        "lj_runs/log.lammps",
        "lost/log.lammps",
        "sph2d/log.echo.lammps",
    ] {
        let t = text(f);
        for n in (0..t.len()).step_by(97) {
            let mut k = n;
            while !t.is_char_boundary(k) {
                k -= 1;
            }
            let _ = parse_log(&t[..k], "prefix");
        }
    }
    assert!(read_log(data("no/such.log"))
        .unwrap_err()
        .msg
        .contains("cannot read"));
}

#[test]
fn dump_custom_pattern_atom_and_gzip() {
    // one file per step, numeric order (0, 10, …, 100 — not 0, 10, 100, 20)
    let files = pattern_files(data("lj_runs/dump.lj.*.txt")).unwrap();
    assert_eq!(files.len(), 11);
    let snaps = read_dump_pattern(data("lj_runs/dump.lj.*.txt")).unwrap();
    let steps: Vec<i64> = snaps.iter().map(|s| s.step).collect();
    assert_eq!(steps, (0..=100).step_by(10).collect::<Vec<i64>>());
    let s0 = &snaps[0];
    assert_eq!(s0.natoms, 108);
    assert_eq!(s0.columns, ["id", "type", "x", "y", "z", "vx", "vy", "vz"]);
    assert_eq!(s0.bbox.boundary, ["pp", "pp", "pp"]);
    assert!((s0.bbox.hi[0] - 5.038788574147522).abs() < 1e-15);
    assert!(s0.bbox.tilt.is_none());
    // %.17g values round-trip exactly; lookup by id
    assert_eq!(s0.value(1, "vx"), Some(-0.20334531053749338));
    let idx = s0.id_index().unwrap();
    assert_eq!(idx.len(), 108);
    assert_eq!(s0.rows[idx[&108]][0], 108.0);
    // dump atom: scaled coordinates, several snapshots in one file, unsorted
    let atom = read_dump(data("lj_runs/dump.atom.txt")).unwrap();
    assert_eq!(
        atom.iter().map(|s| s.step).collect::<Vec<_>>(),
        [0, 20, 40, 60, 80, 100, 120]
    );
    assert_eq!(atom[0].columns, ["id", "type", "xs", "ys", "zs"]);
    assert!(atom
        .iter()
        .all(|s| s.rows.len() == 108 && s.id_index().is_ok()));
    // gzip, written over runs with pre no / run 0
    let gz = read_dump(data("lj_runs/dump.lj.gz")).unwrap();
    assert_eq!(
        gz.iter().map(|s| s.step).collect::<Vec<_>>(),
        [100, 105, 110, 115, 120]
    );
    assert!(is_dump_file(data("lj_runs/dump.lj.gz")));
    assert!(!is_dump_file(data("lj_runs/log.lammps")));
    // the gz dump's positions agree with the %.17g one at step 100 to the %g digits
    let d100 = &snaps[10];
    let x_gz = gz[0].value(5, "x").unwrap();
    let x_full = d100.value(5, "x").unwrap();
    assert!((x_gz - x_full).abs() <= 1e-5 * x_full.abs().max(1.0));
    let sph = read_dump(data("sph2d/dump.sph.gz")).unwrap();
    assert_eq!(sph.len(), 3);
    assert_eq!(sph[0].bbox.lo[2], -0.5);
}

#[test]
fn dump_triclinic_box() {
    let t = read_dump(data("tri/dump.tri.txt")).unwrap();
    assert_eq!(t.len(), 3);
    assert_eq!(t[0].bbox.tilt, Some([0.5, 0.25, 0.1]));
    assert_eq!(t[0].bbox.hi, [4.75, 4.1, 4.0]);
    assert_eq!(
        t[0].columns,
        ["id", "type", "x", "y", "z", "xs", "ys", "zs"]
    );
    assert_eq!(t[2].step, 10);
}

#[test]
fn truncated_and_corrupt_dumps_are_errors() {
    let t = text("lj_runs/dump.lj.0.txt");
    let lines: Vec<&str> = t.lines().collect();
    let e = parse_dump(&lines[..50].join("\n"), "d.txt").unwrap_err();
    assert!(e.msg.contains("truncated"), "{e}");
    assert_eq!(e.line, 51);
    let e = parse_dump(
        &t.replacen("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ATOM", 1),
        "d.txt",
    )
    .unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    let e = parse_dump(
        &t.replacen(
            "ITEM: BOX BOUNDS pp pp pp\n0.0000000000000000e+00 ",
            "ITEM: BOX BOUNDS pp pp pp\n",
            1,
        ),
        "d.txt",
    )
    .unwrap_err();
    assert!(e.msg.contains("box bounds"), "{e}");
    let e = parse_dump(&t.replacen("\n2 1 ", "\n2 1 x", 1), "d.txt").unwrap_err();
    assert!(e.msg.contains("expected a number"), "{e}");
    assert!(parse_dump("", "empty").is_err());
    // every prefix: Ok or Err, never a panic
    for n in (0..t.len()).step_by(53) {
        let _ = parse_dump(&t[..n], "prefix");
    }
    // truncated gzip
    let dir = tempfile::tempdir().unwrap();
    let raw = std::fs::read(data("lj_runs/dump.lj.gz")).unwrap();
    let p = dir.path().join("cut.gz");
    std::fs::write(&p, &raw[..raw.len() / 2]).unwrap();
    let e = read_dump(&p).unwrap_err();
    assert!(
        e.msg.contains("gzip") || e.msg.contains("truncated") || e.msg.contains("ends early"),
        "{e}"
    );
    let p2 = dir.path().join("junk.gz");
    std::fs::write(&p2, b"not gzip at all").unwrap();
    assert!(read_dump(&p2).unwrap_err().msg.contains("gzip"));
    assert!(pattern_files(dir.path().join("none.*.txt")).is_err());
}

/// Two one-snapshot dumps of three atoms; `x1`/`y1`/`xs1` are atom 1's values in the second.
fn wrap_dumps(bounds: &str, x1: &str, y1: &str, xs1: &str) -> (String, String) {
    let head = |b: &str| {
        format!(
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS {b}\n\
             -1.0 3.0\n0.0 2.0\n-0.5 0.5\nITEM: ATOMS id x y z xs xu\n"
        )
    };
    let a = format!(
        "{}1 -1.0 2.0e-17 0.0 0.0 -1.0\n2 0.5 1.0 0.1 0.375 0.5\n3 2.5 1.5 -0.1 0.875 2.5\n",
        head(bounds)
    );
    let b = format!(
        "{}1 {x1} {y1} 0.0 {xs1} -1.0\n2 0.5 1.0 0.1 0.375 0.5\n3 2.5 1.5 -0.1 0.875 2.5\n",
        head(bounds)
    );
    (a, b)
}

fn failing_columns(a: &str, b: &str) -> Vec<String> {
    use dmp::compare::diff::{compare_dumps, Report, Tolerance};
    let sa = parse_dump(a, "a").unwrap();
    let sb = parse_dump(b, "b").unwrap();
    let tol = Tolerance::default();
    let mut rep = Report::new("per-step", tol, "A", "B");
    compare_dumps("d", &sa, &sb, &tol, false, &mut rep);
    assert!(rep.problems.is_empty(), "{:?}", rep.problems);
    rep.columns
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.column.clone())
        .collect()
}

#[test]
fn periodic_coordinates_compare_by_minimum_image() {
    // atom 1 on the x = lo face, written as x = hi (and xs = 1) by the other engine; y ≈ 0
    // written as y ≈ 2 (ly = 2): no difference in periodic dimensions
    let (a, b) = wrap_dumps("pp pp pp", "3.0", "1.99999999999999999", "1.0");
    assert_eq!(failing_columns(&a, &b), Vec::<String>::new());
    // a real difference is still one (minimum image of 0.5 is 0.5)
    let (a, b) = wrap_dumps("pp pp pp", "2.5", "2.0", "0.5");
    assert_eq!(failing_columns(&a, &b), ["x", "xs"]);
    // non-periodic x (ff) and y (fm): a full-box difference stays one
    let (a, b) = wrap_dumps("ff fm pp", "3.0", "2.0", "1.0");
    assert_eq!(failing_columns(&a, &b), ["x", "y", "xs"]);
    // an unwrapped column is never folded
    let (a, _) = wrap_dumps("pp pp pp", "-1.0", "0.0", "0.0");
    let b = a.replace(
        "\n1 -1.0 2.0e-17 0.0 0.0 -1.0\n",
        "\n1 -1.0 2.0e-17 0.0 0.0 3.0\n",
    );
    assert_eq!(failing_columns(&a, &b), ["xu"]);
}

#[test]
fn periodic_length_of_columns() {
    use dmp::compare::diff::periodic_length;
    let (a, _) = wrap_dumps("pp ff pp", "0", "0", "0");
    let s = &parse_dump(&a, "a").unwrap()[0];
    assert_eq!(periodic_length(s, "x"), Some(4.0));
    assert_eq!(periodic_length(s, "y"), None);
    assert_eq!(periodic_length(s, "z"), Some(1.0));
    assert_eq!(periodic_length(s, "xs"), Some(1.0));
    assert_eq!(periodic_length(s, "ys"), None);
    assert_eq!(periodic_length(s, "xu"), None);
    assert_eq!(periodic_length(s, "vx"), None);
}

/// dmp's banner names dmp, its engine and threads on the line before the `LAMMPS (…)` line;
/// the reader still finds the version, every run and the loop line, and knows the log is dmp's.
#[test]
fn dmp_log_banner_is_read() {
    let dir = std::env::temp_dir().join(format!("dmp-banner-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let deck = dir.join("in.lj");
    std::fs::write(
        &deck,
        "units lj\nlattice fcc 0.8442\nregion b block 0 3 0 3 0 3\ncreate_box 1 b\n\
         create_atoms 1 box\nmass 1 1.0\nvelocity all create 1.0 87287\n\
         pair_style soft 1.12\npair_coeff * * 1.0\nfix 1 all nve\nthermo 10\nrun 20\n",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["-in", "in.lj", "-sf", "opt"])
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let screen = String::from_utf8_lossy(&out.stdout);
    let first: Vec<&str> = screen.lines().take(2).collect();
    assert_eq!(
        first,
        [
            &format!(
                "dmp {}, -sf opt engine (opt loops where a style has one), 2 threads: not LAMMPS; the deck language and log format of",
                env!("CARGO_PKG_VERSION")
            )[..],
            "LAMMPS (22 Jul 2025 - Update 4)"
        ]
    );
    for text in [
        screen.to_string(),
        std::fs::read_to_string(dir.join("log.lammps")).unwrap(),
    ] {
        let log = parse_log(&text, "dmp").unwrap();
        assert_eq!(log.version.as_deref(), Some("22 Jul 2025 - Update 4"));
        assert_eq!(
            log.program,
            Some(format!("dmp {}", env!("CARGO_PKG_VERSION")))
        );
        assert_eq!(log.runs.len(), 1);
        assert_eq!(log.runs[0].steps().unwrap(), vec![0, 10, 20]);
        assert!(log.runs[0].loop_time.is_some());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
