//! What a run writes about itself: the memory estimate printed at setup ("Per MPI rank memory
//! allocation") and the summary after the last step (LAMMPS's Finish::end: loop time,
//! performance, the per-stage timer table, atom and neighbor counts, builds).

use crate::engine::system::timer::STAGE_NAMES;
use crate::engine::Sim;

/// An estimate of the engine's memory in MB (per-atom arrays and neighbor lists).
pub fn memory_mb(sim: &Sim) -> f64 {
    use std::mem::size_of;
    let a = &sim.atoms;
    // the per-atom arrays as allocated (capacity, not length), bonds and special lists, the
    // neighbor lists with their offsets, the hold copy of positions and the bond list
    let v3 = size_of::<[f64; 3]>();
    let f8 = size_of::<f64>();
    let arrays = (a.x.capacity() + a.v.capacity() + a.f.capacity() + a.vest.capacity()) * v3
        + (a.rho.capacity()
            + a.drho.capacity()
            + a.esph.capacity()
            + a.desph.capacity()
            + a.cv.capacity())
            * f8
        + a.tag.capacity() * 8
        + a.typ.capacity() * size_of::<usize>()
        + a.mask.capacity() * 4
        + a.image.capacity() * 12
        + a.molecule.capacity() * 8
        + a.bonds.capacity() * size_of::<Vec<crate::engine::system::atoms::Bond>>()
        + a.bonds
            .iter()
            .map(|b| b.capacity() * size_of::<crate::engine::system::atoms::Bond>())
            .sum::<usize>()
        + a.special.capacity() * size_of::<Vec<i64>>()
        + a.special.iter().map(|s| s.capacity() * 8).sum::<usize>()
        + a.nspecial.capacity() * 24
        + a.ghost_src.capacity() * 8
        + a.ghost_parent.capacity() * 8
        + a.ghost_shift.capacity() * v3;
    let list = |l: &crate::engine::system::neighbor::NeighList| {
        l.neigh.capacity() * 4 + l.offsets.capacity() * 4
    };
    let n = &sim.neighbor;
    let bytes = arrays
        + list(&n.lists.half)
        + n.lists.full.as_ref().map_or(0, list)
        + n.xhold.capacity() * v3
        + n.bondlist.capacity() * size_of::<(usize, usize, i32)>()
        + n.lists.half.near.capacity() * 4
        + n.lists.full.as_ref().map_or(0, |l| l.near.capacity() * 4)
        + sim.pair.as_ref().map_or(0, |p| p.scratch_bytes());
    bytes as f64 / 1024.0 / 1024.0
}

/// The summary LAMMPS prints after a run (Finish::end).
pub fn finish(sim: &mut Sim, wall: f64, nsteps: u64, post: bool) {
    let natoms = sim.atoms.nlocal;
    let mut s = format!(
        "Loop time of {} on 1 procs for {} steps with {} atoms\n\n",
        crate::format::fmt_g(wall, 6),
        nsteps,
        natoms
    );
    if !post {
        sim.print(&s);
        return;
    }
    if matches!(sim.units.name, "lj" | "real" | "metal") && wall > 0.0 {
        let tps = nsteps as f64 / wall;
        let per_day = 86400.0 * tps * sim.dt;
        let unit = if sim.units.name == "lj" {
            "tau/day"
        } else {
            "ns/day"
        };
        let per_day = if sim.units.name == "lj" {
            per_day
        } else {
            per_day * 1e-6
        };
        let asps = tps * natoms as f64;
        let (v, u) = if asps > 1e6 {
            (asps / 1e6, "Matom-step/s")
        } else {
            (asps / 1e3, "katom-step/s")
        };
        s += &format!("Performance: {per_day:.3} {unit}, {tps:.3} timesteps/s, {v:.3} {u}\n");
    }
    s += &format!(
        "100.0% CPU use with 1 MPI tasks x {} OpenMP threads\n\n",
        sim.nthreads
    );
    s += "MPI task timing breakdown:\nSection |  min time  |  avg time  |  max time  |%varavg| %total\n---------------------------------------------------------------\n";
    let mut sum = 0.0;
    for (k, name) in STAGE_NAMES.iter().enumerate() {
        if *name == "Bond" && !sim.atoms.style.bonds {
            continue;
        }
        let t = sim.timer.t[k];
        sum += t;
        let tg = crate::format::fmt_g(t, 5);
        s += &format!(
            "{:<8}| {:<10} | {:<10} | {:<10} |   0.0 | {:>5.2}\n",
            name,
            tg,
            tg,
            tg,
            if wall > 0.0 { 100.0 * t / wall } else { 0.0 }
        );
    }
    let other = (wall - sum).max(0.0);
    s += &format!(
        "Other   |            | {:<10} |            |       | {:>5.2}\n\n",
        crate::format::fmt_g(other, 4),
        if wall > 0.0 {
            100.0 * other / wall
        } else {
            0.0
        }
    );
    let nghost = sim.atoms.nghost();
    let nneigh =
        sim.neighbor.lists.half.total() + sim.neighbor.lists.full.as_ref().map_or(0, |l| l.total());
    for (label, v) in [("Nlocal", natoms), ("Nghost", nghost), ("Neighs", nneigh)] {
        s += &format!(
            "{:<8}{:>14} ave {:>14} max {:>14} min\nHistogram: 1 0 0 0 0 0 0 0 0 0\n",
            format!("{label}:"),
            v,
            v,
            v
        );
    }
    s += &format!("\nTotal # of neighbors = {nneigh}\n");
    if natoms > 0 {
        s += &format!(
            "Ave neighs/atom = {}\n",
            crate::format::fmt_g(nneigh as f64 / natoms as f64, 8)
        );
    }
    if sim.atoms.style.molecular && natoms > 0 {
        let ns: usize = sim.atoms.nspecial[..natoms].iter().map(|n| n[2]).sum();
        s += &format!(
            "Ave special neighs/atom = {}\n",
            crate::format::fmt_g(ns as f64 / natoms as f64, 8)
        );
    }
    // LAMMPS Finish: the dangerous-build count only when builds are checked (`check yes`)
    s += &format!("Neighbor list builds = {}\n", sim.neighbor.nbuild_run);
    if sim.neigh.check {
        s += &format!("Dangerous builds = {}\n", sim.neighbor.ndanger_run);
    } else {
        s += "Dangerous builds not checked\n";
    }
    if sim.neighbor.nskip_run > 0 {
        s += &format!(
            "dmp -sf opt: {} scheduled builds left out (no atom had moved half the skin or left the box)\n",
            sim.neighbor.nskip_run
        );
    }
    if sim.neighbor.part_margin > 0.0 {
        s += &format!(
            "dmp -sf opt: list rows split at builds at the cutoff + {} (whole rows walked after {} of the builds, once an atom had moved half that margin)\n",
            crate::format::fmt_g(sim.neighbor.part_margin, 6),
            sim.neighbor.near_dropped_run
        );
    }
    sim.nbuilds_total += sim.neighbor.nbuild_run;
    sim.ndanger += sim.neighbor.ndanger_run;
    sim.print(&s);
}
