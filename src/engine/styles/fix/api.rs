//! The fix trait: one method per hook of the Verlet step (LAMMPS `Fix` masks). A fix says
//! which hooks it uses with `hooks()`, so the run loop calls only those.

use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

/// Hook bits (LAMMPS FixConst).
pub mod hook {
    pub const INITIAL_INTEGRATE: u32 = 1 << 0;
    pub const POST_INTEGRATE: u32 = 1 << 1;
    pub const PRE_EXCHANGE: u32 = 1 << 2;
    pub const PRE_NEIGHBOR: u32 = 1 << 3;
    pub const PRE_FORCE: u32 = 1 << 4;
    pub const POST_FORCE: u32 = 1 << 5;
    pub const FINAL_INTEGRATE: u32 = 1 << 6;
    pub const END_OF_STEP: u32 = 1 << 7;
    pub const SETUP_PRE_FORCE: u32 = 1 << 8;
    /// `setup()` is called at the end of run setup (force fixes apply post_force there).
    pub const SETUP: u32 = 1 << 9;
    pub const POST_NEIGHBOR: u32 = 1 << 10;
}

pub trait Fix: Send {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    /// Bitmask of the fix group.
    fn groupbit(&self) -> u32;
    /// Which hooks this fix uses (bits of `hook`).
    fn hooks(&self) -> u32;
    /// Period of `end_of_step` (LAMMPS nevery; 1 for most).
    fn nevery(&self) -> u64 {
        1
    }
    /// Whether the fix evaluates variables (which may read computes, the pressure among them)
    /// in a hook other than a due end_of_step; then the virial is tallied on every step.
    fn evaluates_variables(&self) -> bool {
        false
    }
    /// Whether the fix's end-of-step work may read the virial (a pressure, a stress, a
    /// variable or compute): false only where it provably reads neither (fix dt/reset reads
    /// v, f and masses), so that its steps need not tally one (`run::virial_due`).
    fn reads_virial(&self) -> bool {
        true
    }
    /// A time-integration fix (counts for "No fixes with time integration").
    fn time_integrate(&self) -> bool {
        false
    }
    fn init(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn setup_pre_force(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    /// End of run setup; force fixes call their post_force here.
    fn setup(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn initial_integrate(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn post_integrate(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn pre_exchange(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn pre_neighbor(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn post_neighbor(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn pre_force(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn post_force(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn final_integrate(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn end_of_step(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    /// `timestep` changed (fix sph, nve refresh dtv/dtf). Err to forbid (fix move).
    fn reset_dt(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    /// f_ID
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        None
    }
    /// f_ID[i] (1-based)
    fn vector(&mut self, _sim: &mut Sim, _i: usize) -> Option<f64> {
        None
    }
    /// f_ID[i][j] (1-based) of a global array; None if the fix has none or j is out of range
    /// (rows past the current count give 0, as LAMMPS's variable-row arrays).
    fn array(&mut self, _sim: &mut Sim, _i: usize, _j: usize) -> Option<f64> {
        None
    }
    /// Steps between the global values' updates (LAMMPS global_freq; thermo checks it).
    fn global_freq(&self) -> u64 {
        1
    }
    /// Columns of the global array (0 if none).
    fn array_cols(&self) -> usize {
        0
    }
    /// Rows of the global array (0 if none or variable).
    fn array_rows(&self) -> usize {
        0
    }
    /// The global array's row count changes (LAMMPS size_array_rows_variable: fix ave/chunk).
    fn array_rows_variable(&self) -> bool {
        false
    }
    /// Length of the global vector (0 if none).
    fn vector_len(&self) -> usize {
        0
    }
    /// Whether the global scalar/vector is extensive (normalised by N in lj thermo).
    fn extensive(&self) -> bool {
        false
    }
    /// Whether element i (1-based) of the global vector is extensive (LAMMPS extvector, or
    /// extlist[i-1]): by default as the scalar.
    fn vector_extensive(&self, _i: usize) -> bool {
        self.extensive()
    }
    /// LAMMPS extvector as one flag for the whole vector; None where it is -1 (a flag per
    /// element in extlist). fix ave/time's array mode needs one flag per column.
    fn vector_ext_uniform(&self) -> Option<bool> {
        Some(self.vector_extensive(1))
    }
    /// Whether the global array is extensive (LAMMPS extarray): thermo divides f_ID[i][j] by
    /// N with `thermo_modify norm yes`.
    fn array_extensive(&self) -> bool {
        false
    }
    /// Per-atom values (f_ID as per-atom vector, or column `col` 1-based); None if the fix has none.
    fn peratom(&mut self, _sim: &mut Sim, _col: Option<usize>) -> Option<Vec<f64>> {
        None
    }
    /// The fix's global virial (6 components, LAMMPS order xx yy zz xy xz yz) when it adds to
    /// the pressure: LAMMPS's `virial_global_flag && thermo_virial`, i.e. a fix that tallies a
    /// virial with `fix_modify virial` on (rigid: on by default; addforce, spring/self: off).
    /// compute pressure adds these after the pair and bond virial, in fix order.
    fn virial(&self) -> Option<[f64; 6]> {
        None
    }
    /// The per-atom virial of owned atoms (LAMMPS `Fix::vatom`, tallied by `v_tally` on the
    /// steps compute stress/atom tallies) of a fix whose `virial` is on; None: dmp does not
    /// tally this fix's per-atom virial (stress/atom's `fix` term then refuses the deck).
    fn virial_atom(&self) -> Option<&[[f64; 6]]> {
        None
    }
    /// Energy contributed to pe with `fix_modify energy yes`.
    fn energy(&mut self, _sim: &mut Sim) -> f64 {
        0.0
    }
    /// Degrees of freedom removed from temperature computes for atoms in `groupbit`.
    fn dof(&self, _sim: &Sim, _groupbit: u32) -> f64 {
        0.0
    }
    /// Extra `fix_modify` keywords; Ok(false) if the keyword is not known. The default knows
    /// `energy` and `virial` of a fix that contributes to neither: `no` is accepted, `yes` an
    /// error (LAMMPS `Fix::modify_params`).
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        Ok(energy_virial(args, self.id(), self.style(), false, false)?.is_some())
    }
    /// Atoms were deleted/reordered or types changed: drop cached per-atom state keyed by index.
    fn atoms_changed(&mut self, _sim: &Sim) {}
    /// Write final state when the run ends (fix ave/time flush, fix print files).
    fn post_run(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    /// Global state stored in restart files (LAMMPS restart_global, Fix::write_restart), as
    /// the doubles LAMMPS writes; None for fixes LAMMPS stores nothing of.
    fn restart_global(&self) -> Option<Vec<f64>> {
        None
    }
    /// Take back the global state of a restart file (Fix::restart).
    fn restore_global(&mut self, _state: &[f64]) {}
    /// Per-atom values stored with each atom (LAMMPS restart_peratom; maxsize_restart less
    /// the leading count); 0 for fixes that store none.
    fn restart_peratom_size(&self) -> usize {
        0
    }
    /// Atom `i`'s restart values (`restart_peratom_size` of them; Fix::pack_restart).
    fn restart_peratom(&self, _sim: &Sim, _i: usize) -> Vec<f64> {
        Vec::new()
    }
    /// Take back one atom's restart values (Fix::unpack_restart).
    fn restore_peratom(&mut self, _tag: i64, _vals: &[f64]) {}
    /// Atom IDs were renumbered (old → new; `styles::retag`): re-key state held by ID.
    fn retag(&mut self, _map: &std::collections::HashMap<i64, i64>) {}
}

/// Common fields every fix has, and `fix_modify energy` / `virial` flags.
#[derive(Debug, Clone)]
pub struct FixBase {
    pub id: String,
    pub style: String,
    pub group: String,
    pub groupbit: u32,
    pub energy_flag: bool,
    /// `fix_modify virial` (LAMMPS thermo_virial).
    pub virial_flag: bool,
}

/// `fix_modify ID energy|virial yes|no` for a fix that supports `energy` / `virial` as given:
/// Some((whether the keyword is energy, the value)), None for another keyword; `yes` where
/// unsupported is LAMMPS's "Fix ID style does not support fix_modify energy command".
pub fn energy_virial(
    args: &[String],
    id: &str,
    style: &str,
    energy: bool,
    virial: bool,
) -> CmdResult<Option<(bool, bool)>> {
    let kw = match args.first().map(String::as_str) {
        Some(k @ ("energy" | "virial")) => k,
        _ => return Ok(None),
    };
    let w = args.get(1).ok_or_else(|| {
        CmdError::new(format!(
            "Illegal fix_modify command: missing value for {kw}"
        ))
    })?;
    let v = crate::engine::parse_bool(w)?;
    let supported = if kw == "energy" { energy } else { virial };
    if v && !supported {
        return Err(CmdError::at(
            format!("Fix {id} {style} does not support fix_modify {kw} command"),
            &args[0],
        ));
    }
    Ok(Some((kw == "energy", v)))
}
