//! Special (1-2, 1-3, 1-4) neighbor lists from the bond topology only, as LAMMPS's
//! `Special::build` makes them (spec §7.2): 1-2 = bond partners (both directions), 1-3 =
//! the other partners of each 1-2 partner, 1-4 = the partners of each 1-3 partner; each list
//! loses self and duplicates, then the combined list keeps each atom at its lowest level.
//! Stored by tag in `atoms.special[i]` with cumulative counts in `atoms.nspecial[i]`.
#![allow(clippy::needless_range_loop)]

use crate::engine::Sim;

fn dedup(tag: i64, list: &mut Vec<i64>) {
    let mut seen: std::collections::HashSet<i64, crate::engine::system::atoms::TagHash> =
        std::collections::HashSet::with_capacity_and_hasher(list.len() + 1, Default::default());
    seen.insert(tag);
    list.retain(|t| seen.insert(*t));
}

fn fmt_w(v: f64) -> String {
    format!("{:<8}", crate::format::fmt_g(v, 6))
}

/// Rebuild the special lists of all owned atoms; `verbose` prints LAMMPS's log lines.
pub fn build(sim: &mut Sim, verbose: bool) {
    let t0 = std::time::Instant::now();
    let mut out = String::new();
    let (lj, coul) = (sim.special_lj, sim.special_coul);
    if verbose {
        out += &format!(
            "Finding 1-2 1-3 1-4 neighbors ...\n  special bond factors lj:    {} {} {}\n  special bond factors coul:  {} {} {}\n",
            fmt_w(lj[1]),
            fmt_w(lj[2]),
            fmt_w(lj[3]),
            fmt_w(coul[1]),
            fmt_w(coul[2]),
            fmt_w(coul[3])
        );
    }
    let atoms = &mut sim.atoms;
    atoms.rebuild_map();
    let n = atoms.nlocal;
    let local = |atoms: &crate::engine::system::atoms::Atoms, t: i64| atoms.map.get(&t).copied();

    // 1-2: every bond (on or off) seen from both atoms
    let mut onetwo: Vec<Vec<i64>> = vec![Vec::new(); n];
    for i in 0..n {
        for b in &atoms.bonds[i] {
            onetwo[i].push(b.partner);
            if let Some(m) = local(atoms, b.partner) {
                onetwo[m].push(atoms.tag[i]);
            }
        }
    }
    let maxlen = |l: &[Vec<i64>]| l.iter().map(|v| v.len()).max().unwrap_or(0);
    if verbose {
        out += &format!("{:>6} = max # of 1-2 neighbors\n", maxlen(&onetwo));
    }
    let mut onethree: Vec<Vec<i64>> = vec![Vec::new(); n];
    let mut onefour: Vec<Vec<i64>> = vec![Vec::new(); n];
    let all13 = lj[2] == 1.0 && coul[2] == 1.0 && lj[3] == 1.0 && coul[3] == 1.0;
    if !all13 {
        for i in 0..n {
            let l = &onetwo[i];
            for (j, &tj) in l.iter().enumerate() {
                if let Some(m) = local(atoms, tj) {
                    for (k, &tk) in l.iter().enumerate() {
                        if j != k {
                            onethree[m].push(tk);
                        }
                    }
                }
            }
        }
        if verbose {
            out += &format!("{:>6} = max # of 1-3 neighbors\n", maxlen(&onethree));
        }
        let all14 = lj[3] == 1.0 && coul[3] == 1.0;
        if !all14 {
            for i in 0..n {
                for &tj in &onethree[i] {
                    if let Some(m) = local(atoms, tj) {
                        onefour[m].extend_from_slice(&onetwo[i]);
                    }
                }
            }
            if verbose {
                out += &format!("{:>6} = max # of 1-4 neighbors\n", maxlen(&onefour));
            }
        }
        for i in 0..n {
            let t = atoms.tag[i];
            dedup(t, &mut onetwo[i]);
            dedup(t, &mut onethree[i]);
            dedup(t, &mut onefour[i]);
        }
        // dmp has no angles or dihedrals: trimming by them empties the lists
        if sim.special_angle {
            let c: usize = onethree.iter().map(|v| v.len()).sum();
            if verbose {
                out += &format!("  {} = # of 1-3 neighbors before angle trim\n", c);
                out += &format!("  {} = # of 1-3 neighbors after angle trim\n", 0);
            }
            onethree.iter_mut().for_each(|v| v.clear());
        }
        if sim.special_dihedral && !all14 {
            let c: usize = onefour.iter().map(|v| v.len()).sum();
            if verbose {
                out += &format!("  {} = # of 1-4 neighbors before dihedral trim\n", c);
                out += &format!("  {} = # of 1-4 neighbors after dihedral trim\n", 0);
            }
            onefour.iter_mut().for_each(|v| v.clear());
        }
    } else {
        for i in 0..n {
            let t = atoms.tag[i];
            dedup(t, &mut onetwo[i]);
        }
    }
    // combine, keeping each atom at its lowest level
    let mut maxspecial = 0;
    for i in 0..n {
        let mut s = std::mem::take(&mut onetwo[i]);
        let n12 = s.len();
        s.append(&mut onethree[i]);
        dedup(atoms.tag[i], &mut s);
        let n13 = s.len();
        s.append(&mut onefour[i]);
        dedup(atoms.tag[i], &mut s);
        let n14 = s.len();
        maxspecial = maxspecial.max(n14);
        atoms.special[i] = s;
        atoms.nspecial[i] = [n12, n13, n14];
    }
    if verbose {
        // LAMMPS keeps atom->maxspecial (1 + extra from create_box) and adds the extra once more
        let extra = atoms.extra_special_per_atom;
        let shown = (1 + 2 * extra).max(maxspecial + extra);
        out += &format!("{:>6} = max # of special neighbors\n", shown);
        out += &format!(
            "  special bonds CPU = {:.3} seconds\n",
            t0.elapsed().as_secs_f64()
        );
        sim.print(&out);
    }
}
