//! The `delete_atoms group|region|overlap|porosity ... [compress yes|no] [bond yes] [mol yes]`
//! command: which owned atoms go, then removal with optional tag compression.

use super::random::RanPark;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::{illegal, parse_f64, parse_i64, CmdEntry, Sim};
use crate::input::boundary::CommandCtx;

fn cmd_delete_atoms(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Delete_atoms command before simulation box is defined",
        ));
    }
    if args.is_empty() {
        return Err(illegal("delete_atoms", "expected a style"));
    }
    sim.atoms.clear_ghosts();
    let n = sim.atoms.nlocal;
    let mut dlist = vec![false; n];
    let mut i = match args[0].as_str() {
        "group" => {
            let g = args
                .get(1)
                .ok_or_else(|| illegal("delete_atoms", "missing group ID"))?;
            let bit = sim.find_group(g)?;
            for (k, d) in dlist.iter_mut().enumerate() {
                *d = sim.atoms.mask[k] & bit != 0;
            }
            2
        }
        "region" => {
            let r = args
                .get(1)
                .ok_or_else(|| illegal("delete_atoms", "missing region ID"))?;
            let k = sim.find_region(r).ok_or_else(|| {
                CmdError::at(format!("Could not find delete_atoms region ID {r}"), r)
            })?;
            sim.region_prematch(k)?;
            for (a, d) in dlist.iter_mut().enumerate() {
                *d = crate::engine::system::region::inside(
                    &sim.regions,
                    &sim.regions[k],
                    sim.atoms.x[a],
                );
            }
            2
        }
        "overlap" => {
            if args.len() < 4 {
                return Err(illegal(
                    "delete_atoms",
                    "overlap needs cutoff group1 group2",
                ));
            }
            if sim.pair.is_none() {
                return Err(CmdError::new(
                    "Delete_atoms requires a pair style be defined",
                ));
            }
            let cut = parse_f64(&args[1])?;
            let b1 = sim.find_group(&args[2])?;
            let b2 = sim.find_group(&args[3])?;
            let c2 = cut * cut;
            // bins of at least the cutoff; neighbours within ±1 bin (periodic bins wrap)
            let dom = &sim.domain;
            let prd = dom.prd();
            let mut nb = [1usize; 3];
            for d in 0..3 {
                if cut > 0.0 {
                    nb[d] = ((prd[d] / cut).floor() as usize).clamp(1, 1024);
                }
            }
            let bin_of = |x: &V3| -> [usize; 3] {
                let mut b = [0usize; 3];
                for d in 0..3 {
                    let f = ((x[d] - dom.boxlo[d]) / prd[d] * nb[d] as f64).floor();
                    b[d] = (f.max(0.0) as usize).min(nb[d] - 1);
                }
                b
            };
            let mut bins: std::collections::HashMap<[usize; 3], Vec<usize>> =
                std::collections::HashMap::new();
            for b in 0..n {
                if sim.atoms.mask[b] & b2 != 0 {
                    bins.entry(bin_of(&sim.atoms.x[b])).or_default().push(b);
                }
            }
            for a in 0..n {
                if sim.atoms.mask[a] & b1 == 0 {
                    continue;
                }
                let xa = sim.atoms.x[a];
                let ba = bin_of(&xa);
                let mut cells = Vec::with_capacity(27);
                for dz in -1i64..=1 {
                    for dy in -1i64..=1 {
                        for dx in -1i64..=1 {
                            let off = [dx, dy, dz];
                            let mut c = [0usize; 3];
                            let mut ok = true;
                            for d in 0..3 {
                                let v = ba[d] as i64 + off[d];
                                let m = nb[d] as i64;
                                c[d] = if (0..m).contains(&v) {
                                    v as usize
                                } else if dom.periodic(d) {
                                    v.rem_euclid(m) as usize
                                } else {
                                    ok = false;
                                    0
                                };
                            }
                            if ok && !cells.contains(&c) {
                                cells.push(c);
                            }
                        }
                    }
                }
                'search: for c in cells {
                    let Some(list) = bins.get(&c) else { continue };
                    for &b in list {
                        if b == a || dlist[b] {
                            continue;
                        }
                        let xb = sim.atoms.x[b];
                        let dx = dom.minimum_image([xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]]);
                        if dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] < c2 {
                            dlist[a] = true;
                            break 'search;
                        }
                    }
                }
            }
            4
        }
        "porosity" => {
            if args.len() < 4 {
                return Err(illegal(
                    "delete_atoms",
                    "porosity needs region fraction seed",
                ));
            }
            let reg = if args[1] == "NULL" {
                None
            } else {
                Some(sim.find_region(&args[1]).ok_or_else(|| {
                    CmdError::at(
                        format!("Could not find delete_atoms region ID {}", args[1]),
                        &args[1],
                    )
                })?)
            };
            let frac = parse_f64(&args[2])?;
            let seed = parse_i64(&args[3])? as i32;
            if let Some(k) = reg {
                sim.region_prematch(k)?;
            }
            let mut rng = RanPark::new(seed);
            for (a, d) in dlist.iter_mut().enumerate() {
                if let Some(k) = reg {
                    if !crate::engine::system::region::inside(
                        &sim.regions,
                        &sim.regions[k],
                        sim.atoms.x[a],
                    ) {
                        continue;
                    }
                }
                if rng.uniform() <= frac {
                    *d = true;
                }
            }
            4
        }
        w => return Err(CmdError::at(format!("Unknown delete_atoms style {w}"), w)),
    };
    let mut compress = true;
    let mut bond_flag = false;
    let mut mol_flag = false;
    while i < args.len() {
        let kw = args[i].as_str();
        let v = args.get(i + 1).ok_or_else(|| {
            CmdError::at(
                format!("Illegal delete_atoms command: missing value after {kw}"),
                kw,
            )
        })?;
        match kw {
            "compress" => compress = crate::engine::parse_bool(v)?,
            "bond" => bond_flag = crate::engine::parse_bool(v)?,
            "mol" => mol_flag = crate::engine::parse_bool(v)?,
            _ => {
                return Err(CmdError::at(
                    format!("Unknown delete_atoms keyword: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    if mol_flag {
        if !sim.atoms.style.molecular {
            return Err(CmdError::new(
                "Cannot delete_atoms mol yes for non-molecular systems",
            ));
        }
        let mols: std::collections::HashSet<i64> = (0..n)
            .filter(|&a| dlist[a] && sim.atoms.molecule[a] != 0)
            .map(|a| sim.atoms.molecule[a])
            .collect();
        for (a, d) in dlist.iter_mut().enumerate() {
            if mols.contains(&sim.atoms.molecule[a]) {
                *d = true;
            }
        }
    }
    let deleted_tags: std::collections::HashSet<i64> = (0..n)
        .filter(|&a| dlist[a])
        .map(|a| sim.atoms.tag[a])
        .collect();
    let nbonds_before = sim.atoms.nbonds();
    let mut k = 0;
    let mut nl = n;
    while k < nl {
        if dlist[k] {
            sim.atoms.delete(k);
            dlist.swap_remove(k);
            nl -= 1;
        } else {
            k += 1;
        }
    }
    // with `bond yes`, bonds pointing at deleted atoms go too (LAMMPS keeps them otherwise,
    // and a later run stops with "Bond atoms missing")
    if bond_flag && !deleted_tags.is_empty() {
        for b in sim.atoms.bonds.iter_mut() {
            b.retain(|bd| !deleted_tags.contains(&bd.partner));
        }
    }
    let ndel = n - nl;
    if compress {
        if sim.atoms.style.molecular {
            sim.print("WARNING: Ignoring 'compress yes' for molecular system\n");
        } else {
            let mut map = std::collections::HashMap::new();
            for (a, t) in sim.atoms.tag.iter_mut().enumerate() {
                map.insert(*t, a as i64 + 1);
                *t = a as i64 + 1;
            }
            // per-atom state that fixes and computes keep by atom ID follows the atoms
            for f in sim.fixes.iter_mut().flatten() {
                f.retag(&map);
            }
            for c in sim.computes.iter_mut().flatten() {
                c.retag(&map);
            }
        }
    }
    sim.natoms = sim.atoms.nlocal;
    sim.atoms.map_valid = false;
    sim.print(&format!(
        "Deleted {ndel} atoms, new total = {}\n",
        sim.atoms.nlocal
    ));
    if bond_flag && sim.atoms.style.bonds {
        let nb = sim.atoms.nbonds();
        sim.print(&format!(
            "Deleted {} bonds, new total = {nb}\n",
            nbonds_before - nb
        ));
    }
    if sim.atoms.style.molecular && !deleted_tags.is_empty() {
        crate::engine::styles::bond::rebuild_special(sim)?;
    }
    sim.atoms_changed();
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "delete_atoms",
        run: cmd_delete_atoms,
        doc: "delete_atoms group g|region R|overlap rc g1 g2|porosity R f seed [compress yes|no] [bond yes] [mol yes]",
    },
];
