//! `run` and the Verlet integrator in LAMMPS's exact order (spec §3): init and setup at each
//! run, then per step initial_integrate → post_integrate → neighbor decision (forward comm or
//! rebuild) → force clear → pre_force → pair → bond → reverse comm → post_force →
//! final_integrate → end_of_step → output.

use super::run_lists::{
    build_custom, drop_near, moved_sq, near_expired, overflow_check, partition_lists, PART_MARGIN,
};
use super::system::comm;
use super::{illegal, CmdEntry, Sim};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::fix::api::hook;
use crate::engine::system::atoms::V3;
use crate::engine::system::neighbor::{self, BuildParams};
use crate::engine::system::timer::Stage;
use crate::input::boundary::CommandCtx;
use rayon::prelude::*;
use std::time::Instant;

fn cmd_run(sim: &mut Sim, args: &[String], ctx: &mut CommandCtx) -> CmdResult {
    if args.is_empty() {
        return Err(illegal("run", "missing argument(s)"));
    }
    sim.require_box("Run")?;
    let ra = crate::input::run_args::parse(args, sim.ntimestep)?;
    if ra.every.is_some() {
        return Err(CmdError::at(
            "run ... every must be handled by the input layer",
            "every",
        ));
    }
    let (nsteps, pre, post, start, stop) = (ra.nsteps, ra.pre, ra.post, ra.start, ra.stop);
    // LAMMPS keeps the step in a 64-bit signed integer (Update::ntimestep, bigint)
    if (sim.ntimestep as u128) + (nsteps as u128) > i64::MAX as u128 {
        return Err(CmdError::new("Too many timesteps"));
    }
    if ctx.skiprun {
        sim.print("Skipping run as requested by -skiprun\n");
        return Ok(());
    }
    sim.firststep = sim.ntimestep;
    sim.laststep = sim.ntimestep + nsteps;
    sim.beginstep = start.unwrap_or(sim.firststep);
    sim.endstep = stop.unwrap_or(sim.laststep);
    flush(sim, ctx);
    sim.in_run = true;
    let r = run_body(sim, nsteps, pre, post, ctx);
    sim.in_run = false;
    sim.firststep = 0;
    sim.laststep = 0;
    r
}

fn run_body(sim: &mut Sim, nsteps: u64, pre: bool, post: bool, ctx: &mut CommandCtx) -> CmdResult {
    if pre || sim.first_run {
        init(sim)?;
        setup(sim)?;
    } else {
        crate::engine::output::thermo::setup(sim)?;
        crate::engine::output::dump::setup(sim)?;
    }
    sim.first_run = false;
    flush(sim, ctx);
    sim.timer.reset();
    let t0 = Instant::now();
    let signals = crate::engine::setup::restart::signal_guard(sim);
    let r = run_steps(sim, nsteps, ctx);
    drop(signals);
    let wall = t0.elapsed().as_secs_f64();
    for k in 0..sim.fixes.len() {
        if let Some(Err(e)) = sim.with_fix(k, |f, s| f.post_run(s)) {
            flush(sim, ctx);
            return Err(e);
        }
    }
    for d in &mut sim.dumps {
        d.flush();
    }
    match r {
        Ok(done) => {
            crate::engine::output::run_summary::finish(sim, wall, done, post);
            flush(sim, ctx);
            Ok(())
        }
        Err(e) => {
            flush(sim, ctx);
            Err(e)
        }
    }
}

/// Move text collected during the run to screen and log (keeps the log in order).
fn flush(sim: &mut Sim, ctx: &mut CommandCtx) {
    let t = std::mem::take(&mut sim.pending_out);
    if !t.is_empty() {
        ctx.out.both(&t);
        ctx.out.flush();
    }
}

/// lmp->init(): cutoffs, masses, fixes, computes.
pub fn init(sim: &mut Sim) -> CmdResult {
    let nt = sim.atoms.ntypes;
    sim.atoms.check_mass()?;
    // LAMMPS Neighbor::init
    let ng = &sim.neigh;
    if ng.delay > 0 && ng.delay % ng.every != 0 {
        return Err(CmdError::new(
            "Neighbor delay must be 0 or multiple of every setting",
        ));
    }
    if ng.page < 10 * ng.one {
        return Err(CmdError::new(
            "Neighbor page size must be >= 10x the one atom setting",
        ));
    }
    sim.cutforce = vec![vec![0.0; nt + 1]; nt + 1];
    sim.cutforce_max = 0.0;
    let mut want_full = false;
    let mut halffull = false;
    crate::engine::styles::compute::stress_atom::init_run(sim)?; // stress/atom hook
    if let Some(p) = sim.pair.as_mut() {
        for i in 1..=nt {
            for j in i..=nt {
                let c = p.init_one(i, j)?;
                sim.cutforce[i][j] = c;
                sim.cutforce[j][i] = c;
                sim.cutforce_max = sim.cutforce_max.max(c);
            }
        }
        want_full = p.full_list();
        sim.neighbor.full_pairs = (0..=nt)
            .map(|i| {
                (0..=nt)
                    .map(|j| i > 0 && j > 0 && p.full_pair(i, j))
                    .collect()
            })
            .collect();
        // an opt run builds the binned half list (half the candidates of the full stencil)
        // unless a style's numbers depend on the exact run's pair ownership
        halffull = p.full_in_exact() && (!p.runs_opt() || p.owner_sensitive());
        let nmix = nt * (nt.saturating_sub(1)) / 2;
        sim.print(&format!(
            "Generated 0 of {nmix} mixed pair_coeff terms from geometric mixing rule\n"
        ));
    }
    sim.regions_init()?; // LAMMPS domain->init(): each region's init
    let skin = sim.neigh.skin;
    let opt = sim.pair.as_ref().is_some_and(|p| p.runs_opt());
    let in_order = sim.pair.as_ref().is_some_and(|p| p.row_order_sensitive());
    let nb = &mut sim.neighbor;
    // `-sf opt`: the lists' rows partitioned at each build (`partition_lists`), unless a
    // style needs its rows in list order
    nb.part_margin = if opt && !in_order {
        PART_MARGIN * skin
    } else {
        0.0
    };
    nb.near_dropped_run = 0;
    nb.cutneighsq = vec![vec![0.0; nt + 1]; nt + 1];
    nb.cutneighmax = 0.0;
    for i in 1..=nt {
        for j in 1..=nt {
            let c = if sim.pair.is_some() {
                sim.cutforce[i][j] + skin
            } else {
                0.0
            };
            nb.cutneighsq[i][j] = c * c;
            nb.cutneighmax = nb.cutneighmax.max(c);
        }
    }
    // hybrid sub-style lists with a cutoff of their own (`system/sublists.rs`)
    let mut cutneighmin = f64::INFINITY;
    for i in 1..=nt {
        for j in 1..=nt {
            let c = sim.cutforce[i][j];
            if c > 0.0 {
                cutneighmin = cutneighmin.min((c * c).sqrt() + skin);
            }
        }
    }
    let cutneighmax = sim.neighbor.cutneighmax;
    let custom = match sim.pair.as_mut() {
        Some(p) => p.sublist_plan(skin, cutneighmin, cutneighmax),
        None => Vec::new(),
    };
    sim.neighbor.lists.custom = custom
        .into_iter()
        .map(|c| (c, neighbor::NeighList::default()))
        .collect();
    let (cutghost, comm_warning) = sim.comm_cutoff(sim.neighbor.cutneighmax);
    let nb = &mut sim.neighbor;
    nb.cutghost = cutghost;
    if sim.pair.is_none() {
        nb.cutghost = nb.cutghost.max(skin);
    }
    sim.neighbor.lists.full = None;
    sim.neighbor.want_full = want_full;
    sim.neighbor.halffull = halffull;
    let n = &sim.neighbor;
    crate::engine::system::memory::ghost_guard(
        &sim.domain,
        sim.atoms.nlocal,
        n.cutneighmax,
        n.cutghost,
        sim.neigh.binsize_user,
    )?;
    // stored fix state no fix took (LAMMPS Modify::init), then fixes and computes in order
    crate::engine::styles::fix::restart_state::report_unused(sim);
    for k in 0..sim.fixes.len() {
        if let Some(Err(e)) = sim.with_fix(k, |f, s| f.init(s)) {
            return Err(e);
        }
    }
    for k in 0..sim.computes.len() {
        if let Some(Err(e)) = sim.with_compute(k, |c, s| c.init(s)) {
            return Err(e);
        }
    }
    crate::engine::styles::compute::mark_initialized(sim);
    if !sim.fixes.iter().flatten().any(|f| f.time_integrate()) {
        sim.print("WARNING: No fixes with time integration, atoms won't move\n");
    }
    report_loops(sim);
    if sim.pair.is_some() {
        let pname = sim
            .pair
            .as_ref()
            .map(|p| p.name().to_string())
            .unwrap_or_default();
        if let Some(w) = &comm_warning {
            sim.print(w);
        }
        let n = &sim.neighbor;
        sim.print(&format!(
            "Neighbor list info ...\n  update: every = {} steps, delay = {} steps, check = {}\n  max neighbors/atom: {}, page size: {}\n  master list distance cutoff = {}\n  ghost atom cutoff = {}\n  (1) pair {pname}, perpetual\n      attributes: half, newton on\n",
            sim.neigh.every,
            sim.neigh.delay,
            if sim.neigh.check { "yes" } else { "no" },
            sim.neigh.one,
            sim.neigh.page,
            crate::format::fmt_g(n.cutneighmax, 8),
            crate::format::fmt_g(n.cutghost, 8),
        ));
    }
    Ok(())
}

fn build_params(sim: &Sim) -> BuildParams<'_> {
    sim.neighbor_params()
}

/// pbc → box reset → exchange (lost atoms) → sort → borders → lists → bond list.
pub fn rebuild(sim: &mut Sim, setup: bool) -> CmdResult {
    sim.atoms.clear_ghosts();
    sim.domain.pbc(&mut sim.atoms)?;
    sim.domain.reset_box(&sim.atoms);
    exchange(sim)?;
    if sim.sort_every > 0 && sim.pair.is_some() && (setup || sim.ntimestep >= sim.next_sort) {
        sort_atoms(sim);
        sim.next_sort = (sim.ntimestep / sim.sort_every) * sim.sort_every + sim.sort_every;
    }
    comm::borders(&mut sim.atoms, &sim.domain, sim.neighbor.cutghost);
    if sim.pair.is_some() {
        let (half, full) = neighbor::build(&sim.atoms, &sim.domain, &build_params(sim))?;
        build_custom(sim)?;
        let l = &mut sim.neighbor.lists;
        l.half = half;
        l.full = full;
        l.build_id += 1;
        l.order_id += 1;
        partition_lists(sim);
        overflow_check(sim)?;
    }
    sim.neighbor.xhold = sim.atoms.x[..sim.atoms.nlocal].to_vec();
    sim.neighbor.moved = None;
    sim.neighbor.ago = 0;
    sim.neighbor.last_build = sim.ntimestep;
    if !setup {
        sim.neighbor.nbuild_run += 1;
    }
    if sim.atoms.style.bonds {
        crate::engine::styles::bond::build_list(sim)?;
    }
    Ok(())
}

/// One-process comm->exchange(): atoms outside the box in a simulated dimension are lost,
/// periodic or not (pbc moved them by one period at most); `thermo` reports the loss.
fn exchange(sim: &mut Sim) -> CmdResult {
    let (lo, hi) = (sim.domain.boxlo, sim.domain.boxhi);
    let before = sim.atoms.nlocal;
    for d in 0..sim.domain.dimension {
        let mut i = 0;
        while i < sim.atoms.nlocal {
            if outside_box(sim.atoms.x[i][d], lo[d], hi[d]) {
                sim.atoms.delete(i);
            } else {
                i += 1;
            }
        }
    }
    if sim.atoms.nlocal != before {
        sim.atoms_changed();
    }
    Ok(())
}

/// Whether a coordinate lies outside [lo, hi) of its dimension: the atom is lost at the next
/// exchange (`exchange`), so a build that would do it is never left out (`opt_build_needless`).
#[inline]
fn outside_box(x: f64, lo: f64, hi: f64) -> bool {
    x < lo || x >= hi
}

/// LAMMPS Atom::sort(): stable spatial bin sort of owned atoms.
fn sort_atoms(sim: &mut Sim) {
    let binsize = if sim.sort_binsize > 0.0 {
        sim.sort_binsize
    } else {
        0.5 * sim.neighbor.cutneighmax
    };
    if binsize <= 0.0 {
        return;
    }
    let lo = sim.domain.boxlo;
    let prd = sim.domain.prd();
    let mut nb = [1usize; 3];
    let mut inv = [0.0; 3];
    for d in 0..3 {
        if d == 2 && sim.domain.dimension == 2 {
            nb[d] = 1;
        } else {
            nb[d] = ((prd[d] * (1.0 / binsize)) as usize).max(1);
        }
        inv[d] = nb[d] as f64 / prd[d];
    }
    if nb[0].saturating_mul(nb[1]).saturating_mul(nb[2]) > 50_000_000 {
        return;
    }
    let n = sim.atoms.nlocal;
    let mut key: Vec<usize> = Vec::with_capacity(n);
    for i in 0..n {
        let x = sim.atoms.x[i];
        let mut c = [0usize; 3];
        for d in 0..3 {
            let v = ((x[d] - lo[d]) * inv[d]) as isize;
            c[d] = v.clamp(0, nb[d] as isize - 1) as usize;
        }
        key.push((c[2] * nb[1] + c[1]) * nb[0] + c[0]);
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| key[i]);
    if order.iter().enumerate().any(|(k, &i)| k != i) {
        sim.atoms.permute(&order);
        sim.atoms_changed();
    }
}

fn force_clear(sim: &mut Sim) {
    let a = &mut sim.atoms;
    let sph = a.style.sph;
    if sim.nthreads > 1 && a.f.len() >= crate::engine::system::PAR_ATOMS {
        // fixed chunks of all three arrays (no reduction: any split gives the same zeros)
        const C: usize = 4096;
        if sph {
            let n = a.f.len();
            a.f.par_chunks_mut(C)
                .zip(a.drho[..n].par_chunks_mut(C))
                .zip(a.desph[..n].par_chunks_mut(C))
                .for_each(|((f, dr), de)| {
                    f.fill([0.0; 3]);
                    dr.fill(0.0);
                    de.fill(0.0);
                });
        } else {
            a.f.par_chunks_mut(C).for_each(|f| f.fill([0.0; 3]));
        }
        return;
    }
    a.f.fill([0.0; 3]);
    if sph {
        a.drho.fill(0.0);
        a.desph.fill(0.0);
    }
}

fn hook_all(
    sim: &mut Sim,
    mask: u32,
    f: fn(&mut dyn crate::engine::styles::fix::api::Fix, &mut Sim) -> CmdResult,
) -> CmdResult {
    for k in 0..sim.fixes.len() {
        let uses = sim.fixes[k]
            .as_ref()
            .is_some_and(|fx| fx.hooks() & mask != 0);
        if uses {
            if let Some(Err(e)) = sim.with_fix(k, |fx, s| f(fx, s)) {
                return Err(e);
            }
        }
    }
    Ok(())
}

/// Whether the virial must be tallied on the current step: LAMMPS sets vflag only on steps a
/// pressure consumer registered (thermo and dump output, end_of_step fixes that are due), or
/// on every step once a fix evaluates variables in its per-step hooks.
fn virial_due(sim: &Sim) -> bool {
    if sim.virial_every_step || output_due(sim) {
        return true;
    }
    let s = sim.ntimestep;
    sim.fixes.iter().flatten().any(|f| {
        f.hooks() & hook::END_OF_STEP != 0
            && f.nevery() > 0
            && s % f.nevery() == 0
            && f.reads_virial()
    })
}

/// Whether, on a step that tallies no virial (so no output, no due end-of-step fix and no
/// fix evaluating variables: `virial_due`), the forces of still atoms are read by nobody:
/// true when every fix is one that ignores them (`sph` integrates its own group, which is
/// then not still; `sph/stationary` reads drho and desph only; `gravity` and `enforce2d`
/// write forces, read none). Returns the groupbits of the `sph` fixes (the moving atoms).
fn still_pairs_unread(sim: &Sim) -> Option<u32> {
    let mut moving = 0u32;
    for f in sim.fixes.iter().flatten() {
        match f.style() {
            "sph" => moving |= f.groupbit(),
            "sph/stationary" | "gravity" | "enforce2d" => {}
            _ => return None,
        }
    }
    Some(moving)
}

/// Pair and bond forces, with the virial from Σ x·f (LAMMPS fdotr, newton on) when `virial`.
/// `cleared`: f, drho and desph hold the zeros of `force_clear` (no fix ran in between).
fn compute_forces(sim: &mut Sim, virial: bool, cleared: bool) -> CmdResult {
    sim.timer.stamp(Stage::Modify);
    sim.eng_vdwl = 0.0;
    sim.virial = [0.0; 6];
    let mut pair_virial = None;
    if let Some(mut p) = sim.pair.take() {
        let moving = still_pairs_unread(sim);
        let still = if virial { None } else { moving };
        let env = sim.pair_env(virial, (still, moving), cleared && sim.atoms.style.sph);
        let t = p.compute(&mut sim.atoms, &sim.neighbor.lists, &env);
        sim.pair = Some(p);
        sim.eng_vdwl = t.evdwl;
        pair_virial = t.virial;
    }
    if virial {
        sim.virial_step = Some(sim.ntimestep);
    }
    if let (Some(w), true) = (pair_virial, virial) {
        // an opt (gather) loop tallied the virial per pair: its ghosts hold no force
        sim.virial = w;
    } else if let (Some(_), true) = (&sim.pair, virial) {
        let a = &sim.atoms;
        let (x, f) = (&a.x[..], &a.f[..]);
        let add = |mut v: [f64; 6], i: usize| {
            let (x, f) = (x[i], f[i]);
            v[0] += x[0] * f[0];
            v[1] += x[1] * f[1];
            v[2] += x[2] * f[2];
            // LAMMPS virial_fdotr_compute: xy = fy·x, xz = fz·x, yz = fz·y (not symmetric
            // for non-central forces such as SPH viscosity)
            v[3] += x[0] * f[1];
            v[4] += x[0] * f[2];
            v[5] += x[1] * f[2];
            v
        };
        // one serial sum in atom order (LAMMPS's loop): a threaded fold would group the
        // terms by thread and change the bits with the thread count
        let v = (0..a.nall()).fold([0.0; 6], add);
        sim.virial = v;
    }
    sim.timer.stamp(Stage::Pair);
    sim.eng_bond = 0.0;
    if sim.atoms.style.bonds {
        crate::engine::styles::bond::compute(sim)?;
        sim.timer.stamp(Stage::Bond);
    }
    if virial && sim.vatom.on {
        crate::engine::styles::compute::stress_atom::tally(sim)?; // stress/atom hook
    }
    comm::reverse(&mut sim.atoms);
    sim.timer.stamp(Stage::Comm);
    Ok(())
}

/// Under `-sf opt`, say once per pair style which loop each style runs (LAMMPS prints the
/// accelerated style names in its neighbor-list info; dmp names the loop).
fn report_loops(sim: &mut Sim) {
    let Some(p) = sim.pair.as_ref() else {
        return;
    };
    if !p.runs_opt() && !crate::engine::setup::settings::opt_on(sim) {
        return;
    }
    let lines = p.loops();
    if lines != sim.loops_reported {
        let mut s = String::from("dmp -sf opt: pair loops:\n");
        for l in &lines {
            s.push_str(&format!("  {l}\n"));
        }
        s.push_str(
            "  bonds, fixes and computes: exact loops (per atom or per bond; the same bits on any thread count)\n",
        );
        sim.print(&s);
        sim.loops_reported = lines;
    }
}

/// Verlet::setup.
pub fn setup(sim: &mut Sim) -> CmdResult {
    sim.timer.start();
    sim.natoms = sim.atoms.nlocal;
    sim.neighbor.nbuild_run = 0;
    sim.neighbor.ndanger_run = 0;
    sim.neighbor.nskip_run = 0;
    sim.comm_setup_warnings();
    hook_all(sim, hook::PRE_EXCHANGE, |f, s| f.pre_exchange(s))?;
    hook_all(sim, hook::PRE_NEIGHBOR, |f, s| f.pre_neighbor(s))?;
    rebuild(sim, true)?;
    // atoms were created one by one: drop the doubling slack once per run (ghosts included)
    sim.atoms.shrink_to_fit();
    hook_all(sim, hook::POST_NEIGHBOR, |f, s| f.post_neighbor(s))?;
    force_clear(sim);
    let cleared = !sim
        .fixes
        .iter()
        .flatten()
        .any(|f| f.hooks() & hook::SETUP_PRE_FORCE != 0);
    hook_all(sim, hook::SETUP_PRE_FORCE, |f, s| f.setup_pre_force(s))?;
    // LAMMPS's ghosts keep their old vest in the first force evaluation of a run; both
    // engines match that (the opt loops see each pair once, from the half list, as LAMMPS)
    sim.virial_every_step = sim.fixes.iter().flatten().any(|f| f.evaluates_variables());
    compute_forces(sim, true, cleared)?;
    crate::engine::styles::compute::setup_all(sim)?;
    hook_all(sim, hook::SETUP, |f, s| f.setup(s))?;
    sim.print(&format!(
        "Per MPI rank memory allocation (min/avg/max) = {0:.4} | {0:.4} | {0:.4} Mbytes\n",
        crate::engine::output::run_summary::memory_mb(sim)
    ));
    crate::engine::output::thermo::setup(sim)?;
    crate::engine::output::dump::setup(sim)?;
    Ok(())
}

fn decide(sim: &mut Sim) -> bool {
    if sim.force_reneighbor {
        sim.force_reneighbor = false;
        return true;
    }
    if crate::engine::setup::restart::reneighbor_due(sim) {
        return true;
    }
    let nb = &mut sim.neighbor;
    nb.ago += 1;
    let (every, delay) = (sim.neigh.every, sim.neigh.delay);
    if nb.ago >= delay && nb.ago % every == 0 {
        if sim.neigh.once {
            return false;
        }
        if !sim.neigh.check {
            if opt_build_needless(sim) {
                sim.neighbor.nskip_run += 1;
                return false;
            }
            return true;
        }
        let flag = neighbor::moved_beyond(moved_sq(sim), sim.neigh.skin);
        if flag && sim.neighbor.ago == every.max(delay) {
            sim.neighbor.ndanger_run += 1;
        }
        flag
    } else {
        false
    }
}

/// `-sf opt` under `check no`: a scheduled build that would change nothing but the order of the
/// neighbour lists is left out. That is so when no owned atom has moved half the skin since the
/// last build (every pair within its cutoff is still in the lists, LAMMPS's `check yes` test)
/// and none is outside the box in a simulated dimension (so pbc, exchange and lost-atom
/// accounting would do nothing), the box is not shrink-wrapped, and no fix acts at
/// re-neighbouring (pre_exchange, pre_neighbor, post_neighbor: deposit, rigid bodies, ...).
/// The exact engine builds on every scheduled step, as LAMMPS does, and so does an opt run of
/// a style whose numbers depend on its rows' order (`row_order_sensitive`: a build reorders
/// the rows).
fn opt_build_needless(sim: &mut Sim) -> bool {
    if !sim
        .pair
        .as_ref()
        .is_some_and(|p| p.runs_opt() && !p.row_order_sensitive())
        || sim.domain.nonperiodic_shrink()
    {
        return false;
    }
    let at_reneighbor = hook::PRE_EXCHANGE | hook::PRE_NEIGHBOR | hook::POST_NEIGHBOR;
    if sim
        .fixes
        .iter()
        .flatten()
        .any(|f| f.hooks() & at_reneighbor != 0)
    {
        return false;
    }
    let (lo, hi, dim) = (sim.domain.boxlo, sim.domain.boxhi, sim.domain.dimension);
    let x = &sim.atoms.x[..sim.atoms.nlocal];
    let outside = |p: &V3| (0..dim).any(|d| outside_box(p[d], lo[d], hi[d]));
    let any_outside = if sim.nthreads > 1 && x.len() >= crate::engine::system::PAR_ATOMS {
        x.par_iter().any(outside)
    } else {
        x.iter().any(outside)
    };
    !any_outside && !neighbor::moved_beyond(moved_sq(sim), sim.neigh.skin)
}

/// Run `n` steps; returns the number of steps completed.
fn run_steps(sim: &mut Sim, n: u64, ctx: &mut CommandCtx) -> CmdResult<u64> {
    let has = |sim: &Sim, m: u32| sim.fixes.iter().flatten().any(|f| f.hooks() & m != 0);
    sim.timer.start();
    for done in 0..n {
        crate::engine::system::awake::keep_awake();
        sim.ntimestep += 1;
        hook_all(sim, hook::INITIAL_INTEGRATE, |f, s| f.initial_integrate(s))?;
        if has(sim, hook::POST_INTEGRATE) {
            hook_all(sim, hook::POST_INTEGRATE, |f, s| f.post_integrate(s))?;
        }
        sim.timer.stamp(Stage::Modify);
        if !decide(sim) {
            comm::forward(&mut sim.atoms);
            if near_expired(sim) {
                drop_near(sim);
                sim.neighbor.near_dropped_run += 1;
            }
            sim.timer.stamp(Stage::Comm);
        } else {
            if has(sim, hook::PRE_EXCHANGE) {
                hook_all(sim, hook::PRE_EXCHANGE, |f, s| f.pre_exchange(s))?;
            }
            if has(sim, hook::PRE_NEIGHBOR) {
                hook_all(sim, hook::PRE_NEIGHBOR, |f, s| f.pre_neighbor(s))?;
            }
            rebuild(sim, false)?;
            sim.timer.stamp(Stage::Neigh);
            if has(sim, hook::POST_NEIGHBOR) {
                hook_all(sim, hook::POST_NEIGHBOR, |f, s| f.post_neighbor(s))?;
            }
        }
        force_clear(sim);
        let cleared = !has(sim, hook::PRE_FORCE);
        if !cleared {
            hook_all(sim, hook::PRE_FORCE, |f, s| f.pre_force(s))?;
        }
        let virial = virial_due(sim);
        compute_forces(sim, virial, cleared)?;
        hook_all(sim, hook::POST_FORCE, |f, s| f.post_force(s))?;
        hook_all(sim, hook::FINAL_INTEGRATE, |f, s| f.final_integrate(s))?;
        end_of_step(sim)?;
        sim.timer.stamp(Stage::Modify);
        // before anything is written, and every 100 steps so a blow-up stops soon
        let check = output_due(sim) || sim.ntimestep.is_multiple_of(100);
        if let Some(bad) = check.then(|| first_non_finite(sim)).flatten() {
            return Err(CmdError::new(format!(
                "the run blew up at step {}: atom {} has a non-finite position or velocity (outputs written so far are complete; try a smaller timestep)",
                sim.ntimestep, bad
            )));
        }
        crate::engine::output::thermo::step(sim)?;
        crate::engine::output::dump::step(sim)?;
        crate::engine::setup::restart::step(sim)?;
        sim.timer.stamp(Stage::Output);
        if !sim.pending_out.is_empty() {
            flush(sim, ctx);
        }
        let _ = done;
        crate::engine::system::interrupt::poll_interrupt()?;
        crate::engine::output::progress::step(sim);
        ctx.out.check().map_err(CmdError::new)?; // a log or screen that cannot be written
    }
    Ok(n)
}

/// end_of_step hooks of fixes whose nevery divides the step.
pub fn end_of_step(sim: &mut Sim) -> CmdResult {
    for k in 0..sim.fixes.len() {
        let due = sim.fixes[k].as_ref().is_some_and(|f| {
            f.hooks() & hook::END_OF_STEP != 0 && f.nevery() > 0 && sim.ntimestep % f.nevery() == 0
        });
        if due {
            if let Some(Err(e)) = sim.with_fix(k, |f, s| f.end_of_step(s)) {
                return Err(e);
            }
        }
    }
    Ok(())
}

/// Whether thermo or a dump writes at the current step (the rules of thermo::step, dump::step).
fn output_due(sim: &Sim) -> bool {
    let s = sim.ntimestep;
    let thermo = match sim.thermo.every_var {
        Some(_) => sim.thermo.next_var_step == Some(s),
        None => sim.thermo.every > 0 && s.is_multiple_of(sim.thermo.every),
    };
    thermo
        || s == sim.laststep
        || sim
            .dumps
            .iter()
            .any(|d| d.every > 0 && s.is_multiple_of(d.every))
}

fn first_non_finite(sim: &Sim) -> Option<i64> {
    let a = &sim.atoms;
    // one pass summing x and v: a NaN or infinity anywhere makes the sum non-finite
    let mut s = 0.0;
    for i in 0..a.nlocal {
        let (x, v) = (a.x[i], a.v[i]);
        s += x[0] + x[1] + x[2] + v[0] + v[1] + v[2];
    }
    if s.is_finite() {
        return None;
    }
    let bad = (0..a.nlocal).find(|&i| {
        !(a.x[i].iter().all(|v| v.is_finite()) && a.v[i].iter().all(|v| v.is_finite()))
    })?;
    Some(a.tag[bad])
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "run",
    run: cmd_run,
    doc: "run N [upto] [start S] [stop T] [pre yes|no] [post yes|no] [every M cmds]",
}];
