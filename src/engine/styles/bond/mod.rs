//! Bond styles (Lattice Spring Model springs) and the bond topology commands: `bond_style`,
//! `bond_coeff`, `special_bonds`, `create_bonds`, `delete_bonds` (spec §7). The bond list is
//! rebuilt after every neighbor build with the closest image of each partner; `compute` adds
//! bond forces, energy and virial after the pair styles.
#![allow(clippy::needless_range_loop)]
pub mod api;
pub mod harmonic;
pub mod hybrid;
pub mod special;
pub mod topo;
pub mod zero;

use crate::api::{CmdError, CmdResult};
use crate::engine::{CmdEntry, Sim};
use crate::input::boundary::CommandCtx;
use api::BondStyle;

pub struct BondEntry {
    pub name: &'static str,
    pub doc: &'static str,
    pub create: fn() -> Box<dyn BondStyle>,
}

static REGISTRY: &[BondEntry] = &[
    BondEntry {
        name: "harmonic",
        doc: "harmonic spring E = K (r - r0)^2",
        create: || Box::<harmonic::Harmonic>::default(),
    },
    BondEntry {
        name: "zero",
        doc: "bonds with no force (topology and special lists only)",
        create: || Box::<zero::Zero>::default(),
    },
    BondEntry {
        name: "hybrid",
        doc: "one sub-style per bond type",
        create: || Box::<hybrid::Hybrid>::default(),
    },
];

pub fn registry() -> &'static [BondEntry] {
    REGISTRY
}

pub fn create(name: &str) -> CmdResult<Box<dyn BondStyle>> {
    if let Some(e) = REGISTRY.iter().find(|e| e.name == name) {
        return Ok((e.create)());
    }
    Err(crate::input::unsupported::unsupported_style(
        "bond_style",
        name,
        REGISTRY.iter().map(|e| e.name),
    ))
}

fn cmd_bond_style(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.is_empty() {
        return Err(crate::engine::illegal("bond_style", "expected a style"));
    }
    if !sim.atoms.style.bonds {
        return Err(CmdError::new("Bond_style command when no bonds allowed"));
    }
    if args[0] == "none" {
        sim.bond = None;
        return Ok(());
    }
    let mut b = create(&args[0])?;
    // per-bond-type coefficients and set flags (hybrid: a map and flags per type)
    crate::engine::system::alloc_guard(
        sim.atoms.nbondtypes as u64 + 1,
        24,
        "bond_style: per-bond-type coefficients",
    )?;
    b.settings(&args[1..], sim.atoms.nbondtypes)?;
    sim.bond = Some(b);
    Ok(())
}

fn cmd_bond_coeff(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    sim.require_box("Bond_coeff")?;
    if !sim.atoms.style.bonds || sim.atoms.nbondtypes == 0 {
        return Err(CmdError::new("Bond_coeff command when no bonds allowed"));
    }
    let n = sim.atoms.nbondtypes;
    let Some(b) = sim.bond.as_mut() else {
        return Err(CmdError::new(
            "Bond_coeff command before bond_style is defined",
        ));
    };
    if args.is_empty() {
        return Err(crate::engine::illegal(
            "bond_coeff",
            "expected: bond_coeff T args",
        ));
    }
    let (lo, hi) = crate::engine::styles::pair::api::bounds(&args[0], n)?;
    b.coeff(lo, hi, &args[1..])
}

fn weight(word: Option<&String>) -> CmdResult<f64> {
    let w = word.ok_or_else(|| CmdError::new("Illegal special_bonds command: missing weight"))?;
    let v = crate::engine::parse_f64(w)?;
    if !(0.0..=1.0).contains(&v) {
        return Err(CmdError::at(
            format!("Illegal special_bonds command: weight {w} must be between 0.0 and 1.0"),
            w.as_str(),
        ));
    }
    Ok(v)
}

/// `special_bonds keyword values ...`: every call starts from the defaults (all 0, angle and
/// dihedral no), then applies its keywords.
pub fn set_special(sim: &mut Sim, args: &[String]) -> CmdResult {
    if args.is_empty() {
        return Err(crate::engine::illegal("special_bonds", "expected keywords"));
    }
    let mut lj = [1.0, 0.0, 0.0, 0.0];
    let mut coul = [1.0, 0.0, 0.0, 0.0];
    let (mut angle, mut dihedral) = (false, false);
    let mut i = 0;
    while i < args.len() {
        let preset = |l: [f64; 3], c: [f64; 3], lj: &mut [f64; 4], coul: &mut [f64; 4]| {
            lj[1..].copy_from_slice(&l);
            coul[1..].copy_from_slice(&c);
        };
        match args[i].as_str() {
            "amber" => preset([0.0, 0.0, 0.5], [0.0, 0.0, 5.0 / 6.0], &mut lj, &mut coul),
            "charmm" => preset([0.0; 3], [0.0; 3], &mut lj, &mut coul),
            "dreiding" => preset([0.0, 0.0, 1.0], [0.0, 0.0, 1.0], &mut lj, &mut coul),
            "fene" => preset([0.0, 1.0, 1.0], [0.0, 1.0, 1.0], &mut lj, &mut coul),
            kw @ ("lj/coul" | "lj" | "coul") => {
                let w = [weight(args.get(i + 1))?, weight(args.get(i + 2))?, weight(args.get(i + 3))?];
                if kw != "coul" {
                    lj[1..].copy_from_slice(&w);
                }
                if kw != "lj" {
                    coul[1..].copy_from_slice(&w);
                }
                i += 3;
            }
            kw @ ("angle" | "dihedral" | "one/five") => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| CmdError::at(format!("Illegal special_bonds command: missing value after {kw}"), kw))?;
                let b = crate::engine::parse_bool(v)?;
                match kw {
                    "angle" => angle = b,
                    "dihedral" => dihedral = b,
                    _ => {
                        if b {
                            return Err(CmdError::at("special_bonds one/five yes is not supported by dmp", v.as_str()));
                        }
                    }
                }
                i += 1;
            }
            "extra" => {
                return Err(CmdError::at(
                    "Special_bonds extra keyword has been removed; use extra/special/per/atom of create_box or read_data",
                    &args[i],
                ))
            }
            w => {
                let e = CmdError::at(format!("Illegal special_bonds command: unknown keyword {w}"), w);
                let kws = ["lj/coul", "lj", "coul", "amber", "charmm", "dreiding", "fene", "angle", "dihedral", "one/five"];
                return Err(match crate::api::suggest(w, kws) {
                    Some(s) => e.hint(format!("did you mean '{s}'?")),
                    None => e,
                });
            }
        }
        i += 1;
    }
    let changed = lj[2] != sim.special_lj[2]
        || lj[3] != sim.special_lj[3]
        || coul[2] != sim.special_coul[2]
        || coul[3] != sim.special_coul[3]
        || angle != sim.special_angle
        || dihedral != sim.special_dihedral;
    sim.special_lj = lj;
    sim.special_coul = coul;
    sim.special_angle = angle;
    sim.special_dihedral = dihedral;
    if sim.domain.box_exist && sim.atoms.style.molecular && changed {
        rebuild_special(sim)?;
    }
    Ok(())
}

fn cmd_special_bonds(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    set_special(sim, args)
}

fn cmd_create_bonds(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    topo::create_bonds(sim, args)
}

fn cmd_delete_bonds(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    topo::delete_bonds(sim, args)
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "bond_style",
        run: cmd_bond_style,
        doc: "bond_style harmonic | zero [nocoeff] | hybrid s1 s2 ... | none",
    },
    CmdEntry {
        name: "bond_coeff",
        run: cmd_bond_coeff,
        doc: "bond_coeff T args (harmonic: K r0, E = K (r-r0)^2)",
    },
    CmdEntry {
        name: "special_bonds",
        run: cmd_special_bonds,
        doc: "1-2/1-3/1-4 weights: lj/coul|lj|coul w12 w13 w14, presets, angle/dihedral yes|no",
    },
    CmdEntry {
        name: "create_bonds",
        run: cmd_create_bonds,
        doc: "create_bonds many g1 g2 btype rmin rmax | single/bond btype id1 id2 [special yes|no]",
    },
    CmdEntry {
        name: "delete_bonds",
        run: cmd_delete_bonds,
        doc: "delete_bonds group multi|atom T|bond T|stats [any] [undo] [remove] [special]",
    },
];

/// Build the bond list (local/ghost index pairs, closest image) after a neighbor build.
/// Turned-off bonds (type <= 0) are left out.
pub fn build_list(sim: &mut Sim) -> CmdResult {
    sim.neighbor.bondlist.clear();
    // Bond::init / Force::init checks, once per run at the setup build
    let setup_build = sim.neighbor.nbuild_run == 0;
    if let Some(b) = sim.bond.as_ref() {
        for t in 1..=sim.atoms.nbondtypes {
            if !b.is_set(t) {
                return Err(CmdError::new("Bond coeffs are not set").hint(format!(
                    "bond type {t} has no bond_coeff for bond style {}",
                    b.name()
                )));
            }
        }
        if setup_build {
            b.init_style()?;
        }
    } else if setup_build && sim.atoms.nbonds() > 0 {
        sim.print("WARNING: Bonds are defined but no bond style is set\n");
        if sim.special_lj[1] != 1.0 || sim.special_coul[1] != 1.0 {
            sim.print("WARNING: Likewise 1-2 special neighbor interactions != 1.0\n");
        }
    }
    let atoms = &mut sim.atoms;
    atoms.rebuild_map();
    let nlocal = atoms.nlocal;
    // images of each owned atom among the ghosts
    let mut images: Vec<Vec<usize>> = Vec::new();
    if atoms.nghost() > 0 {
        images = vec![Vec::new(); nlocal];
        for (g, &s) in atoms.ghost_src.iter().enumerate() {
            images[s].push(nlocal + g);
        }
    }
    let mut list = std::mem::take(&mut sim.neighbor.bondlist);
    for i in 0..nlocal {
        for b in &atoms.bonds[i] {
            if b.btype <= 0 {
                continue;
            }
            let Some(&j) = atoms.map.get(&b.partner) else {
                return Err(CmdError::new(format!(
                    "Bond atoms {} {} missing at step {}",
                    atoms.tag[i], b.partner, sim.ntimestep
                )));
            };
            let xi = atoms.x[i];
            let d2 = |k: usize| {
                let x = atoms.x[k];
                let d = [xi[0] - x[0], xi[1] - x[1], xi[2] - x[2]];
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
            };
            let mut best = j;
            let mut rmin = d2(j);
            if let Some(imgs) = images.get(j) {
                for &k in imgs {
                    let r = d2(k);
                    if r < rmin {
                        rmin = r;
                        best = k;
                    }
                }
            }
            list.push((i, best, b.btype));
        }
    }
    sim.neighbor.bondlist = list;
    Ok(())
}

/// Bond forces and energy (adds to f, sim.eng_bond and sim.virial).
pub fn compute(sim: &mut Sim) -> CmdResult {
    let Some(style) = sim.bond.take() else {
        return Ok(());
    };
    let atoms = &mut sim.atoms;
    let mut e = 0.0;
    let mut v = [0.0; 6];
    for &(i, j, t) in &sim.neighbor.bondlist {
        let (xi, xj) = (atoms.x[i], atoms.x[j]);
        let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let (fbond, ebond) = style.single(t as usize, rsq);
        for d in 0..3 {
            atoms.f[i][d] += del[d] * fbond;
            atoms.f[j][d] -= del[d] * fbond;
        }
        e += ebond;
        v[0] += del[0] * del[0] * fbond;
        v[1] += del[1] * del[1] * fbond;
        v[2] += del[2] * del[2] * fbond;
        v[3] += del[0] * del[1] * fbond;
        v[4] += del[0] * del[2] * fbond;
        v[5] += del[1] * del[2] * fbond;
    }
    sim.eng_bond += e;
    for k in 0..6 {
        sim.virial[k] += v[k];
    }
    sim.bond = Some(style);
    Ok(())
}

/// Per-atom bond energies from the current positions, added to `eatom` (owned + ghost atoms)
/// as LAMMPS's `Bond::ev_tally` does with newton_bond on: half of each bond's energy to each
/// of its two atoms (ghost entries are folded into their owners by the caller). The bonds are
/// those `compute` sums (the bond list of the last neighbor build, turned-off bonds left out).
pub fn energy_atom(sim: &Sim, eatom: &mut [f64]) {
    let Some(style) = sim.bond.as_ref() else {
        return;
    };
    let x = &sim.atoms.x;
    for &(i, j, t) in &sim.neighbor.bondlist {
        let (xi, xj) = (x[i], x[j]);
        let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let (_, ebond) = style.single(t as usize, rsq);
        let half = 0.5 * ebond;
        eatom[i] += half;
        eatom[j] += half;
    }
}

/// Rebuild 1-2, 1-3, 1-4 special lists from the bond topology (after read_data, create_bonds,
/// delete_bonds, bond breaking, special_bonds), printing LAMMPS's log lines.
pub fn rebuild_special(sim: &mut Sim) -> CmdResult {
    special::build(sim, true);
    Ok(())
}
