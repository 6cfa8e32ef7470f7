//! Fix state in restart files, as LAMMPS's Modify keeps it: the global state (id, style,
//! doubles) and the per-atom values (one set per fix, each led by its count) that
//! `read_restart` found, handed to a fix defined later with the same ID and style
//! (Modify::add_fix: "Resetting global/peratom fix info from restart file"), and reported
//! as unused at the first run's init, after which they are dropped (Modify::init,
//! restart_deallocate). Of dmp's fixes, LAMMPS 22 Jul 2025 stores: move (time origin;
//! original positions), spring/self (original positions), store/state (values),
//! temp/berendsen and temp/rescale (cumulative energy).

use super::api::Fix;
use crate::engine::Sim;
use std::collections::HashMap;

/// What a restart file held for fixes, until the first run.
#[derive(Debug, Clone, Default)]
pub struct Stored {
    /// (id, style, state, used)
    pub global: Vec<(String, String, Vec<f64>, bool)>,
    /// (id, style, used), in the order of each atom's value sets
    pub peratom: Vec<(String, String, bool)>,
    /// each atom's value sets by atom ID
    pub extra: HashMap<i64, Vec<f64>>,
}

/// The `nth` value set of one atom's extra values (without its count).
pub fn nth_set(extra: &[f64], nth: usize) -> Option<&[f64]> {
    let mut m = 0usize;
    for _ in 0..nth {
        let n = *extra.get(m)?;
        if !(n >= 1.0 && n.fract() == 0.0) {
            return None;
        }
        m += n as usize;
    }
    let n = *extra.get(m)?;
    if !(n >= 1.0 && n.fract() == 0.0) || m + n as usize > extra.len() {
        return None;
    }
    Some(&extra[m + 1..m + n as usize])
}

/// A fix was just created: give it what the restart file stored for its ID and style.
pub fn restore(sim: &mut Sim, fix: &mut dyn Fix) {
    let Some(st) = sim.fix_restart.as_mut() else {
        return;
    };
    let mut out = String::new();
    for (id, style, state, used) in st.global.iter_mut() {
        if id == fix.id() && style == fix.style() {
            fix.restore_global(state);
            *used = true;
            out += &format!(
                "Resetting global fix info from restart file:\n  fix style: {style}, fix ID: {id}\n"
            );
        }
    }
    for (nth, (id, style, used)) in st.peratom.iter_mut().enumerate() {
        if id == fix.id() && style == fix.style() {
            for (&tag, extra) in &st.extra {
                if let Some(v) = nth_set(extra, nth) {
                    fix.restore_peratom(tag, v);
                }
            }
            *used = true;
            out += &format!(
                "Resetting peratom fix info from restart file:\n  fix style: {style}, fix ID: {id}\n"
            );
        }
    }
    sim.print(&out);
}

/// The first run's init: say which stored fix state no fix took, then drop it all.
pub fn report_unused(sim: &mut Sim) {
    let Some(st) = sim.fix_restart.take() else {
        return;
    };
    let mut out = String::new();
    let mut list = |what: &str, items: Vec<(&String, &String, bool)>| {
        if items.is_empty() {
            return;
        }
        if items.iter().all(|i| i.2) {
            out += &format!("All restart file {what} fix info was re-assigned\n");
        } else {
            out += &format!("Unused restart file {what} fix info:\n");
            for (id, style, _) in items.iter().filter(|i| !i.2) {
                out += &format!("  fix style: {style}, fix ID: {id}\n");
            }
        }
    };
    list(
        "global",
        st.global.iter().map(|g| (&g.0, &g.1, g.3)).collect(),
    );
    list(
        "peratom",
        st.peratom.iter().map(|g| (&g.0, &g.1, g.2)).collect(),
    );
    sim.print(&out);
}
