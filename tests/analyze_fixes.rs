//! `dmp analyze shear`'s default h, the t90 of `dmp study batch --summary`, and `dmp analyze
//! fit` with one run, on small synthetic files written into a temporary folder (no run).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn temp(label: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-analyze-fixes-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .env("OMP_NUM_THREADS", "1")
        .args(args)
        .output()
        .unwrap()
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The shear fixture of `dmp analyze shear`'s unit tests.
fn shear_dump(gamma: f64) -> String {
    dmp::analyze::shear::simple_shear_dump(gamma)
}

fn shear_h(dir: &Path) -> String {
    let out = dir.join("out");
    let o = dmp(&[
        "analyze",
        "shear",
        dir.join("shear.dump").to_str().unwrap(),
        "--dt",
        "1e-4",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (so, se) = text(&o);
    assert!(o.status.success(), "{so}{se}");
    // a linear field: the estimate is exact whatever h
    let csv = std::fs::read_to_string(out.join("shear.csv")).unwrap();
    let mean: f64 = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(5)
        .unwrap()
        .parse()
        .unwrap();
    assert!((mean - 3.7).abs() < 1e-9, "{csv}");
    so
}

/// Without --h, `dmp analyze shear` takes the run's own fluid kernel: the pair_coeff of the
/// log beside the dump, else the mini-USP II deck's hF = 2.45e-3 × scale of its command.txt
/// (7.35 mm at scale 3, where 2.45 × the spun-up fluid's nearest-neighbour distance gave
/// 4.16 mm); 2.45 × the first snapshot's fluid spacing only without either.
#[test]
fn shear_default_h_is_the_runs_fluid_kernel() {
    let d = temp("shear");
    std::fs::write(d.join("shear.dump"), shear_dump(3.7)).unwrap();
    // nothing beside the dump: the spacing estimate, said to be one
    let so = shear_h(&d);
    assert!(
        so.contains("h = 2.4500e-3 m (2.45 x the first snapshot's median fluid spacing"),
        "{so}"
    );
    // a study job's command line: the deck's hF at its scale
    std::fs::write(
        d.join("command.txt"),
        "dmp -in miniusp2.in -log log.lammps -screen none -sf opt -var scale 3 -var spinup_time 0.5 -var D 0.0004 -var X 0.35 -var rpm 50\n",
    )
    .unwrap();
    let so = shear_h(&d);
    assert!(
        so.contains("h = 7.3500e-3 m (the deck's hF at scale 3"),
        "{so}"
    );
    // its log: the fluid/fluid pair_coeff as the input echo substituted it
    std::fs::write(
        d.join("log.lammps"),
        "pair_coeff      1*3 1*3 sph/taitwater/morris ${rho0} ${c0} ${mu} ${hF}\n\
         pair_coeff      1*3 1*3 sph/taitwater/morris 1000 0.5 0.001 ${hF}\n\
         pair_coeff      1*3 1*3 sph/taitwater/morris 1000 0.5 0.001 0.006\n\
         pair_coeff      1 4 sph/taitwater/morris 1000 0.5 0.001 0.0054\n",
    )
    .unwrap();
    let so = shear_h(&d);
    assert!(
        so.contains("h = 6.0000e-3 m (the fluid/fluid pair_coeff in"),
        "{so}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A run folder of a batch at scale 3 (dt 1.8e-4 s, release rows every 50 steps, chunks of
/// 278 steps) whose released fraction rises linearly, `per_step` a step, until its last step
/// `end` (a chunk's end): release.txt, a log with the spin-up and the tablet phase, and the
/// files of a finished job.
fn batch_run(dir: &Path, name: &str, per_step: f64, end: u64, stopped: bool) {
    let rd = dir.join(name);
    std::fs::create_dir_all(&rd).unwrap();
    let dt = 1.8e-4;
    let mut rel =
        String::from("# Time-averaged data for fix rel\n# TimeStep v_time v_released c_ntab\n");
    for s in (0..=end).step_by(50) {
        rel += &format!("{s} {} {} 582\n", s as f64 * dt, s as f64 * per_step);
    }
    std::fs::write(rd.join("release.txt"), rel).unwrap();
    let row = |s: u64| {
        format!(
            "  {s}  {}  28150  582  {}  3.3e-05\n",
            s as f64 * dt,
            s as f64 * per_step
        )
    };
    let last_chunk = end - 278;
    let mut log = String::from(
        "   Step          Time         Atoms        c_ntab       v_released       KinEng\n         0   0   28150   582   0   0\n      2778   0.50004   28150   582   0   3e-05\n\
         Loop time of 41.2 on 1 procs for 2778 steps with 28150 atoms\n\
         if \"${resume_loop} <= 0\" then \"reset_timestep 0\"\nreset_timestep 0\n",
    );
    log += "   Step          Time         Atoms        c_ntab       v_released       KinEng\n";
    log += &row(last_chunk);
    log += &row(last_chunk + 22);
    log += &row(end);
    log += "Loop time of 14.8 on 1 procs for 278 steps with 28150 atoms\n";
    if stopped {
        log += &format!(
            "miniusp2: released {} >= 0.9 at step {end}: stopping\n",
            end as f64 * per_step
        );
    }
    std::fs::write(rd.join("log.lammps"), log).unwrap();
    std::fs::write(
        rd.join("command.txt"),
        "dmp -in miniusp2.in -log log.lammps -screen none -sf opt -var scale 3 -var spinup_time 0.5 -var tablet_time 120 -var chunk_time 0.05 -var D 0.0001 -var X 0.35 -var rpm 50 -var until_released 0.9 -var out_every 50\n",
    )
    .unwrap();
    std::fs::write(
        rd.join("summary.txt"),
        format!(
            "wall time 100.0 s for {} steps; 0 atoms lost; released\n",
            2778 + end
        ),
    )
    .unwrap();
}

/// The t90 of a batch's summary: a run that stopped at `--until-released 0.9` between two
/// release rows (release.txt ends at 89.9 %, the run's last step, in its log, at 90.1 %) has
/// its t90, interpolated across the crossing; a run that never reached 90 % says "> t_end";
/// without the log, the crossing is not bracketed and the table says so ("> t_last").
#[test]
fn batch_t90_when_release_txt_ends_just_below_90() {
    let d = temp("t90");
    std::fs::write(
        d.join("batch.txt"),
        format!(
            "--scales\n3\n--D\n1e-4,2e-4\n--X\n0.35\n--until-released\n0.9\n--out\n{}\n",
            d.display()
        ),
    )
    .unwrap();
    // 90 % at step 15270 (t = 2.7486 s): rows at 15250 (89.88 %) and the stop at 15290
    batch_run(&d, "s3_rpm50_X0.35_D1e-4", 0.9 / 15270.0, 15290, true);
    // 40 % at the end (the run's longest time)
    batch_run(&d, "s3_rpm50_X0.35_D2e-4", 0.4 / 15290.0, 15290, false);
    let o = dmp(&["study", "batch", "--summary", d.to_str().unwrap()]);
    let (so, se) = text(&o);
    assert!(o.status.success(), "{so}{se}");
    let csv = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let f = |r: usize, n: &str| -> f64 {
        rows[r][head.iter().position(|h| *h == n).unwrap()]
            .parse()
            .unwrap()
    };
    assert!((f(0, "t90_s") - 15270.0 * 1.8e-4).abs() < 1e-9, "{csv}");
    assert!((f(0, "t_end_s") - 15290.0 * 1.8e-4).abs() < 1e-9, "{csv}");
    assert!(f(0, "released") > 0.9, "{csv}");
    assert!(f(1, "t90_s").is_nan() && f(1, "t50_s").is_nan(), "{csv}");
    let md = std::fs::read_to_string(d.join("summary.md")).unwrap();
    let line = |md: &str, k: usize| {
        md.lines()
            .filter(|l| l.starts_with("| 3 |"))
            .nth(k)
            .unwrap()
            .to_string()
    };
    assert!(line(&md, 0).contains(" | 2.749 | "), "{md}");
    assert!(line(&md, 1).contains(" | > 2.752 | > 2.752 | "), "{md}");
    // without the log the last row is the last word: 89.88 % at 2.745 s
    std::fs::remove_file(d.join("s3_rpm50_X0.35_D1e-4/log.lammps")).unwrap();
    let o = dmp(&["study", "batch", "--summary", d.to_str().unwrap()]);
    assert!(o.status.success());
    let md = std::fs::read_to_string(d.join("summary.md")).unwrap();
    assert!(line(&md, 0).contains(" | > 2.745 | "), "{md}");
    let help = text(&dmp(&["study", "batch", "--help"])).0;
    assert!(help.contains("> T"), "{help}");
    let _ = std::fs::remove_dir_all(&d);
}

/// `dmp analyze fit` with one run gives that run's mass flow and Pe (no usage text); the D
/// exponent needs two D at one X, which it says; an X with two D is fitted beside an X with one.
#[test]
fn fit_of_a_single_run() {
    let d = temp("fit");
    let write = |name: &str, rate: f64| {
        let mut s =
            String::from("# Time-averaged data for fix rel\n# TimeStep v_time v_released c_ntab\n");
        for k in 0..=20 {
            let t = 0.1 * k as f64;
            s += &format!("{} {t} {} 582\n", 100 * k, rate * t);
        }
        let p = d.join(name);
        std::fs::write(&p, s).unwrap();
        p.to_str().unwrap().to_string()
    };
    let a = write("a.txt", 0.1);
    let out = d.join("out");
    let o = dmp(&[
        "analyze",
        "fit",
        "--run",
        "0.35",
        "1e-4",
        &a,
        "--out",
        out.to_str().unwrap(),
    ]);
    let (so, se) = text(&o);
    assert!(o.status.success(), "{so}{se}");
    assert!(!so.contains("Usage") && !se.contains("Usage"), "{so}{se}");
    // 10 % of 566 mg a second
    assert!(
        so.contains("run X = 0.35, D = 1e-4 m^2/s: Pe = 7.5000e0, phi* = 5.6600e-5 kg/s"),
        "{so}"
    );
    assert!(
        so.contains("X = 0.35: no fit phi* = eps D^alpha: 1 run(s) at one D only"),
        "{so}"
    );
    let pts = std::fs::read_to_string(out.join("fit_points.csv")).unwrap();
    assert_eq!(pts.lines().count(), 2, "{pts}");
    // two D at X = 0.35, one at X = 0.6: the fit of 0.35, the note on 0.6
    let b = write("b.txt", 0.1 * 2f64.powf(0.61));
    let c = write("c.txt", 0.2);
    let o = dmp(&[
        "analyze",
        "fit",
        "--run",
        "0.35",
        "1e-4",
        &a,
        "--run",
        "0.35",
        "2e-4",
        &b,
        "--run",
        "0.6",
        "1e-4",
        &c,
        "--out",
        out.to_str().unwrap(),
    ]);
    let (so, se) = text(&o);
    assert!(o.status.success(), "{so}{se}");
    assert!(so.contains("alpha (common) = 0.6100"), "{so}");
    assert!(so.contains("X = 0.6: no fit"), "{so}");
    let _ = std::fs::remove_dir_all(&d);
}
