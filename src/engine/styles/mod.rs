//! The style families, each a trait (`api.rs`), a registry (`mod.rs`) and one file per LAMMPS
//! style named after it: `pair/`, `bond/`, `fix/`, `compute/`.

pub mod bond;
pub mod compute;
pub mod expand;
pub mod fix;
pub mod pair;

/// Re-keys per-atom state held by atom ID after `delete_atoms ... compress yes` renumbered
/// the atoms (LAMMPS keeps such state in per-atom arrays that move with the atoms): `map` is
/// old ID → new ID of every atom left; entries of deleted atoms go.
pub fn retag<V>(
    m: &mut std::collections::HashMap<i64, V>,
    map: &std::collections::HashMap<i64, i64>,
) {
    *m = std::mem::take(m)
        .into_iter()
        .filter_map(|(t, v)| map.get(&t).map(|&n| (n, v)))
        .collect();
}

/// The warning an old USER-SPH name gets (`what`: `fix meso`), naming the current one.
pub fn legacy_warning(what: &str, new: &str) -> String {
    format!("WARNING: '{what}' is the pre-2020 USER-SPH name of '{new}' (LAMMPS 22 Jul 2025 rejects it; dmp upgrade rewrites the deck)\n")
}

/// The checks of a formula's or thermo keyword's `c_ID[i][j]` / `f_ID[i][j]` (`kind`:
/// "compute" or "fix", `cols` its global array's columns, 0 for none), with LAMMPS's errors.
pub fn check_array_ref(
    kind: &str,
    id: &str,
    who: &str,
    cols: usize,
    (i, j): (usize, usize),
) -> crate::api::CmdResult {
    use crate::api::CmdError;
    if cols == 0 {
        return Err(CmdError::at(
            format!("Mismatched {kind} in {who}: {kind} {id} does not calculate a global array"),
            id,
        ));
    }
    if j == 0 || j > cols || i == 0 {
        return Err(CmdError::at(
            format!("{who} {kind} array is accessed out-of-range"),
            id,
        ));
    }
    Ok(())
}
