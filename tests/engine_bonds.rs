//! Bonds, special lists, pair soft and fix bond/break, pinned to LAMMPS 22 Jul 2025 numbers.
//! Decks are in tests/decks/bonds/ (in.b1 = spec-checks/in.b1, in.b3/in.b4 = 1-3 weighting,
//! in.bb2 = spec-checks/in.bb with %.17g thermo, in.delete_bonds). The commands the engine
//! does not have yet in this harness (group, set, velocity) are applied to the Sim directly.

#![allow(clippy::excessive_precision)]

use dmp::engine::system::atoms::Bond;
use dmp::engine::{NativeEngine, Sim};
use dmp::input::boundary::{CommandCtx, Engine};
use dmp::input::variables::Variables;
use dmp::output::{Output, SharedBuf};

struct H {
    e: NativeEngine,
    vars: Variables,
    buf: SharedBuf,
    out: Output,
}

impl H {
    fn new() -> H {
        let buf = SharedBuf::default();
        H {
            e: NativeEngine { sim: Sim::new() },
            vars: Variables::new(),
            out: Output::capture(buf.clone()),
            buf,
        }
    }
    fn sim(&mut self) -> &mut Sim {
        &mut self.e.sim
    }
    fn try_cmd(&mut self, line: &str) -> Result<(), String> {
        let w: Vec<String> = line.split_whitespace().map(|s| s.to_string()).collect();
        let sim = &mut self.e.sim;
        match (w[0].as_str(), w.get(1).map(|s| s.as_str())) {
            ("group", _) => {
                // group NAME type T
                let g = sim.groups.find_or_create(&w[1]).unwrap();
                let t: usize = w[3].parse().unwrap();
                for i in 0..sim.atoms.nlocal {
                    if sim.atoms.typ[i] == t {
                        sim.atoms.mask[i] |= 1 << g;
                    }
                }
                return Ok(());
            }
            ("set", Some(which)) => {
                let id = &w[2];
                let (key, v): (&str, f64) = (&w[3], w[4].parse().unwrap());
                for i in 0..sim.atoms.nlocal {
                    if which == "group" || sim.atoms.tag[i].to_string() == *id {
                        match key {
                            "sph/rho" => sim.atoms.rho[i] = v,
                            "vx" => sim.atoms.v[i][0] = v,
                            _ => panic!("set {key}"),
                        }
                    }
                }
                return Ok(());
            }
            ("velocity", _) => {
                sim.atoms.v.iter_mut().for_each(|v| *v = [0.0; 3]);
                return Ok(());
            }
            _ => {}
        }
        let mut ctx = CommandCtx {
            vars: &mut self.vars,
            out: &mut self.out,
            file: "test",
            line: 0,
            skiprun: false,
        };
        match self.e.command(&w[0], &w[1..], &mut ctx) {
            Ok(true) => Ok(()),
            Ok(false) => Err(format!("unknown command {}", w[0])),
            Err(e) => Err(e.msg),
        }
    }
    fn cmd(&mut self, line: &str) {
        if let Err(e) = self.try_cmd(line) {
            panic!("{line}: {e}");
        }
    }
    fn deck(&mut self, text: &str) {
        for l in text.lines() {
            let l = l.split('#').next().unwrap().trim();
            if !l.is_empty() {
                self.cmd(l);
            }
        }
    }
    fn f_of(&mut self, tag: i64) -> [f64; 3] {
        let i = self.sim().atoms.local_of(tag).unwrap();
        self.sim().atoms.f[i]
    }
    fn text(&self) -> String {
        self.buf.text()
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300) || (a - b).abs() < 1e-12
}

const CHAIN: &str = "
dimension 2
units si
atom_style hybrid sph bond
boundary f f p
region box block 0 1 0 1 -0.01 0.01 units box
create_box 2 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 10
create_atoms 2 single 0.3 0.5 0 units box
create_atoms 2 single 0.4 0.5 0 units box
create_atoms 2 single 0.5 0.5 0 units box
create_atoms 2 single 0.6 0.5 0 units box
create_atoms 2 single 0.7 0.5 0 units box
create_atoms 1 single 0.5 0.58 0 units box
mass 1 1.0
mass 2 2.0
set group all sph/rho 1000.0
group solid type 2
bond_style harmonic
bond_coeff 1 100.0 0.09
pair_style hybrid/overlay sph/taitwater/morris soft 0.15
pair_coeff * * sph/taitwater/morris 1000.0 10.0 0.1 0.45
pair_coeff * * soft 5.0
create_bonds many solid solid 1 0.05 0.11
";

/// spec-checks/in.b1: chain of 5 with default special_bonds: 4 bonds, 6 pairs in the list
/// (only 1-5 among the chain), forces as LAMMPS dumps them (%.17g).
#[test]
fn b1_chain_defaults() {
    let mut h = H::new();
    h.deck(CHAIN);
    let t = h.text();
    assert!(t.contains("Added 4 bonds, new total = 4\n"), "{t}");
    assert!(t.contains("Finding 1-2 1-3 1-4 neighbors ...\n  special bond factors lj:    0        0        0       \n"), "{t}");
    assert!(t.contains("     2 = max # of 1-2 neighbors\n     2 = max # of 1-3 neighbors\n     2 = max # of 1-4 neighbors\n    21 = max # of special neighbors\n"), "{t}");
    assert_eq!(h.sim().atoms.nbonds(), 4);
    // specials of the middle atom: 2,4 (1-2), 1,5 (1-3), none (1-4)
    let i3 = h.sim().atoms.local_of(3).unwrap();
    assert_eq!(h.sim().atoms.nspecial[i3], [2, 4, 4]);
    let i1 = h.sim().atoms.local_of(1).unwrap();
    assert_eq!(h.sim().atoms.nspecial[i1], [1, 2, 3]);
    h.cmd("fix 1 all sph");
    h.cmd("run 0");
    let sim = h.sim();
    assert_eq!(sim.neighbor.lists.half.total(), 6);
    // the only chain pair left is 1-5
    let lst = &sim.neighbor.lists.half;
    let mut chain_pairs = 0;
    for i in 0..sim.atoms.nlocal {
        for &jw in lst.of(i) {
            let j = (jw & dmp::engine::system::neighbor::NEIGHMASK) as usize;
            if sim.atoms.typ[i] == 2 && sim.atoms.typ[j] == 2 {
                chain_pairs += 1;
                let mut ts = [sim.atoms.tag[i], sim.atoms.tag[j]];
                ts.sort();
                assert_eq!(ts, [1, 5]);
            }
        }
    }
    assert_eq!(chain_pairs, 1);
    assert_eq!(sim.neighbor.bondlist.len(), 4);
    let want: [(i64, f64, f64); 6] = [
        (1, 2.0000000000000071, 0.0),
        (2, -36.262996977745701, -29.010397582196543),
        (3, 0.0, -104.14608934410549),
        (4, 36.262996977745686, -29.010397582196543),
        (5, -1.9999999999999964, 0.0),
        (6, 0.0, 162.16688450849855),
    ];
    for (tag, fx, fy) in want {
        let f = h.f_of(tag);
        assert!(
            close(f[0], fx, 1e-13) && close(f[1], fy, 1e-13),
            "atom {tag}: {f:?} vs {fx} {fy}"
        );
    }
    // harmonic golden: K=100, r0=0.09, r=0.1 -> |F| = 2.0 on the chain end
    assert!((h.f_of(1)[0] - 2.0).abs() < 1e-12);
    // soft golden: A=5, rc=0.15, r=0.08 -> |F| = 104.14608934410549 on the middle atom
    assert!((h.f_of(3)[1].abs() - 104.14608934410549).abs() < 1e-12);
    // E_bond = 4 K (0.01)^2
    assert!((h.sim().eng_bond - 0.04).abs() < 1e-14);
}

/// `special_bonds lj 0 0.5 1` after create_bonds: 1-3 pairs enter the list (11 pairs).
#[test]
fn b2_lj_half_includes_13() {
    let mut h = H::new();
    h.deck(CHAIN);
    h.cmd("special_bonds lj 0 0.5 1");
    assert!(h
        .text()
        .contains("  special bond factors lj:    0        0.5      1       \n"));
    h.cmd("fix 1 all sph");
    h.cmd("run 0");
    assert_eq!(h.sim().neighbor.lists.half.total(), 11);
    assert!(close(h.f_of(3)[1], -104.14608934410549, 1e-13));
}

const B3: &str = "
dimension 2
units si
atom_style hybrid sph bond
boundary f f p
region box block 0 1 0 1 -0.01 0.01 units box
create_box 2 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 10
create_atoms 2 single 0.3 0.5 0 units box
create_atoms 2 single 0.4 0.5 0 units box
create_atoms 2 single 0.5 0.52 0 units box
create_atoms 1 single 0.4 0.6 0 units box
mass 1 1.0
mass 2 2.0
set group all sph/rho 1000.0
set atom 3 sph/rho 1010.0
set atom 4 sph/rho 990.0
group solid type 2
bond_style harmonic
bond_coeff 1 0.0 0.1
pair_style hybrid/overlay sph/taitwater/morris soft 0.25
pair_coeff * * sph/taitwater/morris 1000.0 10.0 0.1 0.45
pair_coeff * * soft 5.0
create_bonds many solid solid 1 0.05 0.11
";

/// tests/decks/bonds/in.b3 and in.b4: a bent 3-chain with a 1-3 pair inside the soft cutoff
/// and pressure from rho != rho0: with lj 0 0.5 1 soft applies 0.5 and SPH full strength.
#[test]
fn b3_b4_13_weighting() {
    for (sp, want, pe) in [
        (
            "special_bonds lj 0 0.5 1",
            [
                (1, -61.613826171241755, -45.259947230615062),
                (2, 0.0, -59.700845722245319),
                (3, 67.199036385094701, -37.405350167449065),
                (4, -5.5852102138529318, 142.36614312030946),
            ],
            15.787430837747518,
        ),
        (
            "special_bonds lj 0 0 0",
            [
                (1, -43.442849570545448, -43.442849570545427),
                (2, 0.0, -59.700845722245319),
                (3, 49.028059784398387, -39.2224478275187),
                (4, -5.5852102138529318, 142.36614312030946),
            ],
            15.328233826493847,
        ),
    ] {
        let mut h = H::new();
        h.deck(B3);
        h.cmd(sp);
        h.cmd("fix 1 all sph");
        h.cmd("run 0");
        for (tag, fx, fy) in want {
            let f = h.f_of(tag);
            assert!(
                close(f[0], fx, 1e-12) && close(f[1], fy, 1e-12),
                "{sp}: atom {tag}: {f:?} vs {fx} {fy}"
            );
        }
        let e = h.sim().eng_vdwl + h.sim().eng_bond;
        assert!(close(e, pe, 1e-13), "{sp}: pe {e} vs {pe}");
    }
}

/// spec-checks/in.bb: bond 1-2 breaks at step 4, 2-3 at step 6 (N = 2, Rmax = 0.13);
/// the freed pairs interact at once. f_bb[1], f_bb[2], bonds, pe per step from LAMMPS.
#[test]
fn bb_bond_break_timing() {
    let mut h = H::new();
    h.deck(
        "
dimension 2
units si
atom_style hybrid sph bond
boundary f f p
region box block 0 2 0 1 -0.01 0.01 units box
create_box 1 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 10
create_atoms 1 single 0.9 0.5 0 units box
create_atoms 1 single 1.0 0.5 0 units box
create_atoms 1 single 1.1 0.5 0 units box
mass 1 1.0
set group all sph/rho 1000.0
bond_style harmonic
bond_coeff 1 0.0 0.1
pair_style soft 0.5
pair_coeff * * 1.0
create_bonds single/bond 1 1 2
create_bonds single/bond 1 2 3
velocity all set 0 0 0
set atom 1 vx -1.0
set atom 3 vx 0.5
fix 1 all nve
fix bb all bond/break 2 1 0.13
timestep 0.01
",
    );
    let t = h.text();
    assert!(t.contains("     1 = max # of 1-2 neighbors\n     0 = max # of 1-3 neighbors\n     0 = max # of 1-4 neighbors\n"), "{t}");
    assert!(t.contains("     2 = max # of 1-2 neighbors\n     1 = max # of 1-3 neighbors\n     1 = max # of 1-4 neighbors\n"), "{t}");
    let want: [(f64, f64, usize, f64); 8] = [
        (0.0, 0.0, 2, 0.0),
        (0.0, 0.0, 2, 0.0),
        (0.0, 0.0, 2, 0.0),
        (1.0, 1.0, 1, 2.5746334702193785),
        (1.0, 1.0, 1, 2.412434030332248),
        (1.0, 2.0, 0, 3.912317867769894),
        (1.0, 2.0, 0, 3.680926107896318),
        (0.0, 2.0, 0, 3.4280323517566682),
    ];
    for (step, (b1, b2, nb, pe)) in want.into_iter().enumerate() {
        h.cmd("run 1");
        let sim = h.sim();
        assert_eq!(sim.ntimestep, step as u64 + 1);
        let k = sim.find_fix("bb").unwrap();
        let v1 = sim.with_fix(k, |f, s| f.vector(s, 1)).flatten().unwrap();
        let v2 = sim.with_fix(k, |f, s| f.vector(s, 2)).flatten().unwrap();
        assert_eq!(
            (v1, v2, sim.atoms.nbonds()),
            (b1, b2, nb),
            "step {}",
            step + 1
        );
        let e = sim.eng_vdwl + sim.eng_bond;
        assert!(close(e, pe, 1e-12), "step {}: pe {e} vs {pe}", step + 1);
    }
}

/// A bond across the periodic boundary uses the closest image (force along the short way).
#[test]
fn periodic_bond_closest_image() {
    let mut h = H::new();
    h.deck(
        "
dimension 2
units si
atom_style hybrid sph bond
boundary p f p
region box block 0 1 0 1 -0.01 0.01 units box
create_box 1 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 10
create_atoms 1 single 0.02 0.5 0 units box
create_atoms 1 single 0.96 0.5 0 units box
mass 1 1.0
bond_style harmonic
bond_coeff 1 100.0 0.05
pair_style zero 0.1
pair_coeff * *
create_bonds single/bond 1 1 2
fix 1 all nve
run 0
",
    );
    // r = 0.06 across the boundary: |F| = 2 K (r - r0) = 2
    let f1 = h.f_of(1);
    let f2 = h.f_of(2);
    assert!((f1[0] + 2.0).abs() < 1e-9, "{f1:?}");
    assert!((f2[0] - 2.0).abs() < 1e-9, "{f2:?}");
    assert!((h.sim().eng_bond - 100.0 * 0.01f64.powi(2)).abs() < 1e-12);
}

/// tests/decks/bonds/in.delete_bonds: turned off, undone, removed; specials keep turned-off
/// bonds; the log lines LAMMPS prints.
#[test]
fn delete_bonds_semantics() {
    let mut h = H::new();
    h.deck(
        "
dimension 2
units si
atom_style hybrid sph bond
boundary f f p
region box block 0 1 0 1 -0.01 0.01 units box
create_box 2 box bond/types 2 extra/bond/per/atom 4 extra/special/per/atom 10
create_atoms 2 single 0.3 0.5 0 units box
create_atoms 2 single 0.4 0.5 0 units box
create_atoms 2 single 0.5 0.5 0 units box
create_atoms 2 single 0.6 0.5 0 units box
create_atoms 2 single 0.7 0.5 0 units box
mass * 1.0
group solid type 2
bond_style harmonic
bond_coeff * 100.0 0.09
pair_style soft 0.15
pair_coeff * * 5.0
create_bonds many solid solid 1 0.05 0.11
delete_bonds all bond 1 special
",
    );
    let t = h.text();
    assert!(t.contains("Deleting bonds ...\n  4 total bonds, 0 turned on, 4 turned off\nFinding 1-2 1-3 1-4 neighbors ...\n"), "{t}");
    assert!(t.ends_with("     2 = max # of 1-2 neighbors\n     2 = max # of 1-3 neighbors\n     2 = max # of 1-4 neighbors\n    21 = max # of special neighbors\n  special bonds CPU = 0.000 seconds\n"), "{t}");
    assert_eq!(h.sim().atoms.nbonds(), 4);
    assert!(h.sim().atoms.bonds.iter().flatten().all(|b| b.btype == -1));
    h.cmd("delete_bonds all multi undo");
    assert!(h
        .text()
        .ends_with("  4 total bonds, 4 turned on, 0 turned off\n"));
    h.cmd("delete_bonds all atom 2 remove special");
    assert!(h
        .text()
        .contains("  0 total bonds, 0 turned on, 0 turned off\n"));
    assert_eq!(h.sim().atoms.nbonds(), 0);
    h.cmd("create_bonds single/bond 2 1 3");
    h.cmd("special_bonds lj 0 0.5 1");
    let n = h.text().matches("Finding 1-2").count();
    h.cmd("special_bonds lj 0 0.5 1");
    assert_eq!(
        h.text().matches("Finding 1-2").count(),
        n,
        "unchanged weights: no rebuild"
    );
    h.cmd("special_bonds angle yes");
    assert!(h.text().contains("  0 = # of 1-3 neighbors before angle trim\n  0 = # of 1-3 neighbors after angle trim\n    21 = max # of special neighbors\n"));
    h.cmd("run 0");
    // LAMMPS: E_pair 10, E_mol 1.21
    assert!(
        (h.sim().eng_vdwl - 10.0).abs() < 1e-12,
        "{}",
        h.sim().eng_vdwl
    );
    assert!((h.sim().eng_bond - 1.21).abs() < 1e-12);
    assert_eq!(h.sim().neighbor.lists.half.total(), 4);
}

/// Errors name what LAMMPS names.
#[test]
fn create_bonds_errors() {
    let mut h = H::new();
    h.deck(
        "
dimension 2
units si
atom_style hybrid sph bond
boundary f f p
region box block 0 1 0 1 -0.01 0.01 units box
create_box 2 box bond/types 1 extra/bond/per/atom 1 extra/special/per/atom 10
create_atoms 2 single 0.3 0.5 0 units box
create_atoms 2 single 0.4 0.5 0 units box
create_atoms 2 single 0.5 0.5 0 units box
mass * 1.0
bond_style harmonic
bond_coeff 1 100.0 0.09
",
    );
    assert_eq!(
        h.try_cmd("create_bonds many all all 1 0.05 0.11")
            .unwrap_err(),
        "Create_bonds requires a pair style be defined"
    );
    h.cmd("pair_style soft 0.15");
    h.cmd("pair_coeff * * 5.0");
    assert_eq!(
        h.try_cmd("create_bonds many all all 2 0.05 0.11")
            .unwrap_err(),
        "Invalid bond type in create_bonds command"
    );
    assert_eq!(
        h.try_cmd("create_bonds many all all 1 0.05 0.5")
            .unwrap_err(),
        "Create_bonds max distance > neighbor cutoff"
    );
    h.cmd("special_bonds lj 1 1 1");
    assert_eq!(
        h.try_cmd("create_bonds many all all 1 0.05 0.11")
            .unwrap_err(),
        "Create_bonds command requires special_bonds 1-2 weights be 0.0"
    );
    h.cmd("special_bonds lj/coul 0 0 0");
    h.cmd("create_bonds single/bond 1 1 3");
    assert!(h
        .try_cmd("create_bonds many all all 1 0.05 0.11")
        .unwrap_err()
        .starts_with("New bond exceeded bonds per atom limit"));
    assert_eq!(
        h.try_cmd("create_bonds single/bond 1 1 9").unwrap_err(),
        "Create_bonds single/bond atoms do not exist"
    );
    assert!(h.try_cmd("special_bonds lj 0 2 0").is_err());
    // a bond stored by hand with a missing partner is reported at the next build
    let i = h.sim().atoms.local_of(3).unwrap();
    h.sim().atoms.bonds[i].push(Bond {
        btype: 1,
        partner: 42,
    });
    h.cmd("fix 1 all nve");
    assert!(h
        .try_cmd("run 0")
        .unwrap_err()
        .starts_with("Bond atoms 3 42 missing"));
}

// ---------------------------------------------------------------------------------------------
// The same decks through the whole pipeline (dmp -in), against LAMMPS's files.

fn run_deck(deck: &str) -> (std::path::PathBuf, String) {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("dmp-bonds-{}-{deck}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(root.join("tests/decks/bonds").join(deck), dir.join(deck)).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["-in", deck, "-log", "none"])
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{deck}: {text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (dir, text)
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .filter_map(|w| w.parse::<f64>().ok())
        .collect()
}

fn same_numbers(got: &str, want: &str, what: &str) {
    let (g, w) = (numbers(got), numbers(want));
    assert_eq!(g.len(), w.len(), "{what}: value count\n{got}");
    for (k, (a, b)) in g.iter().zip(&w).enumerate() {
        assert!(close(*a, *b, 1e-12), "{what}: value {k}: {a} vs {b}");
    }
}

#[test]
fn pipeline_b1_b3_dumps_match_lammps() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/decks/bonds");
    for (deck, dump, reff) in [
        ("in.b1", "d.txt", "ref.b1.dump"),
        ("in.b3", "d3.txt", "ref.b3.dump"),
    ] {
        let (dir, _) = run_deck(deck);
        let got = std::fs::read_to_string(dir.join(dump)).unwrap();
        let want = std::fs::read_to_string(root.join(reff)).unwrap();
        same_numbers(&got, &want, deck);
    }
}

/// in.bb2 = spec-checks/in.bb; in.bbprob: a stretched 20-atom chain breaking with
/// `prob 0.3 4321` (LAMMPS's RanMars draws); in.bbper: the same chain wrapped across a
/// periodic boundary (closest-image bonds, ghosts), equal to LAMMPS up to summation order.
#[test]
fn pipeline_bond_break_thermo_matches_lammps() {
    for (deck, reff) in [
        ("in.bb2", "ref.bb2.thermo"),
        ("in.bbprob", "ref.bbprob.thermo"),
        ("in.bbper", "ref.bbper.thermo"),
    ] {
        check_thermo(deck, reff);
    }
}

fn check_thermo(deck: &str, reff: &str) {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/decks/bonds");
    let (_, text) = run_deck(deck);
    let start = text.find("   Step").expect("thermo header");
    let body: String = text[start..]
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with("Loop"))
        .collect::<Vec<_>>()
        .join("\n");
    let want = std::fs::read_to_string(root.join(reff)).unwrap();
    same_numbers(&body, &want, deck);
}
