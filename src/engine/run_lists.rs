//! The run loop's neighbour-list helpers: the lists LAMMPS builds with a hybrid sub-style's
//! own cutoff, and `-sf opt`'s split of list rows into near parts (`run.rs` calls them).

use super::Sim;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::neighbor::{self, BuildParams};
use crate::engine::system::neighlist::NeighList;

/// The lists LAMMPS builds with a hybrid sub-style's own cutoff C (`system/sublists.rs`):
/// NBin bins of 0.5 C (or the user's bin size), an NStencil of C, every type pair within C,
/// the deck's exclusions; a half list of newton on, as LAMMPS's half/bin/atomonly/newton.
pub(super) fn build_custom(sim: &mut Sim) -> CmdResult {
    let mut custom = std::mem::take(&mut sim.neighbor.lists.custom);
    for (c, list) in custom.iter_mut() {
        let nt = sim.neighbor.cutneighsq.len();
        let cutneighsq = vec![vec![*c * *c; nt]; nt];
        let params = BuildParams {
            cutneighsq: &cutneighsq,
            cutneighmax: *c,
            want_full: false,
            halffull: false,
            full_pairs: &[],
            ..sim.neighbor_params()
        };
        *list = neighbor::build(&sim.atoms, &sim.domain, &params)?.0;
    }
    sim.neighbor.lists.custom = custom;
    Ok(())
}

/// The partition margin of an opt run, as a fraction of the skin (`partition_lists`).
/// Measured on the bench decks (1 thread, loop time) against no partition, 0.5 and 1, and
/// against partitioning anew between builds: water collapse −1 %, shock tube −8 %, the
/// others within ±2 % (a partition costs about 5 ns per list entry, so doing it between
/// builds cost more than it saved).
pub(super) const PART_MARGIN: f64 = 0.25;

/// `-sf opt`, at each build: each row of the lists with its neighbours within the force
/// cutoff plus the margin first (`NeighList::partition_inside`); the build's positions
/// (`xhold`) tell when an atom has moved half the margin (`near_expired`). Nothing when the
/// run has no margin. Called only at builds, before `xhold` is taken.
pub(super) fn partition_lists(sim: &mut Sim) {
    let m = sim.neighbor.part_margin;
    if m <= 0.0 {
        return;
    }
    // (cut + margin)² by type pair, flat with the stride of the 1-based table
    let nt = sim.cutforce.len();
    let mut reachsq = vec![-1.0; nt * nt];
    for (a, row) in sim.cutforce.iter().enumerate() {
        for (b, c) in row.iter().enumerate().take(nt) {
            reachsq[a * nt + b] = (c + m) * (c + m);
        }
    }
    let (x, typ) = (&sim.atoms.x, &sim.atoms.typ);
    let nb = &mut sim.neighbor;
    let l = &mut nb.lists;
    l.half.partition_inside(x, typ, &reachsq, nt);
    if let Some(f) = l.full.as_mut() {
        f.partition_inside(x, typ, &reachsq, nt);
    }
    for (_, c) in l.custom.iter_mut() {
        c.partition_inside(x, typ, &reachsq, nt);
    }
    l.order_id += 1;
    // the positions of the partition are the build's, `xhold` (kept right after this); only
    // a run with a margin ever sets this
    nb.near_live = true;
}

/// The lists' near parts no longer hold (`near_expired`): the opt loops walk whole rows
/// (still in their partitioned order, most pairs inside their cutoffs first) until the next
/// build partitions them anew.
pub(super) fn drop_near(sim: &mut Sim) {
    let l = &mut sim.neighbor.lists;
    l.half.near.clear();
    if let Some(f) = l.full.as_mut() {
        f.near.clear();
    }
    for (_, c) in l.custom.iter_mut() {
        c.near.clear();
    }
    l.order_id += 1;
    sim.neighbor.near_live = false;
}

/// Whether the lists have near parts and an owned atom has moved half the partition margin
/// since the partition: a pair of a far part might then be inside its cutoff, so the near
/// parts are dropped (`drop_near`). (A margin a little under the real one keeps rounding on
/// the safe side.)
pub(super) fn near_expired(sim: &mut Sim) -> bool {
    let margin = sim.neighbor.part_margin * (1.0 - 1e-6);
    sim.neighbor.near_live && neighbor::moved_beyond(moved_sq(sim), margin)
}

/// The largest squared displacement of an owned atom since the last build, scanned once a
/// step (the `check yes` test, the needless-build test and the near parts' expiry all read
/// it; x does not change between them).
pub(super) fn moved_sq(sim: &mut Sim) -> f64 {
    if let Some((step, m)) = sim.neighbor.moved {
        if step == sim.ntimestep {
            return m;
        }
    }
    let m = neighbor::max_moved_sq(&sim.atoms, &sim.neighbor.xhold, sim.nthreads);
    sim.neighbor.moved = Some((sim.ntimestep, m));
    m
}

/// LAMMPS's "Neighbor list overflow" (MyPage::vgot): a row of a built list longer than
/// `neigh_modify one`. The lists checked are the ones this engine built (under `-sf opt` a
/// binned half list where LAMMPS may keep a full one: rows about half as long).
pub(super) fn overflow_check(sim: &Sim) -> CmdResult {
    let l = &sim.neighbor.lists;
    let longest =
        |n: &NeighList| n.offsets.windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0) as i64;
    let most = std::iter::once(&l.half)
        .chain(l.full.as_ref())
        .chain(l.custom.iter().map(|(_, c)| c))
        .map(longest)
        .max()
        .unwrap_or(0);
    if most > sim.neigh.one {
        return Err(
            CmdError::new("Neighbor list overflow, boost neigh_modify one").hint(format!(
                "an atom has {most} neighbours within the pair cutoff + skin, more than \
                 neigh_modify one {} allows: `neigh_modify one {most} page {}` (page at least \
                 10x one), or a smaller cutoff or skin",
                sim.neigh.one,
                (10 * most).max(sim.neigh.page)
            )),
        );
    }
    Ok(())
}
