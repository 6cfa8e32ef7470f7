//! `dmp compare`, `dmp upgrade` and `dmp run --engine lammps`, called through the library entry
//! points (the CLI layer forwards to them). Engines are faked with small shell scripts where the
//! test is about compare's own logic; the real LAMMPS is used where it is installed
//! (.lammps/bin/lmp or $DMP_LMP), and those tests say "skipped" otherwise.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use dmp::compare::compare_with;

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn s(v: &[&str]) -> Vec<String> {
    v.iter().map(|x| x.to_string()).collect()
}

/// Runs `dmp compare` in-process; returns (exit code, stdout, stderr).
fn compare(args: &[&str]) -> (i32, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = compare_with(&s(args), &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/sh\n{body}")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    p
}

fn real_lmp() -> Option<PathBuf> {
    let p = std::env::var("DMP_LMP")
        .map(PathBuf::from)
        .unwrap_or_else(|_| repo(".lammps/bin/lmp"));
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipped: no reference LAMMPS (run scripts/install-lammps)");
        None
    }
}

#[test]
fn logs_mode_agreeing_pair_exits_0() {
    // the same run logged plainly and with -echo both (CPU columns are not compared)
    let a = repo("tests/data/lammps-outputs/lj_runs/log.lammps");
    let b = repo("tests/data/lammps-outputs/lj_runs/log.echo.lammps");
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("r.json");
    let (code, out, err) = compare(&[
        "--logs",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("PASS"), "{out}");
    assert!(out.contains("per-step"), "{out}");
    assert!(!out.contains("CPU "), "CPU must not be compared:\n{out}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(j["exit_code"], 0);
    assert_eq!(j["mode"], "per-step");
    assert!(j["columns"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["column"] == "v_e"));
}

#[test]
fn logs_mode_changed_value_exits_1_naming_the_column() {
    let a = repo("tests/data/lammps-outputs/sph2d/log.lammps");
    let text = std::fs::read_to_string(&a).unwrap();
    let changed = text.replacen("1.9669606 ", "1.9669607 ", 1);
    assert_ne!(text, changed);
    let dir = tempfile::tempdir().unwrap();
    let b = dir.path().join("changed.log");
    std::fs::write(&b, changed).unwrap();
    let json = dir.path().join("r.json");
    let (code, out, _) = compare(&[
        "--logs",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("thermo:c_esum"), "{out}");
    assert!(out.contains("step 30"), "{out}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let bad: Vec<&str> = j["columns"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["pass"] == false)
        .map(|c| c["column"].as_str().unwrap())
        .collect();
    assert_eq!(bad, ["c_esum"]);
    // a loose tolerance accepts it; --stats says which mode it used
    let (code, out, _) = compare(&[
        "--logs",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--rtol",
        "1e-6",
    ]);
    assert_eq!(code, 0, "{out}");
    let (code, out, _) = compare(&[
        "--logs",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--stats",
        "--rtol",
        "1e-6",
    ]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("stats") && out.contains("mean(c_esum)"),
        "{out}"
    );
}

#[test]
fn logs_mode_mismatched_runs_exit_2() {
    let a = repo("tests/data/lammps-outputs/sph2d/log.lammps");
    let b = repo("tests/data/lammps-outputs/lost/log.lammps");
    let (code, out, _) = compare(&["--logs", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("cannot compare"), "{out}");
}

#[test]
fn dumps_mode_matches_atoms_by_id() {
    let a = repo("tests/data/lammps-outputs/sph2d/dump.sph.txt");
    let text = std::fs::read_to_string(&a).unwrap();
    // reverse the atom order of every snapshot: still equal when matched by id
    let mut shuffled = String::new();
    let mut block: Vec<&str> = Vec::new();
    let mut in_atoms = false;
    for l in text.lines() {
        if l.starts_with("ITEM: TIMESTEP") && in_atoms {
            block.reverse();
            for b in block.drain(..) {
                shuffled.push_str(b);
                shuffled.push('\n');
            }
            in_atoms = false;
        }
        if in_atoms {
            block.push(l);
        } else {
            shuffled.push_str(l);
            shuffled.push('\n');
        }
        if l.starts_with("ITEM: ATOMS") {
            in_atoms = true;
        }
    }
    block.reverse();
    for b in block {
        shuffled.push_str(b);
        shuffled.push('\n');
    }
    let dir = tempfile::tempdir().unwrap();
    let b = dir.path().join("dump.sph.txt");
    std::fs::write(&b, &shuffled).unwrap();
    let (code, out, _) = compare(&["--dumps", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}");
    // change one velocity
    let line = shuffled
        .lines()
        .find(|l| l.starts_with("7 "))
        .unwrap()
        .to_string();
    let mut w: Vec<String> = line.split_whitespace().map(str::to_string).collect();
    w[4] = format!("{}", w[4].parse::<f64>().unwrap() * 1.001 + 1e-3);
    let c = dir.path().join("changed.txt");
    std::fs::write(&c, shuffled.replacen(&line, &w.join(" "), 1)).unwrap();
    let (code, out, _) = compare(&["--dumps", a.to_str().unwrap(), c.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains(":vx"), "{out}");
    assert!(out.contains("atom 7"), "{out}");
}

const FAKE_HELP_DEBIAN: &str = "cat <<'EOF'

Large-scale Atomic/Molecular Massively Parallel Simulator - 23 Jun 2022 - Update 1

Installed packages:

ASPHERE BODY CLASS2 COLLOID KSPACE MANYBODY MOLECULE RIGID

List of individual style options included in this LAMMPS executable

* Atom styles:

atomic          body            bond            charge          full
molecular

* Pair styles:

lj/cut          soft            table           hybrid          hybrid/overlay

* Fix styles

nve             enforce2d       setforce        rigid           gravity

* Compute styles:

ke              reduce          pe

* Region styles:

block           sphere

* Dump styles:

atom            custom

* Command styles

create_atoms    create_box      run             set             velocity
EOF
";

#[test]
fn refuses_a_binary_without_the_sph_package() {
    let dir = tempfile::tempdir().unwrap();
    let lmp = script(dir.path(), "lmp", FAKE_HELP_DEBIAN);
    let deck = repo("tests/decks/compare/agree.in");
    let (code, out, err) = compare(&[deck.to_str().unwrap(), "--lmp", lmp.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    for want in [
        "atom style 'sph'",
        "pair style 'sph/taitwater'",
        "fix style 'sph'",
        "compute style 'sph/rho/atom'",
        "no SPH",
        "Debian",
        "scripts/install-lammps",
    ] {
        assert!(err.contains(want), "missing '{want}' in:\n{err}");
    }
    // the line of the deck is named
    assert!(err.contains("agree.in:6: atom style 'sph'"), "{err}");
}

/// A fake engine: `-h` lists what agree.in needs; `check` exits with $CHECK_RC; a run copies
/// canned outputs (log + dump) from `src` into the working folder, optionally altered by `sed`.
fn fake_engine(dir: &Path, name: &str, src: &Path, check_rc: i32, sed: &str) -> PathBuf {
    let help = FAKE_HELP_DEBIAN
        .replace("ASPHERE", "SPH ASPHERE")
        .replace("molecular\n", "molecular       sph\n")
        .replace("hybrid/overlay", "hybrid/overlay  sph/taitwater")
        .replace("gravity", "gravity         sph")
        .replace("pe\n", "pe              sph/rho/atom\n");
    let body = format!(
        "case \"$1\" in\n  -h) {help}\n  exit 0;;\n  check) echo 'check: pair_style sph/foo is not supported' ; exit {check_rc};;\nesac\n\
         cp '{src}/log.lammps' log.lammps\ncp '{src}/dump.sph.txt' dump.sph.txt\n{sed}\nexit 0\n",
        src = src.display()
    );
    script(dir, name, &body)
}

#[test]
fn full_compare_pipeline_with_fake_engines() {
    let dir = tempfile::tempdir().unwrap();
    let canned = repo("tests/data/lammps-outputs/sph2d");
    let lmp = fake_engine(dir.path(), "lmp", &canned, 0, "");
    let same = fake_engine(dir.path(), "native-same", &canned, 0, "");
    let deck = repo("tests/decks/compare/agree.in");
    let keep = dir.path().join("kept");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        same.to_str().unwrap(),
        "--keep",
        keep.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("dump dump.sph.txt"), "{out}");
    assert!(out.contains("wall time: native"), "{out}");
    assert!(keep.join("native/log.lammps").is_file() && keep.join("lammps/agree.in").is_file());
    // the user's deck folder is untouched
    assert!(!repo("tests/decks/compare/log.lammps").exists());

    // a deck with pre-2020 meso names: lmp gets an upgraded copy, and compare says so
    let legacy_dir = dir.path().join("legacy");
    std::fs::create_dir(&legacy_dir).unwrap();
    let legacy = legacy_dir.join("agree_meso.in");
    let text = std::fs::read_to_string(&deck).unwrap();
    std::fs::write(
        &legacy,
        text.replace("atom_style      sph", "atom_style      meso")
            .replace("all sph\n", "all meso\n"),
    )
    .unwrap();
    let keep2 = dir.path().join("kept2");
    let (code, out, err) = compare(&[
        legacy.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        same.to_str().unwrap(),
        "--keep",
        keep2.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("upgraded") && out.contains("meso -> sph"),
        "{out}"
    );
    let given = std::fs::read_to_string(keep2.join("lammps/agree_meso.in")).unwrap();
    assert!(
        given.contains("atom_style      sph") && given.contains("fix             f all sph\n"),
        "{given}"
    );
    let native_copy = std::fs::read_to_string(keep2.join("native/agree_meso.in")).unwrap();
    assert!(native_copy.contains("atom_style      meso"));

    // a native engine whose velocities differ in one atom
    let diff = fake_engine(
        dir.path(),
        "native-diff",
        &canned,
        0,
        "sed -i 's/^7 1 /7 1 /; /^7 1 / s/ [^ ]* [^ ]*$/ 0.5 0.5/' dump.sph.txt",
    );
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        diff.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("dump dump.sph.txt:vy") || out.contains("dump dump.sph.txt:c_rho"),
        "{out}"
    );

    // `dmp check` flags the deck but the native engine runs it: the findings are a note and
    // both engines run (a static pass can flag what a run accepts)
    let flagged = fake_engine(dir.path(), "native-flagged", &canned, 3, "");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        flagged.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("sph/foo is not supported"), "{out}");
    assert!(out.contains("both engines run all the same"), "{out}");

    // the native engine refuses the deck after check flagged it: the check output is shown,
    // exit 2, and lmp is not run for nothing
    let refuse = fake_engine(dir.path(), "native-refuse", &canned, 3, "exit 5");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        refuse.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("sph/foo is not supported"), "{err}");
    assert!(err.contains("cannot run this deck"), "{err}");

    // the native engine fails during the run: its own error text is shown, exit 2
    let crash = fake_engine(
        dir.path(),
        "native-crash",
        &canned,
        0,
        "echo 'ERROR: Lost atoms: original 100 current 99' >> log.lammps; echo boom >&2; exit 1",
    );
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        crash.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("ERROR: Lost atoms") && err.contains("boom"),
        "{err}"
    );

    // a dump written by one engine only
    let nodump = fake_engine(dir.path(), "native-nodump", &canned, 0, "rm dump.sph.txt");
    let (code, out, _) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        nodump.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("dump.sph.txt was written by lammps only"),
        "{out}"
    );
}

#[test]
fn upgrade_meso_deck_golden() {
    let deck = repo("tests/decks/compare/legacy_meso.in");
    let golden =
        std::fs::read_to_string(repo("tests/decks/compare/legacy_meso.upgraded.in")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("up.in");
    let code =
        dmp::compare::upgrade_main(&s(&[deck.to_str().unwrap(), "-o", out.to_str().unwrap()]));
    assert_eq!(code, 0);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), golden);
    let up = dmp::compare::upgrade::upgrade_deck(&std::fs::read_to_string(&deck).unwrap());
    assert_eq!(up.renames.len(), 9);
    // upgrading twice changes nothing
    assert!(dmp::compare::upgrade::upgrade_deck(&golden)
        .renames
        .is_empty());
    use dmp::compare::upgrade::{current_name, LegacyKind};
    assert_eq!(
        current_name(LegacyKind::Compute, "meso_rho/atom"),
        Some("sph/rho/atom")
    );
    assert_eq!(current_name(LegacyKind::Fix, "meso/move"), None);
}

#[test]
fn run_engine_lammps_np2_on_an_upgraded_copy() {
    let Some(lmp) = real_lmp() else { return };
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("meso.in");
    // legacy names: must run through an upgraded temporary copy
    std::fs::write(
        &deck,
        "units lj\ndimension 2\natom_style meso\nlattice sq 1.0\nregion b block 0 6 0 6 -0.5 0.5\n\
         create_box 1 b\ncreate_atoms 1 box\nmass 1 1.0\nset group all meso/rho 1.0\n\
         pair_style sph/taitwater\npair_coeff 1 1 1.0 10.0 1.0 2.5\nfix f all meso\nthermo 5\nrun 10\n",
    )
    .unwrap();
    let log = dir.path().join("log.lammps");
    let code = dmp::compare::run_lammps_main(&s(&[
        "--engine",
        "lammps",
        "--np",
        "2",
        "--lmp",
        lmp.to_str().unwrap(),
        deck.to_str().unwrap(),
        "-log",
        log.to_str().unwrap(),
        "-screen",
        "none",
    ]));
    assert_eq!(code, 0);
    let l = dmp::compare::read_log(&log).unwrap();
    assert_eq!(l.runs[0].loop_time.unwrap().procs, 2);
    assert_eq!(l.runs[0].steps().unwrap(), [0, 5, 10]);
    // the temporary copy is gone, the deck unchanged
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    assert!(std::fs::read_to_string(&deck)
        .unwrap()
        .contains("atom_style meso"));
    // a failing deck returns lmp's exit code
    std::fs::write(&deck, "units nonsense\n").unwrap();
    let code = dmp::compare::run_lammps_main(&s(&[
        "--engine",
        "lammps",
        "--lmp",
        lmp.to_str().unwrap(),
        deck.to_str().unwrap(),
        "-log",
        "none",
        "-screen",
        "none",
    ]));
    assert_ne!(code, 0);
}

/// The whole `dmp compare deck.in` path with the real LAMMPS standing in for the native engine
/// (a wrapper that accepts `check` and execs lmp), until the native engine runs SPH decks.
#[test]
fn real_lmp_against_itself_agrees_and_a_changed_parameter_fails() {
    let Some(lmp) = real_lmp() else { return };
    let dir = tempfile::tempdir().unwrap();
    let fake_native = script(
        dir.path(),
        "native",
        &format!(
            "[ \"$1\" = check ] && exit 0\nexec '{}' \"$@\"\n",
            lmp.display()
        ),
    );
    let deck = repo("tests/decks/compare/agree.in");
    let json = dir.path().join("r.json");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        fake_native.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    for want in [
        "thermo (6 values per column)",
        "Press",
        "dump dump.agree.txt",
        "vx",
        "wall time: native",
        "PASS",
    ] {
        assert!(out.contains(want), "missing '{want}' in:\n{out}");
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(j["timing"]["ratio"].as_f64().unwrap() > 0.0);
    // the same deck with another viscosity for lmp only: over tolerance, columns named
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        fake_native.to_str().unwrap(),
        "--var-lmp",
        "alpha",
        "2.0",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("thermo:Press") && out.contains("dump dump.agree.txt:vx"),
        "{out}"
    );
    // -var for both engines keeps them equal; --stats says so
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        fake_native.to_str().unwrap(),
        "-var",
        "alpha",
        "2.0",
        "--stats",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("mode: stats"), "{out}");
}

fn native() -> &'static str {
    env!("CARGO_BIN_EXE_dmp")
}

#[test]
fn end_to_end_agree_deck() {
    let Some(lmp) = real_lmp() else { return };
    let deck = repo("tests/decks/compare/agree.in");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        native(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
}

/// `--sf opt`: the native side runs the opt engine (noted in the report) at the opt default
/// rtol 1e-8; a suffix dmp lacks, or `--sf` without a deck, is a usage error.
#[test]
fn end_to_end_opt_engine_against_lmp() {
    let (code, _, err) = compare(&["deck.in", "--sf", "gpu"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("'gpu' is not a suffix dmp has"), "{err}");
    let (code, _, err) = compare(&["--logs", "a", "b", "--sf", "opt"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--sf opt needs a deck"), "{err}");
    let Some(lmp) = real_lmp() else { return };
    let deck = repo("tests/decks/compare/agree.in");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        native(),
        "--sf",
        "opt",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("native side: the opt engine (-sf opt)"),
        "{out}"
    );
    assert!(
        out.contains("rtol 1e-8") || out.contains("rtol=1e-8") || out.contains("1e-8"),
        "{out}"
    );
}

#[test]
fn end_to_end_changed_parameter_for_one_engine() {
    let Some(lmp) = real_lmp() else { return };
    let deck = repo("tests/decks/compare/agree.in");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        native(),
        "--var-lmp",
        "alpha",
        "2.0",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("thermo:Press"), "{out}");
}

/// Debian's LAMMPS (`apt-get install lammps`: /usr/bin/lmp, Debian's 20220106 build, which calls
/// itself "29 Sep 2021 - Update 2", without the SPH package). scripts/test installs it and sets
/// `DMP_DEBIAN_LMP`: then a missing or wrong binary is a failure, not a skip. Without the variable
/// (a plain `cargo test`) the tests use /usr/bin/lmp when it is there and are skipped, saying so,
/// when it is not.
fn debian_lmp() -> Option<(PathBuf, String)> {
    let required = std::env::var_os("DMP_DEBIAN_LMP").filter(|v| !v.is_empty());
    let p = required
        .clone()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/lmp"));
    let help = p.is_file().then(|| {
        std::process::Command::new(&p)
            .arg("-h")
            .env("OMP_NUM_THREADS", "1")
            .output()
            .ok()
    });
    let Some(Some(out)) = help else {
        assert!(
            required.is_none(),
            "DMP_DEBIAN_LMP={} is not a runnable lmp (scripts/test: apt-get install -y lammps)",
            p.display()
        );
        eprintln!(
            "skipped: no Debian lmp at {} (apt-get install lammps)",
            p.display()
        );
        return None;
    };
    let help = String::from_utf8_lossy(&out.stdout).into_owned();
    let packages = help
        .split("Installed packages:")
        .nth(1)
        .and_then(|t| t.split("List of individual").next())
        .unwrap_or("");
    if packages.split_whitespace().any(|w| w == "SPH") || !help.contains("Atom styles") {
        assert!(
            required.is_none(),
            "DMP_DEBIAN_LMP={} is not a LAMMPS without SPH",
            p.display()
        );
        eprintln!("skipped: {} is not a LAMMPS without SPH", p.display());
        return None;
    }
    let version = help
        .lines()
        .find_map(|l| l.split(" - ").nth(1).filter(|_| l.contains("Large-scale")))
        .unwrap_or("")
        .to_string();
    Some((p, version))
}

#[test]
fn debian_lmp_explains_its_missing_sph_package() {
    let Some((lmp, _)) = debian_lmp() else { return };
    let deck = repo("tests/decks/compare/agree.in");
    let (code, out, err) = compare(&[
        deck.to_str().unwrap(),
        "--lmp",
        lmp.to_str().unwrap(),
        "--native",
        native(),
    ]);
    assert_eq!(code, 2, "{out}{err}");
    for want in [
        "cannot run this deck",
        "agree.in:6: atom style 'sph' (package SPH, not installed in this binary)",
        "pair style 'sph/taitwater'",
        "fix style 'sph'",
        "no SPH package",
        "Debian",
        "scripts/install-lammps",
    ] {
        assert!(err.contains(want), "missing '{want}' in:\n{err}");
    }
    // nothing ran: no timing table
    assert!(!out.contains("wall time"), "{out}");
}

/// Input-language decks whose output on LAMMPS 29 Sep 2021 differs from the pinned 22 Jul 2025
/// reference (reference/input/), by a change in LAMMPS between the two versions.
const DEBIAN_2021_DIFFERENT: &[(&str, &str)] = &[
    ("constants", "version() is 20210929"),
    ("feature_funcs", "no extract_setting() in 2021"),
    (
        "log_file",
        "2021's `next` reads a file variable word by word, not line by line",
    ),
    (
        "math_round",
        "no sign() in 2021; round(-0.4) prints 0 vs -0",
    ),
    ("math_ternary", "no ternary() in 2021"),
    ("ternary_loop", "no ternary() in 2021"),
    ("var_format", "2021's format variables reject %-12.4g"),
    (
        "var_internal",
        "2021 substitutes internal-style variables differently",
    ),
    (
        "var_vector",
        "no vector-style variables with [..] literals in 2021",
    ),
    (
        "var_vector_format",
        "no vector-style variables with [..] literals in 2021",
    ),
];

fn input_normalize(s: &str) -> Vec<String> {
    s.lines()
        .filter(|l| {
            !(l.starts_with("LAMMPS (")
                || (l.starts_with("dmp ") && l.contains(": not LAMMPS;"))
                || l.contains("OMP_NUM_THREADS")
                || l.contains("OpenMP thread")
                || l.starts_with("Total wall time"))
        })
        .map(|l| {
            // warnings name lmp's source line, which moves between versions
            let l = l.trim_end();
            match l.rfind(" (src/") {
                Some(k) if l.ends_with(')') => l[..k].to_string(),
                _ => l.to_string(),
            }
        })
        .collect()
}

/// The input-language decks on Debian's lmp: every deck must give the pinned 2025 reference
/// output except the listed version differences (which must still differ, so the list stays true).
#[test]
fn debian_lmp_runs_the_input_language_decks() {
    let Some((lmp, version)) = debian_lmp() else {
        return;
    };
    let src = repo("tests/decks/input");
    let mut decks: Vec<String> = std::fs::read_dir(&src)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".in"))
        .map(|n| n.trim_end_matches(".in").to_string())
        .collect();
    decks.sort();
    let dir = tempfile::tempdir().unwrap();
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), dir.path().join(e.file_name())).unwrap();
        }
    }
    // one scratch folder per deck (decks write files); lmp's start-up is mostly MPI waiting, so run
    // several at once
    let run = |name: &str| -> Vec<String> {
        let d = dir.path().join(format!("run-{name}"));
        std::fs::create_dir_all(&d).unwrap();
        for e in std::fs::read_dir(dir.path()).unwrap().flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), d.join(e.file_name())).unwrap();
            }
        }
        // some decks test non-UTF-8 input: read the first line as bytes
        let bytes = std::fs::read(src.join(format!("{name}.in"))).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let args: Vec<String> = text
            .lines()
            .next()
            .and_then(|l| l.trim_start_matches('#').trim().strip_prefix("args:"))
            .map(|a| a.split_whitespace().map(String::from).collect())
            .unwrap_or_default();
        let out = std::process::Command::new(&lmp)
            .current_dir(&d)
            .args(["-in", &format!("{name}.in"), "-log", "none", "-nocite"])
            .args(&args)
            .env("OMP_NUM_THREADS", "1")
            .output()
            .unwrap();
        let mut s = String::from_utf8_lossy(&out.stdout).into_owned();
        s.push_str(&String::from_utf8_lossy(&out.stderr));
        input_normalize(&s)
    };
    let results: Vec<(String, bool)> = std::thread::scope(|sc| {
        let chunks: Vec<Vec<String>> = (0..16)
            .map(|k| decks.iter().skip(k).step_by(16).cloned().collect())
            .collect();
        let hs: Vec<_> = chunks
            .into_iter()
            .map(|c| {
                let run = &run;
                sc.spawn(move || {
                    c.into_iter()
                        .map(|n| {
                            let want = std::fs::read_to_string(
                                repo("reference/input").join(format!("{n}.out")),
                            )
                            .unwrap_or_else(|e| panic!("reference/input/{n}.out: {e}"));
                            let same = run(&n) == input_normalize(&want);
                            (n, same)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(results.len(), decks.len());
    let differ: Vec<&str> = {
        let mut v: Vec<&str> = results
            .iter()
            .filter(|(_, same)| !same)
            .map(|(n, _)| n.as_str())
            .collect();
        v.sort();
        v
    };
    if version.contains("29 Sep 2021") {
        let known: Vec<&str> = DEBIAN_2021_DIFFERENT.iter().map(|(n, _)| *n).collect();
        assert_eq!(
            differ, known,
            "Debian lmp ({version}) vs the 2025 references: decks that differ"
        );
    } else {
        // another Debian build: hold it only to the decks that 2021 already agreed on
        let known: Vec<&str> = DEBIAN_2021_DIFFERENT.iter().map(|(n, _)| *n).collect();
        let unexpected: Vec<&&str> = differ.iter().filter(|n| !known.contains(n)).collect();
        assert!(
            unexpected.is_empty(),
            "lmp {version}: {unexpected:?} differ"
        );
    }
    assert!(results.len() - differ.len() >= 60, "{differ:?}");
}

// ---------------------------------------------------------------- --window-steps / --window-time

/// A log of `runs`, each (header, rows), every run closed by its `Loop time` line.
fn synth_log(runs: &[(&str, Vec<Vec<f64>>)]) -> String {
    let mut s = String::from("LAMMPS (22 Jul 2025 - Update 4)\n");
    for (h, rows) in runs {
        s.push_str(h);
        s.push('\n');
        for r in rows {
            let w: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            s.push_str(&w.join(" "));
            s.push('\n');
        }
        s.push_str(&format!(
            "Loop time of 0.1 on 1 procs for {} steps with 10 atoms\n\n",
            rows.len()
        ));
    }
    s.push_str("Total wall time: 0:00:01\n");
    s
}

/// Rows `Step Time v` every 10 steps from `s0` to `s1`, v = f(step).
fn rows(s0: i64, s1: i64, f: impl Fn(i64) -> f64) -> Vec<Vec<f64>> {
    (s0..=s1)
        .step_by(10)
        .map(|s| vec![s as f64, s as f64 * 0.001, f(s)])
        .collect()
}

/// A deterministic wiggle of amplitude 1 (the "noise" of a thermo column).
fn wiggle(s: i64) -> f64 {
    ((s as f64) * 0.37).sin()
}

fn write_logs(dir: &Path, a: &str, b: &str) -> (String, String) {
    let (pa, pb) = (dir.join("a.log"), dir.join("b.log"));
    std::fs::write(&pa, a).unwrap();
    std::fs::write(&pb, b).unwrap();
    (
        pa.to_str().unwrap().to_string(),
        pb.to_str().unwrap().to_string(),
    )
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Three runs joined: the repeated boundary rows (here with a wrong value, as a changed state
/// between runs would give) are dropped, so the windows match one uninterrupted run exactly.
#[test]
fn window_steps_join_runs_and_drop_the_repeated_boundary_rows() {
    let h = "Step Time v";
    let f = |s: i64| 10.0 + wiggle(s) + s as f64 * 0.01;
    // the first row of runs 2 and 3 repeats the last step of the run before, with another value
    let mut r2 = rows(100, 200, f);
    r2[0][2] = 1e6;
    let mut r3 = rows(200, 300, f);
    r3[0][2] = -1e6;
    let a = synth_log(&[(h, rows(0, 100, f)), (h, r2), (h, r3)]);
    let b = synth_log(&[(h, rows(0, 300, f))]);
    let dir = tempfile::tempdir().unwrap();
    let (la, lb) = write_logs(dir.path(), &a, &b);
    let j = dir.path().join("r.json");
    let (code, out, err) = compare(&[
        "--logs",
        &la,
        &lb,
        "--window-steps",
        "100",
        "--json",
        j.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("dropped the repeated first row of 2 run(s) of") && out.contains("and 0 of"),
        "{out}"
    );
    assert!(out.contains("mode: windows"), "{out}");
    assert!(out.contains("mean(v)") && out.contains("std(v)"), "{out}");
    let r = json(&j);
    assert_eq!(r["mode"], "windows");
    let w = r["windows"]["windows"].as_array().unwrap();
    // steps 0-99, 100-199 (10 rows each), 200-299 with step 300 (alone in its window) joined
    let labels: Vec<&str> = w.iter().map(|x| x["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["steps 0-99", "steps 100-199", "steps 200-399"]);
    let n: Vec<(u64, u64)> = w
        .iter()
        .map(|x| (x["rows_a"].as_u64().unwrap(), x["rows_b"].as_u64().unwrap()))
        .collect();
    assert_eq!(n, [(10, 10), (10, 10), (11, 11)]);
    // the windows' means are the plain means of the rows: window 1 = mean of f(100..190)
    let want: f64 = (100..200).step_by(10).map(f).sum::<f64>() / 10.0;
    let cols = w[1]["columns"].as_array().unwrap();
    let v = cols.iter().find(|c| c["column"] == "v").unwrap();
    let got = v["mean_a"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-12, "{got} {want}");
    assert_eq!(v["mean_diff_sd"].as_f64(), Some(0.0));
    // Time is compared like any other column under step windows
    assert_eq!(cols.len(), 2, "{out}");
    assert_eq!(cols[0]["column"], "Time");
}

/// Unequal lengths: only the steps both logs cover are compared, and the report says so.
/// Means that differ by less than 2 pooled sd agree (the per-run --stats at rtol fails them);
/// a shift of 5 sd in one window fails, naming the column and the window.
#[test]
fn window_steps_compare_the_common_range_and_judge_by_the_spread() {
    let h = "Step Time v";
    let fa = |s: i64| 10.0 + wiggle(s);
    let fb = |s: i64| 10.3 + wiggle(s + 3); // another trajectory of the same statistics
    let a = synth_log(&[
        (h, rows(0, 200, fa)),
        (h, rows(200, 400, fa)),
        (h, rows(400, 600, fa)),
    ]);
    let b = synth_log(&[(h, rows(0, 300, fb)), (h, rows(300, 450, fb))]);
    let dir = tempfile::tempdir().unwrap();
    let (la, lb) = write_logs(dir.path(), &a, &b);
    let (code, out, err) = compare(&["--logs", &la, &lb, "--window-steps", "100"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("compared Step 0..450, the range both logs cover"),
        "{out}"
    );
    assert!(
        out.contains("steps 400-499") && !out.contains("steps 500-599"),
        "{out}"
    );
    // the run structures differ: per-run statistics cannot even be compared
    let (code, out2, _) = compare(&["--logs", &la, &lb, "--stats"]);
    assert_eq!(code, 2, "{out2}");
    // a tighter spread makes the 0.3 offset (about 0.4 sd) fail
    let (code, out3, _) = compare(&[
        "--logs",
        &la,
        &lb,
        "--window-steps",
        "100",
        "--spread",
        "0.1",
    ]);
    assert_eq!(code, 1, "{out3}");
    assert!(
        out3.contains("FAIL") && out3.contains("thermo:mean(v)"),
        "{out3}"
    );

    // a 5-sd shift in steps 200-299 only
    let fc = |s: i64| fa(s) + if (200..300).contains(&s) { 3.5 } else { 0.0 };
    let c = synth_log(&[(h, rows(0, 600, fc))]);
    let (la, lc) = write_logs(dir.path(), &a, &c);
    let (code, out, err) = compare(&["--logs", &la, &lc, "--window-steps", "100"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("window steps 200-299"), "{out}");
    assert!(
        out.contains("FAIL: 1 column(s) over tolerance: thermo:mean(v)"),
        "{out}"
    );
    let over: Vec<&str> = out.lines().filter(|l| l.ends_with("  over")).collect();
    assert_eq!(over.len(), 1, "{out}");
    assert!(over[0].contains("steps 200-299"), "{out}");
}

/// --window-time: windows of the Time column; reset_timestep back (step and time restart at 0)
/// starts a new part, compared with the other log's part of the same number. A log without a
/// Time column is refused, naming the file and the run.
#[test]
fn window_time_parts_after_reset_timestep_and_a_missing_time_column() {
    let h = "Step Time v";
    let f = |s: i64| 2.0 + 0.1 * wiggle(s);
    // spin-up 0..100, reset_timestep 0, then four runs of 50 steps
    let mut runs = vec![(h, rows(0, 100, |s| 1.0 + 0.1 * wiggle(s)))];
    for k in 0..4 {
        runs.push((h, rows(50 * k, 50 * (k + 1), f)));
    }
    let a = synth_log(&runs);
    let dir = tempfile::tempdir().unwrap();
    let (la, lb) = write_logs(dir.path(), &a, &a);
    let j = dir.path().join("r.json");
    let (code, out, err) = compare(&[
        "--logs",
        &la,
        &lb,
        "--window-time",
        "0.05",
        "--json",
        j.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let r = json(&j);
    let w = r["windows"]["windows"].as_array().unwrap();
    let got: Vec<(u64, String, u64)> = w
        .iter()
        .map(|x| {
            (
                x["part"].as_u64().unwrap(),
                x["label"].as_str().unwrap().to_string(),
                x["rows_a"].as_u64().unwrap(),
            )
        })
        .collect();
    let want = [
        (1, "time 0-0.05", 5),
        (1, "time 0.05-0.15", 6),
        (2, "time 0-0.05", 5),
        (2, "time 0.05-0.1", 5),
        (2, "time 0.1-0.15", 5),
        (2, "time 0.15-0.25", 6),
    ];
    let want: Vec<(u64, String, u64)> = want
        .iter()
        .map(|(p, l, n)| (*p, l.to_string(), *n))
        .collect();
    assert_eq!(got, want);
    // spin-up and tablet parts keep their own means
    let m1 = w[0]["columns"][0]["mean_a"].as_f64().unwrap();
    let m2 = w[3]["columns"][0]["mean_a"].as_f64().unwrap();
    assert!(
        (m1 - 1.0).abs() < 0.1 && (m2 - 2.0).abs() < 0.1,
        "{m1} {m2}"
    );
    assert!(out.contains("part 2 time 0.1-0.15"), "{out}");

    let no_time = synth_log(&[("Step v", vec![vec![0.0, 1.0], vec![10.0, 2.0]])]);
    let (la, lb) = write_logs(dir.path(), &no_time, &no_time);
    let (code, out, _) = compare(&["--logs", &la, &lb, "--window-time", "1"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("a.log: run 1 (thermo header at line 2) has no Time column"),
        "{out}"
    );
}

#[test]
fn window_options_usage_errors() {
    for (args, msg) in [
        (
            vec!["--logs", "a", "b", "--window-steps", "0"],
            "--window-steps: '0' is not a positive whole number of steps",
        ),
        (
            vec!["--logs", "a", "b", "--window-time", "-1"],
            "--window-time: '-1' is not a positive time",
        ),
        (
            vec![
                "--logs",
                "a",
                "b",
                "--window-steps",
                "10",
                "--window-time",
                "1",
            ],
            "give one of --window-steps and --window-time",
        ),
        (
            vec!["--logs", "a", "b", "--spread", "1"],
            "--spread K goes with --window-steps N or --window-time T",
        ),
        (
            vec!["--logs", "a", "b", "--windows", "3", "--window-steps", "10"],
            "cannot go with --window-steps/--window-time",
        ),
    ] {
        let (code, _, err) = compare(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
}

/// A real pair: the native engine's log of tests/decks/compare/loop_runs.in (a spin-up,
/// reset_timestep 0, six runs of 20 steps) against lmp's committed log of the same deck.
/// The engines agree to the bit, so every window agrees exactly; with alpha changed for the
/// native run the windows tell the two apart.
#[test]
fn window_steps_native_against_the_committed_lmp_log() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        repo("tests/decks/compare/loop_runs.in"),
        dir.path().join("loop_runs.in"),
    )
    .unwrap();
    let run = |vars: &[&str], log: &str| {
        let st = std::process::Command::new(native())
            .current_dir(dir.path())
            .args(["-in", "loop_runs.in", "-log", log, "-screen", "none"])
            .args(vars)
            .status()
            .unwrap();
        assert!(st.success());
        dir.path().join(log).to_str().unwrap().to_string()
    };
    let same = run(&[], "same.log");
    let other = run(&["-var", "alpha", "3.0"], "other.log");
    let lmp_log = repo("reference/compare/loop_runs/log.lammps");
    let lmp_log = lmp_log.to_str().unwrap();
    let j = dir.path().join("r.json");
    let (code, out, err) = compare(&[
        "--logs",
        &same,
        lmp_log,
        "--window-steps",
        "40",
        "--json",
        j.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let r = json(&j);
    // the spin-up (steps 0-30) and the six chunks (0-120) joined; 5 chunk boundaries repeat
    assert_eq!(r["windows"]["dropped_a"], 5, "{out}");
    assert_eq!(r["windows"]["dropped_b"], 5, "{out}");
    let w = r["windows"]["windows"].as_array().unwrap();
    // part 1: steps 0-30; part 2: 0-39, 40-79, 80-119 with step 120 joined
    assert_eq!(w.len(), 1 + 3, "{out}");
    for x in w {
        for c in x["columns"].as_array().unwrap() {
            assert_eq!(c["mean_a"], c["mean_b"], "{out}");
            assert_eq!(c["sd_a"], c["sd_b"], "{out}");
        }
    }
    let (code, out, err) = compare(&["--logs", &other, lmp_log, "--window-steps", "40"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("thermo:mean(Press)"), "{out}");
}
