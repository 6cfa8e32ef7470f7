//! `pair_style` before `create_box`, then `pair_coeff` (lmp accepts it: a style sizes its
//! per-type tables at its first pair_coeff): every pair style runs, and gives the same thermo
//! output as with `pair_style` after the box, which the equivalence suite holds to lmp.

use std::process::Command;

const STYLES: &[(&str, &str)] = &[
    ("sph/taitwater", "pair_coeff * * 1.0 1.0 0.1 1.5"),
    ("sph/taitwater/morris", "pair_coeff * * 1.0 1.0 0.1 1.5"),
    ("sph/rhosum 1", "pair_coeff * * 1.5"),
    ("sph/heatconduction", "pair_coeff * * 1.0 1.5"),
    ("sph/idealgas", "pair_coeff * * 0.1 1.5"),
    ("sph/lj", "pair_coeff * * 0.1 1.5"),
    ("zero 1.0", "pair_coeff * *"),
    ("soft 1.0", "pair_coeff * * 1.0"),
    (
        "hybrid/overlay sph/rhosum 1 sph/taitwater",
        "pair_coeff * * sph/rhosum 1.5\npair_coeff * * sph/taitwater 1.0 1.0 0.1 1.5",
    ),
    (
        "hybrid sph/taitwater zero 1.0",
        "pair_coeff 1 1 sph/taitwater 1.0 1.0 0.1 1.5\npair_coeff 1 2 zero\npair_coeff 2 2 zero",
    ),
];

fn deck(style: &str, coeff: &str, before: bool) -> String {
    let p = format!("pair_style {style}\n");
    format!(
        "dimension 2\nunits lj\natom_style sph\n{}lattice sq 1.0\nregion box block 0 4 0 4 -0.5 0.5\ncreate_box 2 box\ncreate_atoms 1 box\nmass * 1.0\nset group all sph/rho 1.0\nset group all sph/e 1.0\nset group all sph/cv 1.0\nset atom 3*5 type 2\n{}{coeff}\nvelocity all create 0.1 4928\nfix 1 all sph\nthermo 5\nrun 10\n",
        if before { p.as_str() } else { "" },
        if before { "" } else { p.as_str() },
    )
}

fn thermo(dir: &std::path::Path, text: &str, label: &str) -> String {
    std::fs::write(dir.join("in.deck"), text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(dir)
        .args(["-in", "in.deck", "-log", "none"])
        .output()
        .expect("run dmp");
    let s = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{label}: {}{s}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t: Vec<&str> = s
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("Step"))
        .take_while(|l| !l.starts_with("Loop time"))
        .collect();
    assert!(t.len() >= 4, "{label}: no thermo in\n{s}");
    t.join("\n")
}

#[test]
fn pair_style_before_the_box_works_as_after_it() {
    let dir = tempfile::tempdir().unwrap();
    for (style, coeff) in STYLES {
        let a = thermo(dir.path(), &deck(style, coeff, true), style);
        let b = thermo(dir.path(), &deck(style, coeff, false), style);
        assert_eq!(a, b, "{style}: pair_style before create_box differs");
    }
}
