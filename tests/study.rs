//! The study's decks (decks/miniusp2, decks/colon, decks/validation) in their `small` settings
//! (tests/decks/study/*.in) on the native engine against the committed output of the pinned
//! LAMMPS in reference/study/<name>/ (made by `scripts/make-reference tests/decks/study/<name>.in
//! -var decks <repo>/decks -var lib <repo>/decks/fragments`): every thermo value of every run,
//! every dump column (atoms matched by id) and every column of the fix ave/time release file, step
//! by step, within rtol 1e-12 of the column's magnitude. Then `dmp analyze` on those LAMMPS outputs, and the main job
//! (`dmp study miniusp2 --quick`) end to end.

use dmp::compare::diff::Tolerance;
use dmp::compare::refdir;
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn dmp() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dmp"));
    c.env("OMP_NUM_THREADS", "1");
    c
}

fn temp(label: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-study-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `dmp study miniusp2 --quick --time T` into `out`: exit code and stderr.
fn quick_job(out: &std::path::Path, time: &str, extra: &[&str]) -> (Option<i32>, String) {
    let o = dmp()
        .args([
            "study",
            "miniusp2",
            "--quick",
            "--time",
            time,
            "--no-progress",
        ])
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// `dmp study miniusp2 --resume DIR`: exit code and stdout + stderr.
fn resume_job(out: &std::path::Path, extra: &[&str]) -> (Option<i32>, String) {
    let o = dmp()
        .args(["study", "miniusp2", "--no-progress", "--resume"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&o.stdout).to_string();
    (o.status.code(), so + &String::from_utf8_lossy(&o.stderr))
}

/// `dir`'s output `f` is byte for byte the uninterrupted job's (in `whole`).
fn same_output(whole: &std::path::Path, dir: &std::path::Path, f: &str) {
    let a = std::fs::read(whole.join(f)).unwrap();
    let b = std::fs::read(dir.join(f)).unwrap_or_default();
    assert!(
        a == b,
        "{}: {f} differs from the uninterrupted job's",
        dir.display()
    );
}

fn run_deck(name: &str) -> PathBuf {
    run_deck_with(name, name, &[])
}

/// `run_deck` in the folder `label` with extra `-var NAME VALUE` pairs.
fn run_deck_with(name: &str, label: &str, vars: &[(&str, &str)]) -> PathBuf {
    let dir = temp(label);
    let deck = format!("{name}.in");
    std::fs::copy(
        root().join("tests/decks/study").join(&deck),
        dir.join(&deck),
    )
    .unwrap();
    let decks = root().join("decks");
    let out = dmp()
        .current_dir(&dir)
        .args([
            "-in",
            &deck,
            "-log",
            "log.lammps",
            "-screen",
            "none",
            "-var",
            "decks",
        ])
        .arg(&decks)
        .args(["-var", "lib"])
        .arg(decks.join("fragments"))
        .args(vars.iter().flat_map(|(k, v)| ["-var", k, v]))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "dmp failed on {deck}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

fn equivalence(name: &str) {
    let reference = root().join("reference/study").join(name);
    assert!(
        reference.join("log.lammps").exists(),
        "no reference for {name}: run scripts/make-reference"
    );
    let run = run_deck(name);
    // the suite's tolerance (see `Tolerance`; colon is an exception, see `RTOL_EXCEPTIONS`)
    let rtol = refdir::suite_rtol(&reference);
    let rep = refdir::compare_to_reference(&run, &reference, &Tolerance::rel(rtol), "dmp");
    for (src, col, rel) in refdir::worst_by_source(&rep) {
        eprintln!("measured dmp vs {name}: {src}: worst {col} {rel:.2e} (rtol {rtol:e})");
    }
    assert!(
        rep.columns.iter().any(|c| c.source.starts_with("dump ")),
        "{name}: the reference has no dump"
    );
    assert!(rep.pass, "{name} differs from LAMMPS:\n{}", rep.render());
    let _ = std::fs::remove_dir_all(&run);
}

#[test]
fn miniusp2_small_vs_lammps() {
    equivalence("miniusp2");
}

/// Tablet particles convert to fluid (type 5, the tablet's mass) and the run stops at
/// `until_released`.
#[test]
fn miniusp2_conversion_small_vs_lammps() {
    equivalence("miniusp2_conv");
}

#[test]
fn colon_small_vs_lammps() {
    equivalence("colon");
}

#[test]
fn stirred_vessel_small_vs_lammps() {
    equivalence("stirred");
}

#[test]
fn tablet_in_still_fluid_small_vs_lammps() {
    equivalence("still");
}

/// decks/fragments/sink.in (`-var sink 1`, the default): the coarse fluid particle is mixed
/// with the k - 1 fine ones it stands for after every chunk, their drug pooled in the walls'
/// esph. On the small setting pushed to a fast release (D = 1e-2 m^2/s, 0.05 s, 10 chunks):
/// the sum of esph over every particle stays N0 = 582 (the pair styles' heating term moves it by
/// 2.4e-6; the step itself by round-off), the reservoir holds (k - 1) times the visible fluid's
/// drug after every step, and the release outruns the saturating deck (`-var sink 0`: 12.7 %
/// against 16.4 %, measured), whose fluid holds k = 79 times more drug per particle.
#[test]
fn sink_keeps_the_total_and_lifts_the_release() {
    let vars = [("D", "1e-2"), ("tablet_time", "0.05")];
    let released = |dir: &std::path::Path| -> f64 {
        let t = std::fs::read_to_string(dir.join("release.txt")).unwrap();
        let last = t.lines().rfind(|l| !l.starts_with('#')).unwrap();
        last.split_whitespace().nth(2).unwrap().parse().unwrap()
    };
    let log = |dir: &std::path::Path| std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    let d0 = run_deck_with("miniusp2", "sink0", &[vars[0], vars[1], ("sink", "0")]);
    let d1 = run_deck_with("miniusp2", "sink1", &vars);
    assert!(!log(&d0).contains("sink: step"), "sink 0 ran the sink step");
    let l1 = log(&d1);
    let k: f64 = l1
        .lines()
        .find_map(|l| l.strip_prefix("sink: k = "))
        .and_then(|r| r.split_whitespace().next())
        .expect("no `sink: k` line")
        .parse()
        .unwrap();
    assert!((k - 131442.0 / 1672.0).abs() < 1e-9, "k = {k}");
    // sink: step N fluid S reservoir R -> R' all T
    let steps: Vec<[f64; 4]> = l1
        .lines()
        .filter_map(|l| l.strip_prefix("sink: step "))
        .map(|r| {
            let w: Vec<&str> = r.split_whitespace().collect();
            let f = |i: usize| w[i].parse::<f64>().unwrap();
            [f(2), f(4), f(6), f(8)]
        })
        .collect();
    assert_eq!(steps.len(), 10, "{l1}");
    let n0 = 582.0;
    for (i, &[s, r, r1, t]) in steps.iter().enumerate() {
        assert!((t - n0).abs() < 1e-5, "step {i}: sum of esph {t}");
        assert!(
            (t - steps[0][3]).abs() < 1e-8 * n0,
            "step {i}: sum of esph {t}"
        );
        // after the step the fluid holds S' = (S + R)/k and the reservoir (k - 1) S'
        let s1 = (s + r) / k;
        assert!(
            (r1 - (k - 1.0) * s1).abs() < 1e-12 * n0,
            "step {i}: {r1} vs {s1}"
        );
        if let Some(next) = steps.get(i + 1) {
            // the walls' esph moves only by the pair styles' heating term between steps
            assert!(
                (next[1] - r1).abs() < 1e-6,
                "step {i}: reservoir {r1} -> {}",
                next[1]
            );
        }
    }
    let (f0, f1) = (released(&d0), released(&d1));
    assert!(f1 > 1.2 * f0, "released with the sink {f1}, without {f0}");
    for d in [d0, d1] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `dmp analyze release`, `shear` and `midplane` read LAMMPS's own outputs (fix ave/time file, log, dump).
#[test]
fn analyze_reads_lammps_outputs() {
    let r = root().join("reference/study/miniusp2");
    let out = temp("analyze");
    for src in ["release.txt", "log.lammps"] {
        let o = dmp()
            .args(["analyze", "release"])
            .arg(r.join(src))
            .args(["--t0", "90", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{src}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let csv = std::fs::read_to_string(out.join("release.csv")).unwrap();
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(
            rows[0],
            "t_s,tau,released_fraction,released_mass_kg,undissolved,stage"
        );
        assert!(rows.len() >= 3, "{src}: {csv}");
        // undissolved 582, stage 1
        assert!(rows[1].ends_with(",582,1"), "{src}: {}", rows[1]);
        assert!(out.join("release.png").exists() && out.join("release.svg").exists());
    }
    let o = dmp()
        .args(["analyze", "shear"])
        .arg(r.join("shear.dump"))
        .args(["--h", "0.0098", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("shear.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|w| w.parse().unwrap_or(f64::NAN))
        .collect();
    assert_eq!(last[3], 582.0, "{csv}");
    assert!(
        last[4] > 50.0 && last[5].is_finite() && last[5] >= 0.0,
        "{csv}"
    );
    // the mid-plane field of the stirred vessel, from LAMMPS's midplane.dump
    let o = dmp()
        .args(["analyze", "midplane"])
        .arg(root().join("reference/study/stirred/midplane.dump"))
        .args(["--bin", "0.004", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let so = String::from_utf8_lossy(&o.stdout);
    assert!(so.contains("jet off the blade tip"), "{so}");
    let csv = std::fs::read_to_string(out.join("midplane.csv")).unwrap();
    assert!(csv.starts_with("r_m,z_m,samples,u_r_m_s,u_z_m_s"), "{csv}");
    assert!(csv.lines().count() > 10, "{csv}");
    assert!(out.join("midplane.png").exists() && out.join("midplane.svg").exists());
    // fit from a points table
    let pts = out.join("pts.csv");
    let mut s = String::from("X,D,phi\n");
    for d in [8e-6f64, 8e-7, 8e-8] {
        s.push_str(&format!("0.35,{d},{}\n", 2.9e-3 * d.powf(0.61)));
        s.push_str(&format!("0.1,{d},{}\n", 2.3e-3 * d.powf(0.61)));
    }
    std::fs::write(&pts, s).unwrap();
    let o = dmp()
        .args(["analyze", "fit", "--points"])
        .arg(&pts)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(so.contains("alpha (common) = 0.6100"), "{so}");
    assert!(so.contains("best X = 0.35"), "{so}");
    assert!(out.join("fit.png").exists() && out.join("fit.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// The main job in its quick setting: the run, then release CSV/PNG, shear series and dump.
#[test]
fn study_main_job_quick() {
    let dir = temp("main");
    let out = dir.join("job");
    let o = dmp()
        .args(["study", "miniusp2", "--quick", "--out"])
        .arg(&out)
        .env("DMP_PROGRESS", "0.05")
        .output()
        .unwrap();
    // not on a terminal: progress lines on stderr (step, %, atom-steps/s, ETA) over the job
    let se = String::from_utf8_lossy(&o.stderr);
    let prog: Vec<&str> = se
        .lines()
        .filter(|l| l.starts_with("dmp progress: step "))
        .collect();
    assert!(!prog.is_empty(), "no progress lines: {se}");
    for l in &prog {
        assert!(
            l.contains(" %) [") && l.contains(" atom-steps/s, elapsed ") && l.contains(", ETA "),
            "{l}"
        );
        let head = &l[..l.find(" atom-steps/s").unwrap()];
        let rate: f64 = head.rsplit(' ').next().unwrap().parse().unwrap();
        assert!(rate > 0.0, "{l}");
    }
    let so = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{so}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(so.contains("output folder:"), "{so}");
    for f in [
        "release.csv",
        "release.png",
        "release.svg",
        "shear.csv",
        "shear.png",
        "ovito.dump",
        "paraview/ovito.pvd",
        "log.lammps",
        "summary.txt",
    ] {
        assert!(out.join(f).exists(), "missing {f}: {so}");
    }
    // the closing list names every file the job wrote
    let listed = so.lines().last().unwrap_or("");
    for e in std::fs::read_dir(&out).unwrap().flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        assert!(listed.contains(&n), "{n} not in the closing list: {listed}");
    }
    // the files hold what they claim, and agree with each other
    let csv = std::fs::read_to_string(out.join("release.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,tau,released_fraction,released_mass_kg,undissolved,stage")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|w| w.parse::<f64>().expect(l)).collect())
        .collect();
    assert!(rows.len() >= 2, "{csv}");
    for w in rows.windows(2) {
        assert!(w[1][0] > w[0][0], "time goes forward: {csv}");
        assert!(w[1][4] <= w[0][4], "particles only dissolve: {csv}");
    }
    for r in &rows {
        assert!(
            r.len() == 6 && (0.0..=1.0).contains(&r[2]) && r[3] >= 0.0,
            "{csv}"
        );
        assert!(r[4] <= 582.0 && r[4] >= 0.0, "{csv}");
    }
    let last = rows.last().unwrap();
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(
        summary.contains(&format!("released {:.2} %", 100.0 * last[2])),
        "summary vs release.csv {last:?}: {summary}"
    );
    assert!(
        summary.contains(&format!("{} tablet particles left", last[4])),
        "summary vs release.csv {last:?}: {summary}"
    );
    let snaps = dmp::compare::dumpread::read_dump(out.join("ovito.dump")).unwrap();
    assert!(!snaps.is_empty() && snaps[0].natoms > 582, "ovito.dump");
    for c in ["x", "y", "z"] {
        assert!(snaps[0].col(c).is_some(), "ovito.dump has no {c}");
    }
    let shear = std::fs::read_to_string(out.join("shear.csv")).unwrap();
    assert!(shear.lines().count() >= 2, "{shear}");
    for l in shear.lines().skip(1) {
        assert!(
            l.split(',').all(|w| w.parse::<f64>().is_ok() || w == "nan"),
            "{l}"
        );
    }
    for png in ["release.png", "shear.png"] {
        let b = std::fs::read(out.join(png)).unwrap();
        assert!(b.starts_with(b"\x89PNG"), "{png} is not a PNG");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every study reference was made from the wrapper deck, the study deck it includes and the
/// fragments that one includes, as committed now.
#[test]
fn study_references_are_fresh() {
    let mut stale = Vec::new();
    for name in ["miniusp2", "miniusp2_conv", "colon", "stirred", "still"] {
        let r = root().join("reference/study").join(name);
        for w in refdir::staleness(&root(), &r) {
            stale.push(format!("{name}: {w}"));
        }
        let source = std::fs::read_to_string(r.join("SOURCE")).unwrap();
        // the wrapper includes the real deck: its hash alone would not notice a change there
        assert!(
            source
                .lines()
                .filter(|l| l.starts_with("input: decks/"))
                .count()
                >= 1,
            "{name}: SOURCE lists no included deck:\n{source}"
        );
    }
    assert!(
        stale.is_empty(),
        "stale references (scripts/make-reference tests/decks/study/NAME.in -var decks {{repo}}/decks -var lib {{repo}}/decks/fragments):\n{}",
        stale.join("\n")
    );
}

/// `dmp study miniusp2 --resume DIR`: a job stopped in its dissolution phase (the
/// `--stop-after` hook sends the run SIGTERM as a batch scheduler would) and continued,
/// twice, ends with the release table, shear series, dumps, CSV files and summary of the
/// same job run without a stop, byte for byte (the summary's wall time aside); a job
/// continued from the spin-up's end likewise.
#[test]
fn study_resume_gives_the_uninterrupted_outputs() {
    let dir = temp("resume");
    let job = |out: &std::path::Path, extra: &[&str]| quick_job(out, "0.06", extra);
    let whole = dir.join("whole");
    let (code, err) = job(&whole, &[]);
    assert_eq!(code, Some(0), "{err}");
    // stopped at tablet-phase step >= 40, continued and stopped again at >= 150, continued
    let cut = dir.join("cut");
    let (code, err) = job(&cut, &["--stop-after", "40"]);
    assert_eq!(code, Some(3), "the job must stop: {err}");
    assert!(err.contains("--resume"), "{err}");
    assert!(!cut.join("summary.txt").exists());
    let (code, out) = resume_job(&cut, &["--stop-after", "150"]);
    assert_eq!(code, Some(3), "{out}");
    assert!(
        out.contains("continuing ") && out.contains(", chunk "),
        "{out}"
    );
    let (code, out) = resume_job(&cut, &[]);
    assert_eq!(code, Some(0), "{out}");
    // from the spin-up's end: the chunk checkpoints removed
    let early = dir.join("early");
    let (code, err) = job(&early, &["--stop-after", "30"]);
    assert_eq!(code, Some(3), "{err}");
    for f in ["ck0.restart", "ck1.restart"] {
        let _ = std::fs::remove_file(early.join("restart").join(f));
    }
    let (code, out) = resume_job(&early, &[]);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("the spin-up's end"), "{out}");
    let summary = |d: &std::path::Path| {
        let s = std::fs::read_to_string(d.join("summary.txt")).unwrap();
        s[s.find(';').expect("summary")..].to_string()
    };
    for d in [&cut, &early] {
        for f in [
            "release.txt",
            "release.csv",
            "shear.dump",
            "shear.csv",
            "ovito.dump",
        ] {
            same_output(&whole, d, f);
        }
        assert_eq!(summary(&whole), summary(d), "{}", d.display());
        assert!(
            !d.join("resume").exists(),
            "the continued run's folder is spliced in"
        );
    }
    // a finished job has nothing to continue
    let (code, out) = resume_job(&whole, &[]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("nothing to continue"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `dmp study miniusp2 --resume DIR` on a job stopped before its first dump frame: (a) at the
/// tablet phase's first checkpoint, with no dump snapshot or release row written yet (or one
/// cut short), and (b) in its spin-up, before any checkpoint. (a) continues from step 0, (b)
/// starts again from the beginning, saying so; both end with the outputs of the job run
/// without a stop, byte for byte. (The stops are made with `--stop-after 0` and the files the
/// job would not yet have written removed, as the resume test above removes checkpoints.)
#[test]
fn study_resume_of_a_job_stopped_before_its_first_dump_frame() {
    let dir = temp("resume-first-frame");
    let job = |out: &std::path::Path, extra: &[&str]| quick_job(out, "0.03", extra);
    let resume = |out: &std::path::Path| resume_job(out, &[]);
    let whole = dir.join("whole");
    let (code, err) = job(&whole, &[]);
    assert_eq!(code, Some(0), "{err}");
    let outputs = ["release.txt", "shear.dump", "ovito.dump"];

    // (a) stopped at the first chunk's start: only restart/ck1.restart (step 0) and the
    // spin-up's checkpoint written; the dumps empty, cut inside their first snapshot, or absent
    let first = dir.join("first");
    // polled every 5 ms the stop comes in the first chunk (21 steps), after its thermo row at
    // step 10, when restart/ck1.restart was written (at step 0); a loaded machine may let the
    // run reach the third chunk, which rewrites it: then again
    let ck1_step = |d: &std::path::Path| {
        let f = d.join("restart/ck1.restart");
        dmp::engine::setup::restart::load(f.to_str().unwrap())
            .map(|r| r.ntimestep)
            .unwrap_or(-1)
    };
    for attempt in 0.. {
        let _ = std::fs::remove_dir_all(&first);
        let o = dmp()
            .env("DMP_PROGRESS", "0.005")
            .args([
                "study",
                "miniusp2",
                "--quick",
                "--time",
                "0.03",
                "--no-progress",
            ])
            .arg("--out")
            .arg(&first)
            .args(["--stop-after", "10"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(3), "the job must stop: {o:?}");
        if ck1_step(&first) == 0 || attempt == 4 {
            break;
        }
    }
    assert_eq!(ck1_step(&first), 0, "ck1.restart must be the first chunk's");
    let _ = std::fs::remove_file(first.join("restart/ck0.restart"));
    std::fs::write(first.join("release.txt"), "").unwrap();
    let shear = std::fs::read_to_string(first.join("shear.dump")).unwrap();
    std::fs::write(first.join("shear.dump"), &shear[..shear.len().min(300)]).unwrap();
    std::fs::remove_file(first.join("ovito.dump")).unwrap();
    let (code, out) = resume(&first);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("tablet-phase step 0, chunk 1"), "{out}");

    // (b) stopped in the spin-up: no checkpoint, no tablet-phase output, a log cut short
    let spin = dir.join("spin");
    let (code, err) = job(&spin, &["--stop-after", "0"]);
    assert_eq!(code, Some(3), "{err}");
    for f in ["spinup.restart", "ck0.restart", "ck1.restart"] {
        let _ = std::fs::remove_file(spin.join("restart").join(f));
    }
    for f in outputs {
        let _ = std::fs::remove_file(spin.join(f));
    }
    let log = std::fs::read_to_string(spin.join("log.lammps")).unwrap();
    std::fs::write(
        spin.join("log.lammps"),
        &log[..log.find("Loop time").unwrap()],
    )
    .unwrap();
    let (code, out) = resume(&spin);
    assert_eq!(code, Some(0), "{out}");
    assert!(
        out.contains("the job stopped in its spin-up, before its first checkpoint; starting it again from the beginning"),
        "{out}"
    );
    for d in [&first, &spin] {
        for f in outputs.iter().chain(&["release.csv", "shear.csv"]) {
            same_output(&whole, d, f);
        }
        assert!(d.join("summary.txt").exists() && !d.join("resume").exists());
    }
    // started again: one log (no continuation appended), one job command line
    let n = |d: &std::path::Path| {
        let log = std::fs::read_to_string(d.join("log.lammps")).unwrap();
        (
            log.matches("Loop time of").count(),
            log.contains("dmp study --resume"),
        )
    };
    assert_eq!(n(&spin), n(&whole));
    let cmd = std::fs::read_to_string(spin.join("command.txt")).unwrap();
    assert_eq!(cmd.lines().count(), 1, "{cmd}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `dmp study batch`: two quick runs from one command, stopped in its first run (the
/// `--stop-after` hook, as SIGTERM) and continued with `--resume`: the summary table lists
/// both; the stopped and continued run's outputs are those of the same job run alone; the
/// run with the larger D stops early at `--until-released`; the same command again runs
/// nothing; another batch's arguments on the same folder are refused.
#[test]
fn study_batch_runs_resumes_and_summarizes() {
    let dir = temp("batch");
    let b = dir.join("b");
    let args = [
        "study",
        "batch",
        "--quick",
        "--scales",
        "4",
        "--D",
        "1e-4,4e-4",
        "--X",
        "0.35",
        "--time",
        "0.03",
        "--until-released",
        "0.0025",
        "--no-progress",
    ];
    let run = |extra: &[&str]| {
        let o = dmp().args(extra).output().unwrap();
        let text =
            String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
        (o.status.code(), text)
    };
    let out = b.to_str().unwrap();
    let mut first: Vec<&str> = args.to_vec();
    first.extend(["--out", out, "--stop-after", "40"]);
    let (code, text) = run(&first);
    assert_eq!(code, Some(3), "the batch must stop: {text}");
    assert!(text.contains("dmp study batch --resume"), "{text}");
    let (code, text) = run(&["study", "batch", "--no-progress", "--resume", out]);
    assert_eq!(code, Some(0), "{text}");
    assert!(
        text.contains("[1/2] s4_rpm50_X0.35_D1e-4: continuing from"),
        "{text}"
    );
    assert!(
        text.contains("[2/2] s4_rpm50_X0.35_D4e-4: starting"),
        "{text}"
    );
    // the summary: both runs done, the larger D released more, and stopped at 0.25 %
    let csv = std::fs::read_to_string(b.join("summary.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2, "{csv}");
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let f = |r: &Vec<&str>, n: &str| r[col(n)].parse::<f64>().unwrap();
    for r in &rows {
        assert_eq!(r[col("status")], "\"done\"", "{csv}");
        assert_eq!(r[col("engine")], "opt", "{csv}");
        assert_eq!(f(r, "lost"), 0.0, "{csv}");
    }
    let (slow, fast) = (&rows[0], &rows[1]);
    assert!(f(fast, "released") > f(slow, "released"), "{csv}");
    assert!(
        f(fast, "released") >= 0.0025 && f(fast, "t_end_s") < f(slow, "t_end_s"),
        "{csv}"
    );
    assert!(f(slow, "released") < 0.0025, "{csv}");
    let release = std::fs::read_to_string(b.join("s4_rpm50_X0.35_D4e-4/release.txt")).unwrap();
    let released: Vec<f64> = release
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().nth(2).unwrap().parse().unwrap())
        .collect();
    let n = released.len();
    assert!(
        released[n - 1] >= 0.0025 && released[..n - 1].iter().all(|r| *r < 0.0025),
        "stops at the first chunk past 0.25 %: {release}"
    );
    let md = std::fs::read_to_string(b.join("summary.md")).unwrap();
    assert!(md.contains("| 4 | 50 | 0.35 | 1e-4 | opt | done |"), "{md}");
    let fit = std::fs::read_to_string(b.join("fit.csv")).unwrap();
    assert!(
        fit.lines()
            .nth(1)
            .is_some_and(|l| l.starts_with("4,0.35,2,")),
        "{fit}"
    );
    for p in ["release.png", "fit.png"] {
        assert!(
            std::fs::read(b.join(p)).unwrap().starts_with(b"\x89PNG"),
            "{p}"
        );
    }
    // the stopped and continued run gives the outputs of the job run alone
    let single = dir.join("single");
    let (code, text) = run(&[
        "study",
        "miniusp2",
        "--quick",
        "--scale",
        "4",
        "--D",
        "1e-4",
        "--X",
        "0.35",
        "--time",
        "0.03",
        "--until-released",
        "0.0025",
        "--no-progress",
        "--out",
        single.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{text}");
    for file in ["release.txt", "shear.dump", "ovito.dump", "release.csv"] {
        assert!(
            std::fs::read(single.join(file)).unwrap()
                == std::fs::read(b.join("s4_rpm50_X0.35_D1e-4").join(file)).unwrap(),
            "{file} differs from the job's run alone"
        );
    }
    // the same command again: every run done, nothing run
    let mut again: Vec<&str> = args.to_vec();
    again.extend(["--out", out]);
    let (code, text) = run(&again);
    assert_eq!(code, Some(0), "{text}");
    assert!(
        text.contains("[1/2] s4_rpm50_X0.35_D1e-4: done")
            && text.contains("[2/2] s4_rpm50_X0.35_D4e-4: done"),
        "{text}"
    );
    // another batch on the same folder
    let (code, text) = run(&["study", "batch", "--quick", "--D", "2e-4", "--out", out]);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("holds another batch"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A batch run whose engine process is killed from outside (SIGTERM to the engine, not to the
/// batch) is stopped, not failed: the batch says how to continue, and `--resume` continues the
/// run from its restart file to the end.
#[test]
fn batch_run_killed_from_outside_is_resumable() {
    let dir = temp("batch-kill");
    let _ = std::fs::remove_dir_all(&dir);
    let run = dir.join("s4_rpm50_X0.35_D4e-4");
    let batch = dmp()
        .args([
            "study", "batch", "--scales", "4", "--D", "4e-4", "--X", "0.35",
        ])
        .args([
            "--time",
            "0.2",
            "--spinup",
            "0.05",
            "--chunk",
            "0.01",
            "--no-progress",
        ])
        .arg("--out")
        .arg(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // the engine: the process whose working folder is the run's, once the tablet phase has
    // a chunk checkpoint and dump frames on disk (a stop before the first frame is written
    // is not what this test is about)
    let size = |f: &str| std::fs::metadata(run.join(f)).map_or(0, |m| m.len());
    let engine = (0..1200).find_map(|_| {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if size("restart/ck0.restart") == 0 || size("ovito.dump") == 0 || size("shear.dump") == 0 {
            return None;
        }
        std::fs::read_dir("/proc").ok()?.flatten().find_map(|p| {
            let pid: i32 = p.file_name().to_str()?.parse().ok()?;
            let cwd = std::fs::read_link(p.path().join("cwd")).ok()?;
            (cwd == run && pid as u32 != batch.id()).then_some(pid)
        })
    });
    let pid = engine.expect("the run's engine process");
    // SAFETY: kill(2) on a process this test started (through the batch)
    unsafe { libc::kill(pid, libc::SIGTERM) };
    let out = batch.wait_with_output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        text.contains("stopped (the engine got signal 15)") && text.contains("--resume"),
        "{text}"
    );
    assert!(!run.join("failed.txt").exists(), "{text}");
    let o = dmp()
        .args(["study", "batch", "--no-progress", "--resume"])
        .arg(&dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}");
    assert!(text.contains("continuing from restart/"), "{text}");
    assert!(run.join("summary.txt").exists(), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
