//! The fast engine (`-sf opt`) against the exact one, on every equivalence deck:
//! - thermo within 1e-9 relative (no absolute floor) of the exact run after its <= 200 steps;
//! - a 1-thread and a 2-thread opt run give byte-identical logs (timings aside), dumps and
//!   written files;
//! - the log says which loop each pair style ran.
//!
//! Both engines keep LAMMPS's setup quirk (a run's first force evaluation uses the ghosts'
//! old `vest`): the opt loops see each pair once from the half list, as the exact loop does,
//! so every row of every run is compared, setup rows included.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::log_body;

const DECKS: &[&str] = &[
    "adapt_bond.in",
    "adapt_pair.in",
    "ave_time_vector.in",
    "bond_local.in",
    "cavity.in",
    "cavity_corners.in",
    "chunk_bins3d.in",
    "chunk_poiseuille.in",
    "chunk_reduce.in",
    "chunk_soft2d.in",
    "comm_bond_cutoff.in",
    "dambreak3d.in",
    "fused_heat_types.in",
    "heat2d.in",
    "heat3d.in",
    "hybrid_trim_own_cutoff.in",
    "langevin.in",
    "langevin2d.in",
    "lj_cut.in",
    "lost_atoms.in",
    "lsm_block.in",
    "lsm_dissolve.in",
    "membrane.in",
    "morse.in",
    "msd.in",
    "paddle.in",
    "pe_atom.in",
    "random_atom.in",
    "random_fix.in",
    "region_move.in",
    "rigid_langevin.in",
    "rigid_press.in",
    "rigid_press2d.in",
    "shock2d.in",
    "shock2d_twotype.in",
    "sphlj.in",
    "sphlj_types3d.in",
    "stress_heat2d.in",
    "stress_periodic.in",
    "stress_sph.in",
    "taitbox_dtreset.in",
    "temp_berendsen.in",
    "temp_rescale.in",
    "thermo_norm_ext.in",
    "thermo_wildcard.in",
    "vector_var.in",
    "virial_schedule.in",
    "wall_harmonic.in",
    "wall_lj.in",
    "wall_reflect.in",
    "wall_region.in",
    "wall_region_shapes.in",
    "wall_virial.in",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `deck_text` in a fresh folder with `threads` threads and extra arguments.
fn run(label: &str, deck: &str, deck_text: &str, threads: usize, extra: &[&str]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dmp-opt-{}-{label}-{deck}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join(deck), deck_text).expect("write deck");
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args([
            "-in",
            deck,
            "-log",
            "log.lammps",
            "-screen",
            "none",
            "-var",
            "lib",
        ])
        .arg(root().join("decks/fragments"))
        .args(extra)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("start dmp");
    assert!(
        out.status.success(),
        "{label} {deck} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

fn compare_logs(a: &Path, b: &Path, what: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["compare", "--logs"])
        .arg(a)
        .arg(b)
        .args(["--rtol", "1e-9", "--atol", "0"])
        .output()
        .expect("start dmp compare");
    assert!(
        out.status.success(),
        "{what}: opt and exact differ by more than 1e-9:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The opt run's thermo within 1e-9 of the exact run's (`compare_logs` on copies of both
/// logs); both run folders are removed after.
fn agrees_with_exact(exact: PathBuf, opt: PathBuf, what: &str) {
    let (la, lb) = (exact.join("log.cmp"), opt.join("log.cmp"));
    std::fs::copy(exact.join("log.lammps"), &la).expect("copy");
    std::fs::copy(opt.join("log.lammps"), &lb).expect("copy");
    compare_logs(&la, &lb, what);
    for d in [exact, opt] {
        let _ = std::fs::remove_dir_all(d);
    }
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "log.lammps" && !n.ends_with(".in"))
        .collect();
    v.sort();
    v
}

fn check(deck: &str) {
    let text = std::fs::read_to_string(root().join("tests/decks/equiv").join(deck)).expect("deck");
    let exact = run("exact", deck, &text, 1, &[]);
    let opt1 = run("opt1", deck, &text, 1, &["-sf", "opt"]);
    let opt2 = run("opt2", deck, &text, 2, &["-sf", "opt"]);

    // thread-count independence: everything but timings byte for byte
    assert_eq!(
        log_body(&opt1),
        log_body(&opt2),
        "{deck}: -sf opt log differs between 1 and 2 threads"
    );
    let names = files(&opt1);
    assert_eq!(names, files(&opt2), "{deck}: different output files");
    for n in &names {
        let a = std::fs::read(opt1.join(n)).expect("read");
        let b = std::fs::read(opt2.join(n)).expect("read");
        assert!(
            a == b,
            "{deck}: {n} differs between 1 and 2 threads under -sf opt"
        );
    }
    assert!(
        log_body(&opt1).contains("dmp -sf opt: pair loops:"),
        "{deck}: the log does not say which loops ran"
    );

    // accuracy against the exact engine
    let _ = std::fs::remove_dir_all(opt2);
    agrees_with_exact(exact, opt1, deck);
}

#[test]
fn opt_matches_exact_and_is_thread_count_independent() {
    let mut failures = Vec::new();
    for deck in DECKS {
        if let Err(e) = std::panic::catch_unwind(|| check(deck)) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{deck}: {msg}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_equivalence_deck_is_listed() {
    let mut on_disk: Vec<String> = std::fs::read_dir(root().join("tests/decks/equiv"))
        .expect("equiv decks")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".in"))
        .collect();
    on_disk.sort();
    let listed: Vec<String> = DECKS.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        on_disk, listed,
        "tests/opt.rs must run every equivalence deck"
    );
}

#[test]
fn suffix_command_and_errors() {
    let deck = "units lj\natom_style sph\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n\
                lattice sc 1.0\ncreate_atoms 1 box\nmass 1 1.0\nset group all sph/rho 1.0\n\
                suffix opt\npair_style sph/taitwater/morris\npair_coeff * * 1.0 1.0 0.1 1.3\n\
                suffix off\nfix 1 all sph\nrun 2\n";
    let dir = run("suffix", "suffix.in", deck, 1, &[]);
    let log = log_body(&dir);
    assert!(
        log.contains("sph/taitwater/morris: opt (newton half list, f64x4, coloured chunks)"),
        "{log}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // a suffix dmp has no engine for is one clear line, not a panic
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["-sf", "gpu", "-in", "/dev/null", "-log", "none"])
        .output()
        .expect("start dmp");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no GPU engine"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// Under `check no` the opt engine leaves out a scheduled build when no atom moved half the
/// skin or left the box (`run.rs`, `opt_build_needless`): fewer builds, the log says how many,
/// and the thermo still agrees with the exact engine (which builds on every scheduled step);
/// an atom out of the box still forces the build, so atoms are lost on the same steps.
#[test]
fn opt_leaves_out_needless_scheduled_builds() {
    let builds = |dir: &Path| -> u64 {
        let log = std::fs::read_to_string(dir.join("log.lammps")).expect("log");
        log.lines()
            .filter_map(|l| l.strip_prefix("Neighbor list builds = "))
            .map(|n| n.trim().parse::<u64>().expect("count"))
            .sum()
    };
    for deck in ["heat3d.in", "lost_atoms.in"] {
        let text =
            std::fs::read_to_string(root().join("tests/decks/equiv").join(deck)).expect("deck");
        let exact = run("nb-exact", deck, &text, 1, &[]);
        let opt = run("nb-opt", deck, &text, 1, &["-sf", "opt"]);
        let log = std::fs::read_to_string(opt.join("log.lammps")).expect("log");
        let (be, bo) = (builds(&exact), builds(&opt));
        if deck == "heat3d.in" {
            assert!(bo < be, "{deck}: opt built {bo} times, exact {be}");
            assert!(log.contains("scheduled builds left out"), "{log}");
        }
        assert!(bo <= be, "{deck}: opt built {bo} times, exact {be}");
        agrees_with_exact(exact, opt, deck);
    }
}

/// A full list built beside the half one holds only the type pairs its readers take
/// (`PairStyle::full_pair`): here `soft` on 1-2 only, in a block that is mostly type 1, so the
/// opt run's list total (half + full) stays close to the exact run's (half only), and the
/// thermo still agrees.
#[test]
fn full_list_beside_half_holds_only_its_readers_pairs() {
    let deck = "units si\natom_style sph\ndimension 3\nboundary p p p\n\
                lattice sc 0.01\nregion b block 0 8 0 8 0 8\ncreate_box 2 b\n\
                create_atoms 1 box\nregion s block 3 5 3 5 3 5\nset region s type 2\n\
                mass * 1e-3\nset group all sph/rho 1000.0\nvelocity all create 1.0 4928 \
                loop geom\npair_style hybrid/overlay sph/taitwater/morris soft 0.012\n\
                pair_coeff * * sph/taitwater/morris 1000.0 1.0 1e-3 0.025\n\
                pair_coeff 1 2 soft 1e-6 0.012\nneighbor 0.002 bin\nfix 1 all sph\n\
                timestep 1e-4\nthermo 10\nthermo_style custom step ke press\nrun 40\n";
    let total = |dir: &Path| -> u64 {
        let log = std::fs::read_to_string(dir.join("log.lammps")).expect("log");
        log.lines()
            .filter_map(|l| l.strip_prefix("Total # of neighbors = "))
            .map(|n| n.trim().parse::<u64>().expect("count"))
            .next_back()
            .expect("neighbor total")
    };
    let exact = run("fp-exact", "fp.in", deck, 1, &[]);
    let opt = run("fp-opt", "fp.in", deck, 1, &["-sf", "opt"]);
    let (te, to) = (total(&exact), total(&opt));
    assert!(
        to >= te && to * 10 <= te * 12,
        "opt list total {to} against the half list's {te}"
    );
    agrees_with_exact(exact, opt, "fp.in");
}

/// `-sf opt` splits each list row at each build into the neighbours within the cutoff plus a
/// margin and the rest, and walks only the first part until an atom has moved half the
/// margin; then whole rows until the next build. Here the atoms move far enough between
/// builds that the near parts expire: the opt run still agrees with the exact one.
#[test]
fn near_parts_expire_between_builds_and_the_run_still_matches_exact() {
    for deck in ["shock2d.in", "dambreak3d.in"] {
        let text =
            std::fs::read_to_string(root().join("tests/decks/equiv").join(deck)).expect("deck");
        let exact = run("near-exact", deck, &text, 1, &[]);
        let opt = run("near-opt", deck, &text, 1, &["-sf", "opt"]);
        let log = std::fs::read_to_string(opt.join("log.lammps")).expect("log");
        let expired: u64 = log
            .lines()
            .filter_map(|l| l.split("whole rows walked after ").nth(1))
            .filter_map(|r| r.split_whitespace().next()?.parse::<u64>().ok())
            .sum();
        assert!(expired > 0, "{deck}: the near parts never expired\n{log}");
        agrees_with_exact(exact, opt, deck);
    }
}
