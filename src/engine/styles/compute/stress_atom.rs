//! `compute ID group stress/atom temp-ID [ke] [pair] [bond] [angle] [dihedral] [improper]
//! [kspace] [fix] [virial]`: the per-atom stress tensor times volume, 6 columns xx yy zz xy xz
//! yz in pressure·volume units (LAMMPS ComputeStressAtom, 22 Jul 2025). No keyword means all;
//! `virial` means every virial term (pair … fix). temp-ID is NULL or a temperature compute.
//!
//! The per-atom virial is tallied in the force computation (`tally`, called by run.rs right
//! after the pair and bond forces on the steps that tally the virial: thermo, dump and due
//! end-of-step fix steps, and the run setup), only while a stress/atom compute exists:
//! the pair styles' `virial_atom` (½ d⊗d·fpair to each atom of a pair, LAMMPS's ev_tally;
//! see pair/virial_atom.rs for what each SPH style tallies) and the bonds' (½ d⊗d·fbond of
//! each bond to its two atoms, Bond::ev_tally, newton_bond on), ghosts included. Reading the
//! compute then does LAMMPS's compute_peratom: 0 + pair + bond per atom (ghosts too), the
//! ghost entries added into their owners (reverse communication, the order of the force's),
//! atoms outside the group set to 0, the kinetic term m·v_a·v_b (mvv2e) added for the group,
//! and everything times −nktv2p. Σ over atoms of (c_ID[1]+c_ID[2]+c_ID[3]) is −3·P·V for the
//! virial terms (ke included with `ke`) when every force is tallied (not the Morris viscosity).
//!
//! dmp has no angle, dihedral, improper or kspace styles (those keywords add nothing). Of
//! dmp's fixes, LAMMPS tallies a per-atom virial for addforce, the walls, wall/region and
//! rigid when their virial is on (`fix_modify virial yes`; rigid: by default). dmp tallies
//! addforce's (`Fix::virial_atom`, F_a·x_b unwrapped per atom, added for owned atoms before
//! the ghosts are folded in, as LAMMPS); for the others the `fix` term (also implied by no
//! keyword and by `virial`) is an error naming the fix, never a silent zero. Under `-sf opt` the pair styles run
//! their exact loops while a stress/atom compute exists (`init_run` switches them; the log
//! says so).
use super::api::Compute;
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::pair::virial_atom::{tally as tally_pair, V6};
use crate::engine::{Newton, Sim};

/// The per-atom virial of the last tally (kept in `Sim::vatom`).
#[derive(Default)]
pub struct VatomState {
    /// A stress/atom compute exists: tally on virial steps (set at each run's init).
    pub on: bool,
    /// The pair styles were switched from opt to exact loops for stress/atom.
    pub opt_held: bool,
    /// The step of the last tally, and a counter of tallies (a `run 0` tallies again).
    pub step: Option<u64>,
    pub count: u64,
    /// Owned atoms and the ghosts' owners at the tally (the reverse communication's map).
    pub nlocal: usize,
    pub ghost_parent: Vec<usize>,
    /// Pair and bond per-atom virial, owned + ghost atoms.
    pub pair: Vec<V6>,
    pub bond: Vec<V6>,
}

pub struct StressAtom {
    pub base: Base,
    pub temp_id: Option<String>,
    pub ke: bool,
    pub pair: bool,
    pub bond: bool,
    pub fix: bool,
    /// (tally count, step) of `values`, LAMMPS's invoked_peratom.
    cache: Option<(u64, u64)>,
    values: Vec<V6>,
}

fn illegal(word: Option<&String>) -> CmdError {
    let msg = "Illegal compute stress/atom command";
    CmdError::at_opt(msg, word).hint("compute ID group stress/atom temp-ID|NULL [ke] [pair] [bond] [angle] [dihedral] [improper] [kspace] [fix] [virial]")
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let base = Base::new(sim, id, "stress/atom", group)?;
    let Some(t) = args.first() else {
        return Err(illegal(None));
    };
    let temp_id = (t != "NULL").then(|| t.clone());
    if let Some(t) = &temp_id {
        check_temp(sim, t)?;
    }
    let all = args.len() == 1;
    let (mut ke, mut pair, mut bond, mut fix) = (all, all, all, all);
    for a in &args[1..] {
        match a.as_str() {
            "ke" => ke = true,
            "pair" => pair = true,
            "bond" => bond = true,
            "angle" | "dihedral" | "improper" | "kspace" => {}
            "fix" => fix = true,
            "virial" => (pair, bond, fix) = (true, true, true),
            _ => return Err(illegal(Some(a))),
        }
    }
    Ok(Box::new(StressAtom {
        base,
        temp_id,
        ke,
        pair,
        bond,
        fix,
        cache: None,
        values: Vec::new(),
    }))
}

fn check_temp(sim: &Sim, t: &str) -> CmdResult {
    let Some(k) = sim.find_compute(t) else {
        return Err(CmdError::at(
            format!("Could not find compute stress/atom temperature compute {t}"),
            t,
        ));
    };
    if sim.computes[k].as_ref().is_some_and(|c| c.dof().is_none()) {
        return Err(CmdError::at(
            format!("Compute stress/atom compute {t} does not compute temperature"),
            t,
        ));
    }
    Ok(())
}

/// Run init (run.rs, before the pair cutoffs and list requests): whether to tally the
/// per-atom virial, and the pair styles' loops: exact while a stress/atom compute exists
/// (the opt loops tally no per-atom virial), back to opt once none does.
pub fn init_run(sim: &mut Sim) -> CmdResult {
    let ids: Vec<String> = sim
        .computes
        .iter()
        .flatten()
        .filter(|c| c.style() == "stress/atom")
        .map(|c| c.id().to_string())
        .collect();
    sim.vatom.on = !ids.is_empty();
    if sim.vatom.on && sim.newton_pair == Newton::Off {
        return Err(CmdError::new(format!(
            "compute stress/atom {} with newton off is not supported by dmp",
            ids[0]
        )));
    }
    let Some(p) = sim.pair.as_mut() else {
        return Ok(());
    };
    if sim.vatom.on && p.runs_opt() {
        p.set_opt(false);
        sim.vatom.opt_held = true;
        sim.print(&format!(
            "dmp -sf opt: compute stress/atom {} needs the per-atom virial, which only the exact pair loops tally: the pair styles run exact\n",
            ids[0]
        ));
    } else if !sim.vatom.on && sim.vatom.opt_held {
        p.set_opt(true);
        sim.vatom.opt_held = false;
    }
    Ok(())
}

/// Tally the per-atom pair and bond virial of the forces just computed (run.rs, on virial
/// steps while `Sim::vatom.on`).
pub fn tally(sim: &mut Sim) -> CmdResult {
    let mut st = std::mem::take(&mut sim.vatom);
    let r = tally_into(sim, &mut st);
    sim.vatom = st;
    r
}

fn tally_into(sim: &mut Sim, st: &mut VatomState) -> CmdResult {
    let nall = sim.atoms.nall();
    st.step = None;
    st.pair.clear();
    st.pair.resize(nall, [0.0; 6]);
    if let Some(mut p) = sim.pair.take() {
        let env = sim.pair_env(true, (None, None), false);
        let r = if p.runs_opt() {
            Err("compute stress/atom: the pair styles run opt loops (internal)".to_string())
        } else {
            p.virial_atom(&sim.atoms, &sim.neighbor.lists, &env, &mut st.pair)
        };
        sim.pair = Some(p);
        r.map_err(CmdError::new)?;
    }
    st.bond.clear();
    if let Some(mut b) = sim.bond.take() {
        st.bond.resize(nall, [0.0; 6]);
        let names: Option<Vec<String>> = b
            .sub_styles()
            .map(|s| s.iter().map(|s| s.name().to_string()).collect());
        let list = &sim.neighbor.bondlist;
        let x = &sim.atoms.x;
        let one = |vatom: &mut [V6], only: Option<&str>| {
            for &(i, j, t) in list {
                if only.is_some_and(|n| !b.check_itype(t as usize, n)) {
                    continue;
                }
                let (xi, xj) = (x[i], x[j]);
                let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                let (fbond, _) = b.single(t as usize, rsq);
                tally_pair(vatom, i, j, &del, fbond);
            }
        };
        match names {
            // BondHybrid::compute: each sub-style its own bonds and vatom, summed in order
            Some(names) => {
                let mut sub = vec![[0.0; 6]; nall];
                for n in &names {
                    sub.fill([0.0; 6]);
                    one(&mut sub, Some(n));
                    for (v, s) in st.bond.iter_mut().zip(&sub) {
                        for c in 0..6 {
                            v[c] += s[c];
                        }
                    }
                }
            }
            None => one(&mut st.bond, None),
        }
        sim.bond = Some(b);
    }
    st.nlocal = sim.atoms.nlocal;
    st.ghost_parent.clone_from(&sim.atoms.ghost_parent);
    st.step = Some(sim.ntimestep);
    st.count += 1;
    Ok(())
}

impl StressAtom {
    fn evaluate(&mut self, sim: &mut Sim) -> CmdResult {
        let st = &sim.vatom;
        let a = &sim.atoms;
        let current = st.step == Some(sim.ntimestep)
            && st.nlocal == a.nlocal
            && st.pair.len() == a.nall()
            && st.ghost_parent == a.ghost_parent;
        if !current {
            return Err(CmdError::new(format!(
                "Per-atom virial was not tallied on needed timestep (compute {} at step {})",
                self.base.id, sim.ntimestep
            ))
            .hint("the per-atom virial is tallied at a run's setup and on thermo, dump and due end-of-step fix steps"));
        }
        if self.cache == Some((st.count, sim.ntimestep)) {
            return Ok(());
        }
        let nlocal = st.nlocal;
        let mut s = vec![[0.0f64; 6]; st.pair.len()];
        if self.pair && sim.pair.is_some() {
            add(&mut s, &st.pair);
        }
        if self.bond && sim.bond.is_some() {
            add(&mut s, &st.bond);
        }
        // the fixes whose virial is on, in fix order, owned atoms only (an empty vatom: not
        // tallied yet, LAMMPS's `vatom == nullptr`)
        for f in sim
            .fixes
            .iter()
            .flatten()
            .filter(|f| self.fix && f.virial().is_some())
        {
            match f.virial_atom() {
                Some([]) => {}
                Some(va) if va.len() == nlocal => add(&mut s[..nlocal], va),
                Some(_) => {
                    return Err(CmdError::new(format!(
                        "Per-atom virial was not tallied on needed timestep (compute {}: fix {} at step {})",
                        self.base.id,
                        f.id(),
                        sim.ntimestep
                    )))
                }
                None => return Err(CmdError::new(format!(
                    "compute stress/atom {}: fix {} ({}) adds a per-atom virial in LAMMPS, which dmp does not compute",
                    self.base.id,
                    f.id(),
                    f.style()
                ))
                .hint(format!(
                    "name the terms without fix (ke pair bond), or fix_modify {} virial no",
                    f.id()
                ))),
            }
        }
        // reverse communication: ghosts into their owners, last ghost first (comm::reverse)
        for (g, &p) in st.ghost_parent.iter().enumerate().rev() {
            let v = s[nlocal + g];
            for c in 0..6 {
                s[p][c] += v[c];
            }
        }
        s.truncate(nlocal);
        let bit = self.base.groupbit;
        for (i, v) in s.iter_mut().enumerate() {
            if a.mask[i] & bit == 0 {
                *v = [0.0; 6];
            }
        }
        if self.ke {
            let mvv2e = sim.units.mvv2e;
            for (i, st) in s.iter_mut().enumerate() {
                if a.mask[i] & bit == 0 {
                    continue;
                }
                let m = mvv2e * a.mass[a.typ[i]];
                let v = a.v[i];
                st[0] += m * v[0] * v[0];
                st[1] += m * v[1] * v[1];
                st[2] += m * v[2] * v[2];
                st[3] += m * v[0] * v[1];
                st[4] += m * v[0] * v[2];
                st[5] += m * v[1] * v[2];
            }
        }
        let nktv2p = -sim.units.nktv2p;
        for (i, v) in s.iter_mut().enumerate() {
            if a.mask[i] & bit != 0 {
                for c in v.iter_mut() {
                    *c *= nktv2p;
                }
            }
        }
        self.values = s;
        self.cache = Some((st.count, sim.ntimestep));
        Ok(())
    }
}

fn add(s: &mut [V6], v: &[V6]) {
    for (a, b) in s.iter_mut().zip(v) {
        for c in 0..6 {
            a[c] += b[c];
        }
    }
}

impl Compute for StressAtom {
    super::base_methods!(base);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        // ComputeStressAtom::init: the temperature compute must still exist
        match &self.temp_id {
            Some(t) => check_temp(sim, t),
            None => Ok(()),
        }
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(6)
    }
    fn peratom(&mut self, sim: &mut Sim, col: Option<usize>) -> CmdResult<Vec<f64>> {
        let c = match col {
            Some(c @ 1..=6) => c - 1,
            _ => {
                return Err(CmdError::new(format!(
                "Compute stress/atom {} is a per-atom array of 6 columns: use c_{}[1] to c_{}[6]",
                self.base.id, self.base.id, self.base.id
            )))
            }
        };
        self.evaluate(sim)?;
        Ok(self.values.iter().map(|v| v[c]).collect())
    }
}
