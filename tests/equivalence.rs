//! Equivalence with LAMMPS: each deck under tests/decks/equiv/ runs on the native engine and
//! its thermo (every column, every output step, every run) and its dumps (every column, atoms
//! matched by id) and its text outputs must match the committed output of the pinned LAMMPS in
//! reference/equiv/<deck>/ within rtol 1e-12 of each column's magnitude (no absolute floor).
//! With DMP_LMP set (scripts/test sets it), the live lmp is also run and checked against the
//! same references, so they are proven to still hold.

use dmp::compare::diff::Tolerance;
use dmp::compare::refdir;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_in_temp(program: &Path, deck: &str, label: &str) -> PathBuf {
    let src = root().join("tests/decks/equiv").join(deck);
    let dir = std::env::temp_dir().join(format!("dmp-equiv-{label}-{}-{deck}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::copy(&src, dir.join(deck)).expect("copy deck");
    let out = Command::new(program)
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
        // decks that include a reusable fragment find it through `lib` (decks/fragments/)
        .arg(root().join("decks/fragments"))
        .env("OMP_NUM_THREADS", "1")
        .output()
        .expect("start engine");
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    assert!(
        out.status.success(),
        "{label} failed on {deck}:\n{}\n{}\n--- log tail ---\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
        log.lines()
            .rev()
            .take(15)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("\n")
    );
    dir
}

/// Compare a run directory with the reference directory at the suite's tolerance (see
/// `Tolerance`, `refdir::suite_rtol`); panics with the report on mismatch, prints the worst
/// difference of each file on success (`--nocapture` shows them).
fn check_against_reference(run: &Path, reference: &Path, what: &str) {
    let rtol = refdir::suite_rtol(reference);
    let rep = refdir::compare_to_reference(run, reference, &Tolerance::rel(rtol), what);
    for (src, col, rel) in refdir::worst_by_source(&rep) {
        eprintln!(
            "measured {what} vs {}: {src}: worst {col} {rel:.2e} (rtol {rtol:e})",
            reference.display()
        );
    }
    assert!(
        rep.pass,
        "{what} differs from the LAMMPS reference in {}:\n{}",
        reference.display(),
        rep.render()
    );
}

fn equivalence(deck: &str) {
    let name = deck.trim_end_matches(".in");
    let reference = root().join("reference/equiv").join(name);
    assert!(
        reference.join("log.lammps").exists(),
        "no reference for {deck}: run scripts/make-reference"
    );
    let dir = run_in_temp(Path::new(env!("CARGO_BIN_EXE_dmp")), deck, "dmp");
    check_against_reference(&dir, &reference, "dmp");
    let _ = std::fs::remove_dir_all(&dir);
    if let Ok(lmp) = std::env::var("DMP_LMP") {
        if Path::new(&lmp).exists() {
            let dir = run_in_temp(Path::new(&lmp), deck, "lmp");
            check_against_reference(&dir, &reference, "live lmp");
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

macro_rules! deck_tests {
    ($($t:ident => $f:literal),* $(,)?) => { $( #[test] fn $t() { equivalence($f); } )* };
}

deck_tests! {
    heat_conduction_2d => "heat2d.in",
    heat_conduction_3d => "heat3d.in",
    shock_tube_2d => "shock2d.in",
    shock_tube_2d_two_types => "shock2d_twotype.in",
    lid_driven_cavity => "cavity.in",
    dam_break_3d => "dambreak3d.in",
    tait_box_dt_reset => "taitbox_dtreset.in",
    sph_lj_fluid => "sphlj.in",
    sph_lj_two_types_3d_rows_in_list_order => "sphlj_types3d.in",
    lsm_block_in_fluid => "lsm_block.in",
    lsm_dissolve_loop => "lsm_dissolve.in",
    membrane_ring_band => "membrane.in",
    paddle_noslip_and_stock => "paddle.in",
    virial_tallied_on_reading_steps => "virial_schedule.in",
    random_drawn_for_fix_groups => "random_fix.in",
    pe_atom_soft_bond_hybrid_periodic => "pe_atom.in",
    random_normal_atom_and_equal_streams => "random_atom.in",
    chunk_sph_channel_profiles => "chunk_poiseuille.in",
    chunk_soft_2d_bins_molecule_type => "chunk_soft2d.in",
    chunk_soft_3d_bins => "chunk_bins3d.in",
    chunk_reduce_sum_min_max => "chunk_reduce.in",
    lj_cut_shift_arithmetic_mixing => "lj_cut.in",
    morse_shift_two_types => "morse.in",
    wall_harmonic_edges_energy => "wall_harmonic.in",
    wall_lj93_lj126_variable => "wall_lj.in",
    wall_reflect_edge_const_variable => "wall_reflect.in",
    temp_rescale_ramp_and_variable => "temp_rescale.in",
    temp_berendsen_group => "temp_berendsen.in",
    langevin_scale_zero_tally => "langevin.in",
    langevin_2d_group_dump => "langevin2d.in",
    atoms_lost_from_a_periodic_box => "lost_atoms.in",
    msd_com_average_periodic => "msd.in",
    rigid_and_addforce_virial_in_pressure => "rigid_press.in",
    rigid_virial_in_2d_pressure => "rigid_press2d.in",
    rigid_langevin_half_step_omega_image_temperature => "rigid_langevin.in",
    cavity_coincident_none_pairs => "cavity_corners.in",
    wall_virial_with_fix_modify => "wall_virial.in",
    adapt_pair_soft_lj_reset_scale => "adapt_pair.in",
    adapt_morse_and_bond_hybrid => "adapt_bond.in",
    vector_variables_elementwise_random => "vector_var.in",
    thermo_custom_wildcards_expanded => "thermo_wildcard.in",
    thermo_norm_by_each_outputs_extensivity => "thermo_norm_ext.in",
    ave_time_mode_vector_files => "ave_time_vector.in",
    bond_local_reduce_nbond_atom => "bond_local.in",
    region_move_rotate_and_fix_move => "region_move.in",
    wall_region_moving_rotating_obstacle => "wall_region.in",
    wall_region_block_sphere_cylinder => "wall_region_shapes.in",
    comm_cutoff_from_bond_lengths => "comm_bond_cutoff.in",
    stress_atom_morris_soft_bonds => "stress_sph.in",
    stress_atom_hybrid_heatconduction_2d => "stress_heat2d.in",
    hybrid_tait_heat_three_types_cutoffs => "fused_heat_types.in",
    hybrid_sub_style_list_own_cutoff => "hybrid_trim_own_cutoff.in",
    stress_atom_periodic_soft_bonds_chunks => "stress_periodic.in",
}

/// The ghost cutoff with bonds as lmp's Comm::get_comm_cutoff: without a pair style the
/// bond-length estimate widens it (the same Nghost as lmp), with a short pair cutoff it is
/// lmp's warning, printed as often as lmp prints it on this deck (init and setup of run 2).
#[test]
fn comm_cutoff_warning_and_ghosts_as_lmp() {
    let deck = "comm_bond_cutoff.in";
    let dir = run_in_temp(Path::new(env!("CARGO_BIN_EXE_dmp")), deck, "dmp-comm");
    let ours = std::fs::read_to_string(dir.join("log.lammps")).expect("dmp log");
    let _ = std::fs::remove_dir_all(&dir);
    let lmp = std::fs::read_to_string(root().join("reference/equiv/comm_bond_cutoff/log.lammps"))
        .expect("reference log");
    let warning = "WARNING: Communication cutoff 1.3 is shorter than a bond length based estimate of 4.05. This may lead to errors.";
    assert_eq!(lmp.matches(warning).count(), 2, "the reference's warnings");
    assert_eq!(ours.matches(warning).count(), 2, "dmp's warnings:\n{ours}");
    let nghost = |log: &str| -> Vec<String> {
        log.lines()
            .filter(|l| l.starts_with("Nghost:"))
            .map(|l| l.split_whitespace().nth(1).unwrap_or("").to_string())
            .collect()
    };
    assert_eq!(
        nghost(&ours),
        nghost(&lmp),
        "Nghost per run (lmp: {:?})",
        nghost(&lmp)
    );
    assert_eq!(nghost(&lmp), ["3", "1"]);
}

/// Every reference was made from the deck (and the files it includes or reads) as committed now.
#[test]
fn references_are_fresh() {
    let mut stale = Vec::new();
    let mut n = 0;
    for e in std::fs::read_dir(root().join("reference/equiv"))
        .unwrap()
        .flatten()
    {
        n += 1;
        for w in refdir::staleness(&root(), &e.path()) {
            stale.push(format!("{}: {w}", e.path().display()));
        }
    }
    assert!(n >= 20, "{n} references");
    assert!(
        stale.is_empty(),
        "stale references (run scripts/make-reference on the deck):\n{}",
        stale.join("\n")
    );
}

/// The full LAMMPS cavity example (decks/examples/cavity_flow.in, 20 steps): its `pair_coeff 2 3
/// none` pairs stay in sph/taitwater/morris's skip list in LAMMPS with a cutsq that is never set,
/// so lmp's c_esph depends on uninitialised memory (the wall and driver atoms sharing the top
/// corners interact when that memory holds a tiny positive number, as it does in a plain run).
/// Shown with glibc's MALLOC_PERTURB_: with fresh memory zeroed (255) lmp prints dmp's thermo
/// exactly; filled with 0x3f bytes (192: cutsq 4.8e-4) it prints something else again.
#[test]
fn cavity_none_pairs_read_uninitialised_memory_in_lmp() {
    let Some(lmp) = std::env::var("DMP_LMP")
        .ok()
        .filter(|p| Path::new(p).exists())
    else {
        eprintln!("DMP_LMP not set: skipped");
        return;
    };
    let deck = std::fs::read_to_string(root().join("decks/examples/cavity_flow.in")).unwrap();
    let deck: String = deck
        .lines()
        .filter(|l| !l.starts_with("dump"))
        .map(|l| {
            if l.starts_with("run") {
                "run 20".to_string()
            } else if l.starts_with("thermo ") {
                "thermo 10".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dir = std::env::temp_dir().join(format!("dmp-cavity-none-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("c.in"), deck + "\n").unwrap();
    let rows = |program: &str, perturb: Option<&str>| -> Vec<String> {
        let mut c = Command::new(program);
        c.current_dir(&dir)
            .args(["-in", "c.in", "-log", "none", "-screen", "out.txt"])
            .env("OMP_NUM_THREADS", "1");
        if let Some(p) = perturb {
            c.env("MALLOC_PERTURB_", p);
        }
        let out = c.output().expect("run");
        assert!(out.status.success(), "{program}: {out:?}");
        let text = std::fs::read_to_string(dir.join("out.txt")).unwrap();
        // step and c_esph of the thermo rows
        text.lines()
            .skip_while(|l| !l.trim_start().starts_with("Step"))
            .skip(1)
            .take_while(|l| !l.starts_with("Loop time"))
            .map(|l| l.split_whitespace().take(2).collect::<Vec<_>>().join(" "))
            .collect()
    };
    let dmp = rows(env!("CARGO_BIN_EXE_dmp"), None);
    assert_eq!(dmp.len(), 3, "{dmp:?}");
    assert_eq!(rows(&lmp, Some("255")), dmp, "lmp with zeroed fresh memory");
    assert_ne!(
        rows(&lmp, Some("192")),
        dmp,
        "lmp with 0x3f-filled fresh memory"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
