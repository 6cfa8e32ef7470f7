//! `create_bonds` and `delete_bonds` (spec §7.3, LAMMPS create_bonds.cpp / delete_bonds.cpp).

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Bond;
use crate::engine::system::comm;
use crate::engine::system::neighbor::{self, BuildParams, NEIGHMASK};
use crate::engine::{parse_f64, parse_i64, Sim};

fn illegal(why: &str) -> CmdError {
    CmdError::new(format!("Illegal create_bonds command: {why}"))
}

/// Bond slots per atom (LAMMPS bond_per_atom): the create_box/read_data extra, or the most
/// bonds any atom already holds.
fn bond_per_atom(sim: &Sim) -> usize {
    let n = sim.atoms.nlocal;
    let most = sim.atoms.bonds[..n]
        .iter()
        .map(|b| b.len())
        .max()
        .unwrap_or(0);
    sim.atoms.extra_bond_per_atom.max(most)
}

fn bond_type_arg(sim: &Sim, w: &str) -> CmdResult<i32> {
    let t = parse_i64(w)?;
    if t <= 0 || t as usize > sim.atoms.nbondtypes {
        return Err(CmdError::at("Invalid bond type in create_bonds command", w));
    }
    Ok(t as i32)
}

pub fn create_bonds(sim: &mut Sim, args: &[String]) -> CmdResult {
    sim.require_box("Create_bonds")?;
    if !sim.atoms.style.molecular {
        return Err(CmdError::new(
            "Cannot use create_bonds with non-molecular system",
        ));
    }
    if args.len() < 4 {
        return Err(illegal(
            "expected many g1 g2 btype rmin rmax or single/bond btype id1 id2",
        ));
    }
    let (mut special, iarg) = (true, match args[0].as_str() {
        "many" => 6,
        "single/bond" => 4,
        w @ ("single/angle" | "single/dihedral" | "single/improper") => {
            return Err(CmdError::at(format!("create_bonds {w} is not supported by dmp (no angles, dihedrals or impropers)"), w))
        }
        w => return Err(CmdError::at(format!("Illegal create_bonds command: unknown style {w}"), w)),
    });
    if args.len() < iarg {
        return Err(illegal(&format!(
            "{} needs {} arguments",
            args[0],
            iarg - 1
        )));
    }
    let mut i = iarg;
    while i < args.len() {
        if args[i] == "special" {
            let v = args
                .get(i + 1)
                .ok_or_else(|| illegal("missing value after special"))?;
            special = match v.as_str() {
                "yes" => true,
                "no" => false,
                _ => {
                    return Err(CmdError::at(
                        "Illegal create_bonds command: special takes yes or no",
                        v.as_str(),
                    ))
                }
            };
            i += 2;
        } else {
            return Err(CmdError::at(
                format!("Illegal create_bonds command: unknown keyword {}", args[i]),
                &args[i],
            ));
        }
    }
    if args[0] == "many" {
        let g1 = sim
            .groups
            .bit(&args[1])
            .ok_or_else(|| CmdError::at("Cannot find create_bonds group ID", &args[1]))?;
        let g2 = sim
            .groups
            .bit(&args[2])
            .ok_or_else(|| CmdError::at("Cannot find create_bonds group ID", &args[2]))?;
        let btype = bond_type_arg(sim, &args[3])?;
        let rmin = parse_f64(&args[4])?;
        let rmax = parse_f64(&args[5])?;
        if rmin > rmax {
            return Err(CmdError::at(
                "Illegal create_bonds command: rmin > rmax",
                &args[4],
            ));
        }
        if !special {
            return Err(CmdError::new(
                "Cannot use special no with create_bonds many",
            ));
        }
        many(sim, g1, g2, btype, rmin, rmax)?;
    } else {
        let btype = bond_type_arg(sim, &args[1])?;
        let a1 = parse_i64(&args[2])?;
        let a2 = parse_i64(&args[3])?;
        if a1 == a2 {
            return Err(CmdError::at(
                "Illegal create_bonds command: a bond needs two different atoms",
                &args[3],
            ));
        }
        let i1 = sim.atoms.local_of(a1);
        let i2 = sim.atoms.local_of(a2);
        let Some(m) = i1.filter(|_| i2.is_some()) else {
            return Err(CmdError::new("Create_bonds single/bond atoms do not exist"));
        };
        if sim.atoms.bonds[m].len() >= bond_per_atom(sim) {
            return Err(
                CmdError::new("New bond exceeded bonds per atom in create_bonds")
                    .hint("raise extra/bond/per/atom in create_box or read_data"),
            );
        }
        sim.atoms.bonds[m].push(Bond { btype, partner: a2 });
    }
    if special {
        super::rebuild_special(sim)?;
    }
    Ok(())
}

/// Bond every pair of g1 × g2 atoms with rmin ≤ r ≤ rmax found in a one-off full neighbor
/// list (ghosts included; pairs excluded by special_bonds never appear).
fn many(sim: &mut Sim, g1: u32, g2: u32, btype: i32, rmin: f64, rmax: f64) -> CmdResult {
    let Some(mut pair) = sim.pair.take() else {
        return Err(CmdError::new(
            "Create_bonds requires a pair style be defined",
        ));
    };
    let nt = sim.atoms.ntypes;
    let skin = sim.neigh.skin;
    let mut cutneighsq = vec![vec![0.0; nt + 1]; nt + 1];
    let (mut cmax, mut cmin) = (0.0f64, f64::INFINITY);
    let mut err = None;
    'outer: for i in 1..=nt {
        for j in i..=nt {
            match pair.init_one(i, j) {
                Ok(c) => {
                    let c = c + skin;
                    cutneighsq[i][j] = c * c;
                    cutneighsq[j][i] = c * c;
                    cmax = cmax.max(c);
                    cmin = cmin.min(c);
                }
                Err(e) => {
                    err = Some(e);
                    break 'outer;
                }
            }
        }
    }
    // lmp 22 Jul 2025 also counts each hybrid sub-style's own list cutoff (its largest
    // cutoff over the type pairs it is assigned to, + skin) in the minimum neighbor cutoff:
    // hybrid/overlay sph 1.6 + soft on 1-2 only, skin 0.3, rmax 1.43: soft rc 1.12 warns,
    // 1.14 does not; soft 1.6 on * * with 1.0 on 1-2 does not warn.
    if err.is_none() {
        {
            let cut_style = pair.sublist_cutoffs();
            for c in cut_style {
                if c > 0.0 {
                    cmin = cmin.min(c + skin);
                }
            }
        }
    }
    sim.pair = Some(pair);
    if let Some(e) = err {
        return Err(e);
    }
    if rmax > cmax {
        return Err(CmdError::new("Create_bonds max distance > neighbor cutoff"));
    }
    if rmax > cmin {
        sim.print("WARNING: Create_bonds max distance > minimum neighbor cutoff\n");
    }
    if sim.special_lj[1] != 0.0 || sim.special_coul[1] != 0.0 {
        return Err(CmdError::new(
            "Create_bonds command requires special_bonds 1-2 weights be 0.0",
        ));
    }
    let limit = bond_per_atom(sim);
    let before = sim.atoms.nbonds();
    sim.atoms.clear_ghosts();
    sim.domain.pbc(&mut sim.atoms)?;
    sim.domain.reset_box(&sim.atoms);
    // create_bonds many runs lmp->init() and a neighbor build first: the same guard as a run's
    // init (fuzz campaign seed 2 case 17291: `pair_style soft 9e18` in a 6^3 box made
    // periodic images until memory ran out; lmp: "Cannot use neighbor bins - box size << cutoff")
    crate::engine::system::memory::ghost_guard(
        &sim.domain,
        sim.atoms.nlocal,
        cmax,
        cmax.max(sim.comm_cutoff),
        sim.neigh.binsize_user,
    )?;
    comm::borders(&mut sim.atoms, &sim.domain, cmax.max(sim.comm_cutoff));
    let params = BuildParams {
        cutneighsq: &cutneighsq,
        cutneighmax: cmax,
        want_full: true,
        halffull: true,
        ..sim.neighbor_params()
    };
    let (_, full) = neighbor::build(&sim.atoms, &sim.domain, &params)?;
    let full = full.unwrap_or_default();
    let (rminsq, rmaxsq) = (rmin * rmin, rmax * rmax);
    let a = &mut sim.atoms;
    let mut overflow = false;
    for i in 0..a.nlocal {
        for &jw in full.of(i) {
            let j = (jw & NEIGHMASK) as usize;
            let (xi, xj) = (a.x[i], a.x[j]);
            // the same rsq from both sides, as LAMMPS computes it
            let d = if a.tag[i] < a.tag[j] {
                [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]]
            } else if a.tag[i] > a.tag[j] {
                [xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]]
            } else {
                continue;
            };
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if rsq < rminsq || rsq > rmaxsq {
                continue;
            }
            let (mi, mj) = (a.mask[i], a.mask[j]);
            if !((mi & g1 != 0 && mj & g2 != 0) || (mi & g2 != 0 && mj & g1 != 0)) {
                continue;
            }
            if a.tag[i] < a.tag[j] {
                if a.bonds[i].len() >= limit {
                    overflow = true;
                    break;
                }
                let partner = a.tag[j];
                a.bonds[i].push(Bond { btype, partner });
            }
        }
        if overflow {
            break;
        }
    }
    a.clear_ghosts();
    if overflow {
        return Err(CmdError::new(format!(
            "New bond exceeded bonds per atom limit  of {limit} in create_bonds"
        ))
        .hint("raise extra/bond/per/atom in create_box or read_data"));
    }
    let total = a.nbonds();
    sim.print(&format!(
        "Added {} bonds, new total = {}\n",
        total - before,
        total
    ));
    Ok(())
}

pub fn delete_bonds(sim: &mut Sim, args: &[String]) -> CmdResult {
    sim.require_box("Delete_bonds")?;
    if sim.atoms.nlocal == 0 {
        return Err(CmdError::new("Delete_bonds command with no atoms existing"));
    }
    if !sim.atoms.style.molecular {
        return Err(CmdError::new(
            "Cannot use delete_bonds with non-molecular system",
        ));
    }
    if args.len() < 2 {
        return Err(CmdError::new(
            "Illegal delete_bonds command: expected group style [args] [keywords]",
        ));
    }
    sim.print("System init for delete_bonds ...\n");
    crate::engine::styles::compute::mark_initialized(sim);
    let groupbit = sim
        .groups
        .bit(&args[0])
        .ok_or_else(|| CmdError::at("Cannot find delete_bonds group ID", &args[0]))?;
    #[derive(PartialEq)]
    enum Style {
        Multi,
        Atom,
        Bond,
        Stats,
        Other,
    }
    let style = match args[1].as_str() {
        "multi" => Style::Multi,
        "atom" => Style::Atom,
        "bond" => Style::Bond,
        "stats" => Style::Stats,
        "angle" | "dihedral" | "improper" => Style::Other,
        w => {
            return Err(CmdError::at(
                format!("Illegal delete_bonds command: unknown style {w}"),
                w,
            ))
        }
    };
    let mut iarg = 2;
    let mut tlist: Vec<bool> = Vec::new();
    if style != Style::Multi && style != Style::Stats {
        let w = args.get(2).ok_or_else(|| {
            CmdError::new(format!(
                "Illegal delete_bonds command: {} needs a type",
                args[1]
            ))
        })?;
        let n = match style {
            Style::Atom => sim.atoms.ntypes,
            Style::Bond => sim.atoms.nbondtypes,
            _ => 0,
        };
        tlist = vec![false; n + 1];
        if style != Style::Other {
            let (lo, hi) = crate::engine::styles::pair::api::bounds(w, n)?;
            tlist[lo..=hi].iter_mut().for_each(|t| *t = true);
        }
        iarg = 3;
    }
    let (mut any, mut undo, mut remove, mut special) = (false, false, false, false);
    for w in &args[iarg..] {
        match w.as_str() {
            "any" => any = true,
            "undo" => undo = true,
            "remove" => remove = true,
            "special" => special = true,
            "induce" => {}
            _ => {
                return Err(CmdError::at(
                    format!("Illegal delete_bonds command: unknown keyword {w}"),
                    w.as_str(),
                ))
            }
        }
    }
    sim.atoms.clear_ghosts();
    sim.domain.pbc(&mut sim.atoms)?;
    sim.domain.reset_box(&sim.atoms);
    sim.print("Deleting bonds ...\n");
    let a = &mut sim.atoms;
    a.rebuild_map();
    let n = a.nlocal;
    let consider = |a: &crate::engine::system::atoms::Atoms, i: usize, j: usize| {
        let (mi, mj) = (a.mask[i] & groupbit != 0, a.mask[j] & groupbit != 0);
        if any {
            mi || mj
        } else {
            mi && mj
        }
    };
    if matches!(style, Style::Multi | Style::Atom | Style::Bond) {
        for i in 0..n {
            for m in 0..a.bonds[i].len() {
                let b = a.bonds[i][m];
                let Some(&j) = a.map.get(&b.partner) else {
                    return Err(CmdError::new("Bond atom missing in delete_bonds"));
                };
                if !consider(a, i, j) {
                    continue;
                }
                let flag = match style {
                    Style::Multi => true,
                    Style::Atom => tlist[a.typ[i]] || tlist[a.typ[j]],
                    _ => tlist
                        .get(b.btype.unsigned_abs() as usize)
                        .copied()
                        .unwrap_or(false),
                };
                if flag {
                    let t = &mut a.bonds[i][m].btype;
                    if (!undo && *t > 0) || (undo && *t < 0) {
                        *t = -*t;
                    }
                }
            }
        }
    }
    if remove {
        for i in 0..n {
            let mut m = 0;
            while m < a.bonds[i].len() {
                let b = a.bonds[i][m];
                let j = a.map.get(&b.partner).copied();
                if b.btype <= 0 && j.is_some_and(|j| consider(a, i, j)) {
                    a.bonds[i].swap_remove(m);
                } else {
                    m += 1;
                }
            }
        }
    }
    let (mut on, mut off) = (0usize, 0usize);
    for i in 0..n {
        for b in &a.bonds[i] {
            if b.btype > 0 {
                on += 1;
            } else {
                off += 1;
            }
        }
    }
    let total = a.nbonds();
    sim.print(&format!(
        "  {total} total bonds, {on} turned on, {off} turned off\n"
    ));
    if special {
        super::rebuild_special(sim)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {

    fn warns(soft: &str) -> bool {
        let deck = format!(
            "units lj\natom_style hybrid sph bond\nregion b block 0 4 0 4 0 4\n\
             create_box 2 b bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 8\n\
             create_atoms 2 single 1 1 1\ncreate_atoms 2 single 2.4 1 1\n\
             create_atoms 1 single 3 3 3\nmass * 1\nbond_style harmonic\nbond_coeff 1 1 1\n\
             neighbor 0.3 bin\npair_style hybrid/overlay sph/taitwater/morris soft 1.0\n\
             pair_coeff * * sph/taitwater/morris 1 10 0.1 1.6\n{soft}\n\
             group s type 2\ncreate_bonds many s s 1 1.3 1.43\n"
        );
        let out = crate::engine::run_captured(&deck);
        assert!(out.contains("Added 1 bonds"), "{out}");
        out.contains("Create_bonds max distance > minimum neighbor cutoff")
    }

    /// lmp 22 Jul 2025: each hybrid sub-style's largest cutoff + skin counts in the minimum.
    #[test]
    fn create_bonds_min_cutoff_warning_counts_substyles() {
        assert!(warns("pair_coeff 1 2 soft 2.0 1.12"));
        assert!(!warns("pair_coeff 1 2 soft 2.0 1.14"));
        assert!(!warns(
            "pair_coeff * * soft 0.0 1.6\npair_coeff 1 2 soft 2.0 1.0"
        ));
    }
}
