//! Restart files: continuing a run through `write_restart` / `read_restart` gives the thermo
//! and dumps of LAMMPS doing the same (rtol 1e-10), in every combination of writer and reader
//! (dmp→dmp, lmp→dmp always, from the committed lmp-written files; dmp→lmp and lmp→lmp when
//! DMP_LMP names the lmp binary); the SIGTERM checkpoint; clear one-line errors for bad
//! files (golden files in tests/data/restart/); restart2data against lmp -restart2data.

use dmp::compare::diff::{compare_dumps, compare_logs, Report, Tolerance};
use dmp::compare::{dumpread, logread};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}
fn dmp() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_dmp"))
}
fn lmp() -> Option<PathBuf> {
    std::env::var_os("DMP_LMP").map(PathBuf::from)
}

fn temp(label: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-restart-{}-{label}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn run(program: &Path, dir: &Path, deck: &str, log: &str, vars: &[(&str, &str)]) -> Output {
    let mut c = Command::new(program);
    c.current_dir(dir)
        .arg("-in")
        .arg(root().join("tests/decks/restart").join(deck))
        .args(["-log", log, "-screen", "none"])
        .env("OMP_NUM_THREADS", "1");
    for (n, v) in vars {
        c.args(["-var", n, v]);
    }
    c.output().expect("start engine")
}

fn ok(o: &Output, what: &str, dir: &Path, log: &str) {
    let tail = std::fs::read_to_string(dir.join(log)).unwrap_or_default();
    assert!(
        o.status.success(),
        "{what} failed: {}{}\n--- log ---\n{tail}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The run's log (and the reference's dumps) against the committed lmp output.
fn check(dir: &Path, log: &str, refdir: &Path, reflog: &str, dumps: bool, what: &str) {
    let tol = Tolerance::default();
    let mut rep = Report::new("per-step", tol, what, "reference lmp");
    let a = logread::read_log(dir.join(log)).expect("run log");
    let b = logread::read_log(refdir.join(reflog)).expect("reference log");
    assert!(b.n_rows() > 1, "reference has no thermo");
    compare_logs(&a, &b, &tol, None, &mut rep);
    if dumps {
        for e in std::fs::read_dir(refdir).expect("reference dir").flatten() {
            let n = e.file_name().to_string_lossy().to_string();
            if n.starts_with("dump.") {
                let sa = dumpread::read_dump(dir.join(&n))
                    .unwrap_or_else(|e| panic!("{what}: dump {n}: {e}"));
                let sb = dumpread::read_dump(refdir.join(&n)).expect("reference dump");
                compare_dumps(&n, &sa, &sb, &tol, false, &mut rep);
            }
        }
    }
    rep.finish();
    assert!(rep.pass, "{what} differs from LAMMPS:\n{}", rep.render());
}

/// Run part A with `writer` and part B with `reader` in one folder; B's restart file is
/// `rfile` as the deck finds it (or the committed lmp file when `writer` is None).
fn combo(deck: &str, writer: Option<&Path>, reader: &Path, label: &str) {
    let dir = temp(&format!("{deck}-{label}"));
    let refdir = root().join("reference/restart").join(deck);
    let mut vars = Vec::new();
    match writer {
        Some(w) => {
            let o = run(w, &dir, &format!("{deck}_a.in"), "la.log", &[]);
            ok(&o, &format!("{deck} part A ({label})"), &dir, "la.log");
            check(
                &dir,
                "la.log",
                &refdir,
                "la.log",
                false,
                &format!("{deck} A ({label})"),
            );
        }
        None => {
            std::fs::copy(refdir.join("lmp.restart"), dir.join("lmp.restart")).expect("copy");
            vars.push(("rfile", "lmp.restart"));
        }
    }
    let o = run(reader, &dir, &format!("{deck}_b.in"), "lb.log", &vars);
    ok(&o, &format!("{deck} part B ({label})"), &dir, "lb.log");
    // the fix state taken back and left unused, said as lmp says it
    let got = fix_info_lines(&dir.join("lb.log"));
    assert_eq!(
        got,
        fix_info_lines(&refdir.join("lb.log")),
        "{deck} B ({label}): restart fix info messages"
    );
    check(
        &dir,
        "lb.log",
        &refdir,
        "lb.log",
        true,
        &format!("{deck} B ({label})"),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The lines about fix state from a restart file (Modify::add_fix and Modify::init).
fn fix_info_lines(log: &Path) -> Vec<String> {
    std::fs::read_to_string(log)
        .unwrap_or_default()
        .lines()
        .filter(|l| {
            l.starts_with("Resetting ")
                || l.starts_with("  fix style: ")
                || l.starts_with("Unused restart file ")
                || l.starts_with("All restart file ")
        })
        .map(String::from)
        .collect()
}

fn all_combos(deck: &str) {
    combo(deck, Some(&dmp()), &dmp(), "dmp-dmp");
    combo(deck, None, &dmp(), "lmpfile-dmp");
    if let Some(l) = lmp() {
        combo(deck, Some(&l), &dmp(), "lmp-dmp");
        combo(deck, Some(&dmp()), &l, "dmp-lmp");
        combo(deck, Some(&l), &l, "lmp-lmp");
    }
}

#[test]
fn sph_walls_continues_as_lammps() {
    all_combos("walls");
}

#[test]
fn bonded_block_continues_as_lammps() {
    all_combos("block");
}

#[test]
fn periodic_2d_continues_as_lammps() {
    all_combos("periodic2d");
}

/// atom_style bond: lj/cut (shifted, a mixed pair with its own cutoff) and harmonic bonds
/// come back from the file in both programs (part B gives neither again); `restart 10`
/// then `restart 0` writes no file.
#[test]
fn bond_style_block_continues_as_lammps() {
    all_combos("chain");
    let dir = temp("restart0");
    let o = run(&dmp(), &dir, "chain_a.in", "la.log", &[]);
    ok(&o, "chain A", &dir, "la.log");
    let written: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".restart"))
        .collect();
    assert_eq!(
        written,
        ["chain.restart"],
        "restart 0 leaves only write_restart's file"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// atom_style atomic, 2-D, fixed in x: the morse coefficients, two masses and a group come
/// back from the file.
#[test]
fn atomic_2d_continues_as_lammps() {
    all_combos("atomic");
}

/// fix move, spring/self, store/state and temp/berendsen continue from the state the file
/// stores; temp/rescale's is reported unused.
#[test]
fn fix_state_continues_as_lammps() {
    all_combos("fixstate");
    let lines = fix_info_lines(&root().join("reference/restart/fixstate/lb.log"));
    assert_eq!(lines.len(), 13, "{lines:?}");
}

#[test]
fn restart_schedule_writes_the_files_lammps_writes() {
    let dir = temp("schedule");
    let o = run(&dmp(), &dir, "walls_a.in", "la.log", &[]);
    ok(&o, "walls A", &dir, "la.log");
    let lmp_file = root().join("reference/restart/walls/lmp.restart");
    let natoms = dmp::engine::setup::restart::load(lmp_file.to_str().unwrap())
        .unwrap()
        .atoms
        .len();
    for f in ["walls.25.restart", "walls.50.restart", "walls.60.restart"] {
        let r = dmp::engine::setup::restart::load(dir.join(f).to_str().unwrap())
            .unwrap_or_else(|e| panic!("{f}: {e}"));
        let step: i64 = f.split('.').nth(1).unwrap().parse().unwrap();
        assert_eq!(r.ntimestep, step, "{f}");
        assert_eq!(r.atoms.len(), natoms, "{f}");
        assert_eq!(r.groups[1].as_deref(), Some("water"));
    }
    let o = run(&dmp(), &dir, "periodic2d_a.in", "p.log", &[]);
    ok(&o, "periodic2d A", &dir, "p.log");
    let a = dmp::engine::setup::restart::load(dir.join("p2d.a.restart").to_str().unwrap()).unwrap();
    let b = dmp::engine::setup::restart::load(dir.join("p2d.b.restart").to_str().unwrap()).unwrap();
    assert_eq!((a.ntimestep, b.ntimestep), (20, 40), "toggled files");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Where the per-atom values start: MULTIPROC 0, end of layout (-1), PERPROC.
fn perproc_at(file: &[u8]) -> usize {
    let mut mark = Vec::new();
    for v in [44i32, 0, -1, 47] {
        mark.extend_from_slice(&v.to_le_bytes());
    }
    file.windows(mark.len())
        .position(|w| w == mark)
        .expect("PERPROC")
}

fn decode(bytes: &[u8]) -> dmp::engine::setup::restart::format::Restart {
    dmp::engine::setup::restart::format::decode(bytes).expect("decode")
}

/// Zero the state doubles of global fix `id` (after its id, style and byte count).
fn zero_fix_state(bytes: &mut [u8], id: &str, style: &str, n: usize) {
    let mut pat = Vec::new();
    for s in [id, style] {
        pat.extend_from_slice(&(s.len() as i32 + 1).to_le_bytes());
        pat.extend_from_slice(s.as_bytes());
        pat.push(0);
    }
    pat.extend_from_slice(&(8 * n as i32).to_le_bytes());
    let at = bytes
        .windows(pat.len())
        .position(|w| w == pat)
        .expect("global fix state")
        + pat.len();
    bytes[at..at + 8 * n].fill(0);
}

/// dmp writes the layout lmp writes: same size and identical bytes up to the per-atom values
/// (header, groups, styles, fix state).
#[test]
fn dmp_file_layout_matches_lmp() {
    for deck in ["block", "fixstate"] {
        let dir = temp(&format!("layout-{deck}"));
        let o = run(&dmp(), &dir, &format!("{deck}_a.in"), "la.log", &[]);
        ok(&o, &format!("{deck} A"), &dir, "la.log");
        let ours = std::fs::read(dir.join(format!("{deck}.restart"))).unwrap();
        let theirs =
            std::fs::read(root().join(format!("reference/restart/{deck}/lmp.restart"))).unwrap();
        assert_eq!(ours.len(), theirs.len(), "{deck}");
        let atoms_at = perproc_at(&theirs);
        // the fixes' global state (thermostat energies) agrees to round-off, not to the bit
        let (a, b) = (decode(&ours), decode(&theirs));
        assert_eq!(a.fix_peratom, b.fix_peratom, "{deck}");
        assert_eq!(a.fix_global.len(), b.fix_global.len(), "{deck}");
        let (mut ours, mut theirs) = (ours.clone(), theirs.clone());
        for ((id, style, u), (id2, style2, v)) in a.fix_global.iter().zip(&b.fix_global) {
            assert_eq!((id, style), (id2, style2), "{deck}");
            for (p, q) in u.iter().zip(v) {
                assert!(
                    (p - q).abs() <= 1e-12 * p.abs().max(q.abs()),
                    "{deck} {id}: {p} vs {q}"
                );
            }
            zero_fix_state(&mut ours, id, style, u.len());
            zero_fix_state(&mut theirs, id, style, u.len());
        }
        assert_eq!(
            ours[..atoms_at],
            theirs[..atoms_at],
            "{deck}: header, groups, styles, fixes"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// `-sf opt` runs write the files the exact engine writes: the same bytes after 0 steps
/// (nothing the opt loops compute differently is stored yet), and after a run the same
/// layout with per-atom values that agree to round-off.
#[test]
fn opt_runs_write_the_same_files() {
    for (deck, file) in [("walls", "walls.60.restart"), ("block", "block.restart")] {
        let text = std::fs::read_to_string(root().join(format!("tests/decks/restart/{deck}_a.in")))
            .unwrap();
        for steps in [0, 1] {
            // 0: the deck with `run 0`; 1: the deck as it is
            let dir = temp(&format!("opt-{deck}-{steps}"));
            let body = if steps == 0 {
                text.replace("run                60", "run                0")
                    .replace("run                40", "run                0")
            } else {
                text.clone()
            };
            std::fs::write(dir.join("a.in"), &body).unwrap();
            let mut files = Vec::new();
            for sf in [None, Some("opt")] {
                let mut c = Command::new(dmp());
                c.current_dir(&dir)
                    .args(["-in", "a.in", "-log", "a.log", "-screen", "none"])
                    .env("OMP_NUM_THREADS", "1");
                if let Some(s) = sf {
                    c.args(["-sf", s]);
                }
                let o = c.output().unwrap();
                ok(&o, &format!("{deck} {sf:?}"), &dir, "a.log");
                let f = if steps == 0 {
                    std::fs::read_dir(&dir)
                        .unwrap()
                        .flatten()
                        .map(|e| e.file_name().to_string_lossy().to_string())
                        .find(|n| n.ends_with(".restart"))
                        .expect("a restart file")
                } else {
                    file.to_string()
                };
                files.push(std::fs::read(dir.join(&f)).unwrap());
                for e in std::fs::read_dir(&dir).unwrap().flatten() {
                    if e.file_name().to_string_lossy().ends_with(".restart") {
                        std::fs::remove_file(e.path()).unwrap();
                    }
                }
            }
            let (exact, opt) = (&files[0], &files[1]);
            if steps == 0 {
                // nothing has moved: the same file but for the summed densities, which
                // opt's sph/rhosum adds up in its own order (round-off only)
                assert_eq!(exact.len(), opt.len(), "{deck}: size");
                let at = perproc_at(exact);
                assert_eq!(exact[..at], opt[..at], "{deck}: header");
                let a = dmp::engine::setup::restart::format::decode(exact).unwrap();
                let b = dmp::engine::setup::restart::format::decode(opt).unwrap();
                for (x, y) in a.atoms.iter().zip(&b.atoms) {
                    assert_eq!(
                        (x.tag, x.typ, x.mask, x.image, &x.bonds, x.x, x.v, x.vest),
                        (y.tag, y.typ, y.mask, y.image, &y.bonds, y.x, y.v, y.vest),
                        "{deck}: atom {} after 0 steps",
                        x.tag
                    );
                    assert_eq!((x.esph, x.cv, &x.extra), (y.esph, y.cv, &y.extra));
                    assert!(
                        (x.rho - y.rho).abs() <= 1e-13 * x.rho.abs(),
                        "{deck}: atom {} rho {} vs {}",
                        x.tag,
                        x.rho,
                        y.rho
                    );
                }
            } else {
                assert_eq!(exact.len(), opt.len(), "{deck}: size");
                let at = perproc_at(exact);
                assert_eq!(exact[..at], opt[..at], "{deck}: header");
                // the engines sum in different orders: the same atoms, bonds and images;
                // positions that agree to far below the spacing after the run (both keep
                // lmp's stale ghost vest at setup)
                let a = dmp::engine::setup::restart::format::decode(exact).unwrap();
                let b = dmp::engine::setup::restart::format::decode(opt).unwrap();
                assert_eq!(a.ntimestep, b.ntimestep);
                for (x, y) in a.atoms.iter().zip(&b.atoms) {
                    assert_eq!(
                        (x.tag, x.typ, x.mask, x.image, &x.bonds),
                        (y.tag, y.typ, y.mask, y.image, &y.bonds)
                    );
                    for d in 0..3 {
                        assert!(
                            (x.x[d] - y.x[d]).abs() <= 1e-6 * (a.boxhi[d] - a.boxlo[d]),
                            "{deck}: atom {} x {:?} vs {:?}",
                            x.tag,
                            x.x,
                            y.x
                        );
                    }
                }
            }
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

#[test]
fn sigterm_writes_a_checkpoint_to_continue_from() {
    checkpoint_on("TERM");
}

/// Ctrl-C (SIGINT) does the same as a batch scheduler's SIGTERM.
#[test]
fn sigint_writes_a_checkpoint_to_continue_from() {
    checkpoint_on("INT");
}

fn checkpoint_on(sig: &str) {
    let dir = temp(&format!("sig{sig}"));
    let deck = dir.join("long.in");
    let text = std::fs::read_to_string(root().join("tests/decks/restart/periodic2d_a.in"))
        .unwrap()
        .replace("run             50", "run             100000000")
        .replace(
            "restart         20 p2d.a.restart p2d.b.restart",
            "restart 1000000 ck.*.restart",
        );
    std::fs::write(&deck, text).unwrap();
    let child = Command::new(dmp())
        .current_dir(&dir)
        .args(["-in", "long.in", "-log", "log.lammps", "-screen", "none"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn dmp");
    // wait until the run is under way (thermo past step 0 in the log)
    let t0 = std::time::Instant::now();
    loop {
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
        if log.lines().any(|l| l.trim_start().starts_with("20 ")) {
            break;
        }
        assert!(t0.elapsed().as_secs() < 60, "run did not start:\n{log}");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let st = Command::new("kill")
        .args([&format!("-{sig}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let out = child.wait_with_output().unwrap();
    assert!(
        !out.status.success(),
        "dmp must exit non-zero after SIG{sig}"
    );
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    let line = log
        .lines()
        .find(|l| l.contains(&format!("caught SIG{sig} at step")))
        .unwrap_or_else(|| panic!("no checkpoint line:\n{err}\n{log}"));
    let step: u64 = line
        .split("at step ")
        .nth(1)
        .and_then(|s| s.split(':').next())
        .and_then(|s| s.parse().ok())
        .expect("step in message");
    let file = format!("ck.{step}.restart");
    assert!(
        line.contains(&format!("continue with read_restart {file}")),
        "{line}"
    );
    // the thermo of the last written step is in the log (flushed) and the file continues
    let r = dmp::engine::setup::restart::load(dir.join(&file).to_str().unwrap()).unwrap();
    assert_eq!(r.ntimestep as u64, step);
    let o = run(
        &dmp(),
        &dir,
        "periodic2d_b.in",
        "b.log",
        &[("rfile", &file)],
    );
    ok(&o, &format!("continue after SIG{sig}"), &dir, "b.log");
    let b = logread::read_log(dir.join("b.log")).unwrap();
    assert_eq!(b.runs[0].steps().unwrap()[0] as u64, step);
    let _ = std::fs::remove_dir_all(&dir);
}

fn read_restart_error(file: &Path) -> String {
    let dir = temp("bad");
    std::fs::write(
        dir.join("r.in"),
        format!("read_restart {}\n", file.display()),
    )
    .unwrap();
    let o = Command::new(dmp())
        .current_dir(&dir)
        .args(["-in", "r.in", "-log", "none", "-screen", "none"])
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{}: {err}", file.display());
    assert!(!err.contains("panicked"), "{err}");
    err.lines().next().unwrap_or("").to_string()
}

#[test]
fn bad_restart_files_give_one_clear_line() {
    let data = root().join("tests/data/restart");
    let golden = [
        (
            "truncated",
            "is larger than the rest of the file (truncated or corrupt)",
        ),
        ("corrupt", "unknown header field 999 at offset 44"),
        ("bigendian", "wrong byte order"),
        ("revision9", "format revision 9 is not supported"),
        ("charge", "atom style 'charge' is not supported by dmp"),
        ("notrestart", "not a LAMMPS binary restart file"),
        (
            "hugecount",
            "count 2147483647 at offset 862 is larger than the rest of the file",
        ),
    ];
    for (name, want) in golden {
        let f = data.join(format!("{name}.restart"));
        let line = read_restart_error(&f);
        assert!(
            line.starts_with(&format!("ERROR: Invalid restart file {}: ", f.display()))
                && line.contains(want),
            "{name}: got '{line}', want '{want}'"
        );
    }
    let line = read_restart_error(&data.join("missing.restart"));
    assert!(line.contains("Cannot open restart file"), "{line}");
}

#[test]
fn every_truncation_is_an_error_not_a_panic() {
    let d = std::fs::read(root().join("tests/data/restart/tiny.restart")).unwrap();
    assert!(dmp::engine::setup::restart::format::decode(&d).is_ok());
    for n in 0..d.len() {
        assert!(
            dmp::engine::setup::restart::format::decode(&d[..n]).is_err(),
            "truncated at {n}"
        );
    }
    // single flipped bytes: errors or valid files, never a panic
    for i in 0..d.len() {
        let mut c = d.clone();
        c[i] ^= 0xff;
        let _ = dmp::engine::setup::restart::format::decode(&c);
    }
}

#[test]
fn writing_into_a_missing_folder_or_a_full_disk_fails() {
    let dir = temp("write");
    for (target, want) in [
        (
            "nosuchdir/x.restart",
            "Cannot write restart file nosuchdir/x.restart",
        ),
        ("/dev/full", "Cannot write restart file /dev/full"),
    ] {
        if target == "/dev/full" && !Path::new("/dev/full").exists() {
            continue;
        }
        std::fs::write(
            dir.join("w.in"),
            format!(
                "read_restart {}\nwrite_restart {target}\n",
                root().join("tests/data/restart/tiny.restart").display()
            ),
        )
        .unwrap();
        let o = Command::new(dmp())
            .current_dir(&dir)
            .args(["-in", "w.in", "-log", "none", "-screen", "none"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{target}: {err}");
        assert!(err.contains(want), "{target}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn restart2data_matches_lmp() {
    let dir = temp("r2data");
    let input = root().join("reference/restart/block/lmp.restart");
    let want = std::fs::read_to_string(root().join("reference/restart/block/r2data.data")).unwrap();
    for args in [
        vec!["restart2data".to_string()],
        vec!["-restart2data".to_string()],
        vec!["-r2data".to_string()],
    ] {
        let out = dir.join("out.data");
        let o = Command::new(dmp())
            .args(&args)
            .arg(&input)
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let got = std::fs::read_to_string(&out).unwrap();
        // the first line names the writer's version string only
        let body = |s: &str| s.lines().skip(1).collect::<Vec<_>>().join("\n");
        assert_eq!(body(&got), body(&want), "{args:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
