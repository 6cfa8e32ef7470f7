//! The native particle engine: one `Sim` holding atoms, box, styles, fixes, computes and
//! outputs, and a registry of the commands it executes. Modules are named after the physics
//! (pair/, bond/, fix/, compute/) and each style's file reads like its LAMMPS doc page.

mod comm_cutoff;
mod neigh_settings;
pub mod output;
pub mod parse;
mod regions;
pub mod run;
mod run_lists;
pub mod setup;
pub mod styles;
pub mod system;
pub use neigh_settings::NeighSettings;
#[cfg(test)]
mod test_support;
#[cfg(test)]
pub use test_support::run_captured;

use crate::api::{CmdError, CmdResult, EvalEnv, StyleDoc};
use crate::input::boundary::{CommandCtx, Engine};
use crate::input::variables::Variables;
use crate::output::Output;
use styles::bond::api::BondStyle;
use styles::compute::api::Compute;
use styles::fix::api::Fix;
use styles::pair::api::PairStyle;
use system::atoms::Atoms;
use system::domain::Domain;
use system::group::Groups;
use system::units::Units;

/// One engine command: name, handler, one-line doc.
pub struct CmdEntry {
    pub name: &'static str,
    pub run: fn(&mut Sim, &[String], &mut CommandCtx) -> CmdResult,
    pub doc: &'static str,
}

/// Commands LAMMPS has that dmp does not (yet): named so the error can say exactly that.
pub const KNOWN_UNSUPPORTED: &[&str] = &[
    "minimize",
    "min_style",
    "min_modify",
    "kspace_style",
    "kspace_modify",
    "angle_style",
    "angle_coeff",
    "dihedral_style",
    "dihedral_coeff",
    "improper_style",
    "improper_coeff",
    "molecule",
    "fix_modify_rigid",
    "rerun",
    "replicate",
    "change_box",
    "velocity_rigid",
    "create_bonds_template",
    "read_dump",
    "write_coeff",
    "pair_write",
    "bond_write",
    "dielectric",
    "region_modify",
    "mdi",
    "plugin",
    "python",
    "thermo_modify_yaml",
    "labelmap",
    "kim",
    "fitpod",
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Newton {
    On,
    Off,
}

pub struct Sim {
    pub units: Units,
    pub units_set: bool,
    pub atoms: Atoms,
    pub domain: Domain,
    pub groups: Groups,
    pub atom_style_set: bool,
    pub dt: f64,
    pub dt_set: bool,
    pub ntimestep: u64,
    /// Time accumulated up to `atimestep` (LAMMPS update->atime/atimestep).
    pub atime: f64,
    pub atimestep: u64,
    pub beginstep: u64,
    pub endstep: u64,
    pub firststep: u64,
    pub laststep: u64,
    pub first_run: bool,
    pub pair: Option<Box<dyn PairStyle>>,
    /// `pair_style` words given before the box existed: the style is made again with the
    /// box's type count when the box is created (LAMMPS allocates a style's per-type tables
    /// at its first pair_coeff).
    pub pair_before_box: Option<Vec<String>>,
    pub bond: Option<Box<dyn BondStyle>>,
    pub special_lj: [f64; 4],
    pub special_coul: [f64; 4],
    pub special_angle: bool,
    pub special_dihedral: bool,
    pub newton_pair: Newton,
    pub newton_bond: Newton,
    pub neigh: NeighSettings,
    pub neighbor: system::neighbor::Neighbor,
    pub sort_every: u64,
    pub sort_binsize: f64,
    pub fixes: Vec<Option<Box<dyn Fix>>>,
    pub computes: Vec<Option<Box<dyn Compute>>>,
    /// IDs of the computes an init (run, write_data, …) has initialized: formulas read no other.
    pub computes_init: std::collections::HashSet<String>,
    pub regions: Vec<system::region::Region>,
    pub lattice: Option<setup::lattice::Lattice>,
    pub thermo: output::thermo::Thermo,
    pub dumps: Vec<output::dump::Dump>,
    /// A snapshot of the interpreter's variables, taken at each engine command, for formulas
    /// evaluated by fixes, computes, thermo and dumps.
    pub vars: Variables,
    pub timer: system::timer::Timer,
    pub nthreads: usize,
    /// Energies and virial of the last force evaluation.
    pub eng_vdwl: f64,
    pub eng_bond: f64,
    pub virial: [f64; 6],
    /// The step whose forces `virial` belongs to (None: never tallied). As LAMMPS, the
    /// virial is tallied only on steps where something may read it (see run::virial_due).
    pub virial_step: Option<u64>,
    /// A fix evaluates variables outside end_of_step, so any step may read the virial.
    pub virial_every_step: bool,
    /// compute stress/atom: the per-atom virial of the last tally (`stress_atom::tally`).
    pub vatom: styles::compute::stress_atom::VatomState,
    /// Counters for the log summary.
    pub ndanger: u64,
    pub nbuilds_total: u64,
    /// Notes already printed once (accepted-but-ignored parallel commands).
    pub noted: std::collections::HashSet<String>,
    /// Text to print to screen+log (collected while `out` is not reachable).
    pub pending_out: String,
    /// Where the current command comes from (for messages).
    pub cur_file: String,
    pub cur_line: usize,
    pub comm_vel: bool,
    pub comm_cutoff: f64,
    pub lost_check: output::thermo::LostPolicy,
    /// Per-type-pair force cutoff (index [i][j], 1-based), set at run init.
    pub cutforce: Vec<Vec<f64>>,
    pub cutforce_max: f64,
    /// `sph/idealgas` option: symmetric viscosity for all type pairs (not LAMMPS 22Jul2025).
    pub idealgas_symmetric: bool,
    /// Atom count LAMMPS keeps globally (lost-atom check).
    pub natoms: usize,
    pub next_sort: u64,
    /// A fix asked for a neighbor rebuild on this step (bond/break).
    pub force_reneighbor: bool,
    /// Inside `run` (between setup and the end of the last step).
    pub in_run: bool,
    /// `suffix`/`-sf`: the accelerator suffix ("opt") and whether it is on (`suffix off`).
    pub suffix: Option<String>,
    pub suffix_on: bool,
    /// The loop report already printed for this pair style (printed once per style).
    pub loops_reported: Vec<String>,
    /// The `restart N file` schedule.
    pub restart: setup::restart::Schedule,
    /// Fix state read by `read_restart`, kept for fixes defined before the first run.
    pub fix_restart: Option<styles::fix::restart_state::Stored>,
}

impl Default for Sim {
    fn default() -> Self {
        Self::new()
    }
}

impl Sim {
    pub fn new() -> Self {
        let units = Units::default();
        Sim {
            units,
            units_set: false,
            atoms: Atoms::default(),
            domain: Domain::default(),
            groups: Groups::default(),
            atom_style_set: false,
            dt: units.dt,
            dt_set: false,
            ntimestep: 0,
            atime: 0.0,
            atimestep: 0,
            beginstep: 0,
            endstep: 0,
            firststep: 0,
            laststep: 0,
            first_run: true,
            pair: None,
            pair_before_box: None,
            bond: None,
            special_lj: [1.0, 0.0, 0.0, 0.0],
            special_coul: [1.0, 0.0, 0.0, 0.0],
            special_angle: false,
            special_dihedral: false,
            newton_pair: Newton::On,
            newton_bond: Newton::On,
            neigh: NeighSettings {
                skin: units.skin,
                ..NeighSettings::default()
            },
            neighbor: system::neighbor::Neighbor::default(),
            sort_every: 1000,
            sort_binsize: 0.0,
            fixes: Vec::new(),
            computes: Vec::new(),
            computes_init: Default::default(),
            regions: Vec::new(),
            lattice: None,
            thermo: output::thermo::Thermo::default(),
            dumps: Vec::new(),
            vars: Variables::new(),
            timer: system::timer::Timer::default(),
            nthreads: rayon::current_num_threads().max(1),
            eng_vdwl: 0.0,
            eng_bond: 0.0,
            virial: [0.0; 6],
            virial_step: None,
            virial_every_step: true,
            ndanger: 0,
            nbuilds_total: 0,
            noted: Default::default(),
            pending_out: String::new(),
            cur_file: String::new(),
            cur_line: 0,
            comm_vel: false,
            comm_cutoff: 0.0,
            lost_check: output::thermo::LostPolicy::Error,
            cutforce: Vec::new(),
            cutforce_max: 0.0,
            idealgas_symmetric: false,
            natoms: 0,
            next_sort: 0,
            force_reneighbor: false,
            in_run: false,
            suffix: None,
            suffix_on: false,
            loops_reported: Vec::new(),
            restart: Default::default(),
            fix_restart: None,
            vatom: Default::default(),
        }
    }

    /// Every command the engine executes, from each module's table.
    pub fn command_table() -> impl Iterator<Item = &'static CmdEntry> {
        setup::settings::COMMANDS
            .iter()
            .chain(setup::create_box::COMMANDS)
            .chain(setup::create_atoms::COMMANDS)
            .chain(setup::delete_atoms::COMMANDS)
            .chain(setup::displace_atoms::COMMANDS)
            .chain(setup::read_data::COMMANDS)
            .chain(setup::write_data::COMMANDS)
            .chain(setup::set::COMMANDS)
            .chain(setup::group_cmd::COMMANDS)
            .chain(setup::velocity::COMMANDS)
            .chain(setup::region::COMMANDS)
            .chain(setup::lattice::COMMANDS)
            .chain(setup::restart::COMMANDS)
            .chain(styles::fix::COMMANDS)
            .chain(styles::compute::COMMANDS)
            .chain(output::thermo::COMMANDS)
            .chain(output::dump::COMMANDS)
            .chain(styles::bond::COMMANDS)
            .chain(run::COMMANDS)
    }

    /// Text for screen and log, flushed after the command.
    pub fn print(&mut self, s: &str) {
        self.pending_out.push_str(s);
    }

    /// Print a note once per session (accepted commands whose meaning is one process).
    pub fn note_once(&mut self, key: &str, text: &str) {
        if self.noted.insert(key.to_string()) {
            self.print(&format!("dmp: {text}\n"));
        }
    }

    pub fn require_box(&self, cmd: &str) -> CmdResult {
        if !self.domain.box_exist {
            return Err(CmdError::new(format!(
                "{cmd} command before simulation box is defined"
            )));
        }
        Ok(())
    }

    pub fn find_group(&self, name: &str) -> CmdResult<u32> {
        self.groups.bit(name).ok_or_else(|| {
            let hint = crate::api::suggest(name, self.groups.list())
                .map(|s| format!("did you mean '{s}'?"));
            let e = CmdError::at(format!("Could not find group ID {name}"), name);
            match hint {
                Some(h) => e.hint(h),
                None => e,
            }
        })
    }

    pub fn find_fix(&self, id: &str) -> Option<usize> {
        self.fixes
            .iter()
            .position(|f| f.as_ref().is_some_and(|f| f.id() == id))
    }
    pub fn find_compute(&self, id: &str) -> Option<usize> {
        self.computes
            .iter()
            .position(|c| c.as_ref().is_some_and(|c| c.id() == id))
    }
    pub fn find_region(&self, id: &str) -> Option<usize> {
        self.regions.iter().position(|r| r.id == id)
    }
    /// Run `f` with fix `k` taken out of the list (so it can borrow the Sim mutably).
    pub fn with_fix<R>(
        &mut self,
        k: usize,
        f: impl FnOnce(&mut dyn Fix, &mut Sim) -> R,
    ) -> Option<R> {
        self.with_taken(k, |s| &mut s.fixes, |x, s| f(x, s))
    }
    /// Run `f` with compute `k` taken out of the list, as `with_fix`.
    pub fn with_compute<R>(
        &mut self,
        k: usize,
        f: impl FnOnce(&mut dyn Compute, &mut Sim) -> R,
    ) -> Option<R> {
        self.with_taken(k, |s| &mut s.computes, |x, s| f(x, s))
    }
    fn with_taken<T: ?Sized, R>(
        &mut self,
        k: usize,
        list: fn(&mut Sim) -> &mut Vec<Option<Box<T>>>,
        f: impl FnOnce(&mut T, &mut Sim) -> R,
    ) -> Option<R> {
        let mut x = list(self).get_mut(k)?.take()?;
        let r = f(x.as_mut(), self);
        list(self)[k] = Some(x);
        Some(r)
    }
    /// A formula's `c_ID` reference: `f` on the compute, with LAMMPS's errors when there is
    /// none, when no run has initialised it, or when it refers to itself.
    fn formula_compute<T>(
        &mut self,
        id: &str,
        f: impl FnOnce(&mut dyn Compute, &mut Sim) -> CmdResult<T>,
    ) -> CmdResult<T> {
        let k = self.find_compute(id).ok_or_else(|| {
            CmdError::at(
                format!("Variable formula compute ID {id} does not exist"),
                id,
            )
        })?;
        styles::compute::require_initialized(self, id)?;
        self.with_compute(k, f)
            .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} refers to itself"))))
    }
    /// What a pair style's compute is told of this step: `virial`, the step tallies it;
    /// `still`, `PairEnv::still`.
    pub fn pair_env(
        &self,
        virial: bool,
        (still, moving): (Option<u32>, Option<u32>),
        cleared: bool,
    ) -> styles::pair::api::PairEnv {
        styles::pair::api::PairEnv {
            dimension: self.domain.dimension,
            special_lj: self.special_lj,
            ntimestep: self.ntimestep,
            nthreads: self.nthreads,
            virial,
            still,
            moving,
            cleared,
        }
    }
    /// The parameters of a run's neighbor builds: its cutoffs and list kinds with the deck's
    /// special weights, exclusions and bin size (create_bonds many overrides the first ones).
    pub fn neighbor_params(&self) -> system::neighbor::BuildParams<'_> {
        let n = &self.neighbor;
        system::neighbor::BuildParams {
            cutneighsq: &n.cutneighsq,
            cutneighmax: n.cutneighmax,
            want_full: n.want_full,
            halffull: n.halffull,
            full_pairs: &n.full_pairs,
            special_lj: self.special_lj,
            special_coul: self.special_coul,
            exclude_types: &self.neigh.exclude_types,
            exclude_groups: &self.neigh.exclude_groups,
            exclude_mol_intra: &self.neigh.exclude_mol_intra,
            exclude_mol_inter: &self.neigh.exclude_mol_inter,
            binsize_user: self.neigh.binsize_user,
        }
    }

    /// Evaluate an equal-style variable by name with the current state.
    pub fn eval_equal(&mut self, name: &str) -> CmdResult<f64> {
        let mut vars = self.vars.clone();
        vars.compute_equal(name, self)
    }
    /// Evaluate an atom-style variable by name (one value per owned atom), for group all.
    pub fn eval_atom(&mut self, name: &str) -> CmdResult<Vec<f64>> {
        let mut vars = self.vars.clone();
        vars.compute_atom(name, self)
    }
    /// Evaluate an atom-style variable for the atoms of a group, as LAMMPS's
    /// `compute_atom(ivar, igroup, ...)`: random()/normal() draw only for the group's atoms,
    /// which get the values (others 0 when the formula draws). The copy of the variables
    /// shares the random generators, so draws carry on from one evaluation to the next.
    pub fn eval_atom_group(&mut self, name: &str, groupbit: u32) -> CmdResult<Vec<f64>> {
        let sel: Vec<bool> = self.atoms.mask[..self.atoms.nlocal]
            .iter()
            .map(|&m| m & groupbit != 0)
            .collect();
        let mut vars = self.vars.clone();
        vars.compute_atom_in(name, self, Some(&sel))
    }
    pub fn var_style(&self, name: &str) -> Option<crate::input::variables::VarStyle> {
        self.vars.style(name)
    }

    /// Elapsed simulation time at the current step.
    pub fn time(&self) -> f64 {
        self.atime + (self.ntimestep - self.atimestep) as f64 * self.dt
    }

    /// The atom mask bit test.
    #[inline]
    pub fn in_group(&self, i: usize, bit: u32) -> bool {
        self.atoms.mask[i] & bit != 0
    }

    /// Invalidate cached per-atom state in fixes after atoms were deleted, added or sorted.
    pub fn atoms_changed(&mut self) {
        for k in 0..self.fixes.len() {
            if let Some(f) = self.fixes[k].take() {
                let mut f = f;
                f.atoms_changed(self);
                self.fixes[k] = Some(f);
            }
        }
    }
}

pub use parse::{parse_bool, parse_f64, parse_i64, parse_int, parse_usize};

/// Error for a wrong argument count.
pub fn illegal(cmd: &str, why: &str) -> CmdError {
    CmdError::new(format!("Illegal {cmd} command: {why}"))
}

/// A numeric argument or `v_name` (equal-style variable evaluated when used).
#[derive(Debug, Clone, PartialEq)]
pub enum NumOrVar {
    Num(f64),
    Var(String),
}

impl NumOrVar {
    pub fn parse(word: &str) -> CmdResult<NumOrVar> {
        if let Some(v) = word.strip_prefix("v_") {
            Ok(NumOrVar::Var(v.to_string()))
        } else {
            Ok(NumOrVar::Num(parse_f64(word)?))
        }
    }
}

/// The engine behind `dmp`.
pub struct NativeEngine {
    pub sim: Sim,
}

impl Engine for NativeEngine {
    fn command(&mut self, name: &str, args: &[String], ctx: &mut CommandCtx) -> CmdResult<bool> {
        let Some(entry) = Sim::command_table().find(|c| c.name == name) else {
            if let Some(w) = args.iter().find(|w| *w == "triclinic") {
                return Err(CmdError::at(format!("{name} {w}: triclinic (tilted) boxes are not supported by dmp; it runs orthogonal boxes only"), w));
            }
            if KNOWN_UNSUPPORTED.contains(&name) {
                return Err(CmdError::at(
                    format!("command '{name}' exists in LAMMPS but is not supported by dmp yet"),
                    name,
                ));
            }
            return Ok(false);
        };
        self.sim.vars = ctx.vars.clone();
        self.sim.cur_file = ctx.file.to_string();
        self.sim.cur_line = ctx.line;
        let r = (entry.run)(&mut self.sim, args, ctx);
        let pending = std::mem::take(&mut self.sim.pending_out);
        if !pending.is_empty() {
            ctx.out.both(&pending);
        }
        r.map(|_| true)
    }
    fn clear(&mut self) {
        // as in LAMMPS, the command-line suffix survives `clear`
        let (suffix, on) = (self.sim.suffix.take(), self.sim.suffix_on);
        self.sim = Sim::new();
        self.sim.suffix = suffix;
        self.sim.suffix_on = on;
    }
    fn command_line_switch(&mut self, name: &str, args: &[String]) -> CmdResult {
        match name {
            "suffix" => setup::settings::set_suffix(&mut self.sim, args),
            _ => Err(CmdError::new(format!("unknown command-line switch {name}"))),
        }
    }
    fn env(&mut self) -> &mut dyn EvalEnv {
        &mut self.sim
    }
    fn describe(&self) -> String {
        let engine = match (&self.sim.suffix, self.sim.suffix_on) {
            (Some(s), true) => format!("-sf {s} engine (opt loops where a style has one)"),
            _ => "exact engine".to_string(),
        };
        let n = self.sim.nthreads;
        format!("{engine}, {n} thread{}", if n == 1 { "" } else { "s" })
    }
    fn command_names(&self) -> Vec<&'static str> {
        Sim::command_table().map(|c| c.name).collect()
    }
    fn styles(&self) -> Vec<StyleDoc> {
        // (name, doc) of each entry of a style registry
        macro_rules! entries {
            ($registry:expr) => {
                $registry.iter().map(|p| (p.name, p.doc)).collect()
            };
        }
        let kinds: [(&'static str, Vec<(&'static str, &'static str)>); 9] = [
            (
                "command",
                Sim::command_table().map(|c| (c.name, c.doc)).collect(),
            ),
            ("atom_style", setup::settings::ATOM_STYLES.to_vec()),
            ("pair_style", entries!(styles::pair::registry())),
            ("bond_style", entries!(styles::bond::registry())),
            ("fix", entries!(styles::fix::registry())),
            ("fix", styles::fix::ALIASES.to_vec()),
            ("compute", entries!(styles::compute::registry())),
            ("region", setup::region::STYLES.to_vec()),
            ("dump", output::dump::STYLES.to_vec()),
        ];
        kinds
            .into_iter()
            .flat_map(|(kind, v)| {
                v.into_iter()
                    .map(move |(name, doc)| StyleDoc { kind, name, doc })
            })
            .collect()
    }
    fn finish(&mut self, out: &mut Output) {
        for d in &mut self.sim.dumps {
            d.flush();
        }
        let pending = std::mem::take(&mut self.sim.pending_out);
        if !pending.is_empty() {
            out.both(&pending);
        }
    }
}

/// The engine `dmp` runs decks on.
pub fn new_engine() -> Box<dyn Engine> {
    Box::new(NativeEngine { sim: Sim::new() })
}

/// Formula access to the engine state.
impl EvalEnv for Sim {
    fn ntimestep(&self) -> u64 {
        self.ntimestep
    }
    fn global_vector(
        &mut self,
        k: char,
        id: &str,
        i: Option<usize>,
    ) -> Option<CmdResult<Vec<f64>>> {
        styles::compute::global_vec::global_vector(self, k, id, i)
    }
    fn thermo_keyword(&mut self, name: &str) -> Option<CmdResult<f64>> {
        output::thermo::keyword_value(self, name)
    }
    fn group_function(&mut self, func: &str, args: &[String]) -> Option<CmdResult<f64>> {
        styles::compute::group_fn::group_function(self, func, args)
    }
    fn compute_global(&mut self, id: &str, index: Option<usize>) -> CmdResult<f64> {
        self.formula_compute(id, |c, sim| match index {
            None => c.scalar(sim),
            Some(i) => c.vector(sim, i),
        })
    }
    fn fix_global(&mut self, id: &str, index: Option<usize>) -> CmdResult<f64> {
        let k = self.find_fix(id).ok_or_else(|| {
            CmdError::at(format!("Variable formula fix ID {id} does not exist"), id)
        })?;
        let r = self.with_fix(k, |f, sim| match index {
            None => f.scalar(sim),
            Some(i) => f.vector(sim, i),
        });
        match r.flatten() {
            Some(v) => Ok(v),
            None => Err(CmdError::at(
                format!("Variable formula fix {id} does not calculate that value"),
                id,
            )),
        }
    }
    fn compute_array(&mut self, id: &str, i: usize, j: usize) -> CmdResult<f64> {
        styles::compute::require_initialized(self, id)?;
        styles::compute::compute_array(self, id, i, j, "Variable formula")
    }
    fn fix_array(&mut self, id: &str, i: usize, j: usize) -> CmdResult<f64> {
        styles::fix::fix_array(self, id, i, j, "Variable formula")
    }
    fn atom_by_id(&mut self, name: &str, id: i64) -> Option<CmdResult<f64>> {
        if !system::atoms::is_atom_keyword(name) {
            return None;
        }
        if !self.atoms.has_map() {
            return Some(Err(CmdError::new(
                "Variable uses atom property that isn't allocated or atom map that doesn't exist: use 'atom_modify map array' before the box is created",
            )));
        }
        let Some(i) = self.atoms.local_of(id) else {
            return Some(Err(CmdError::new(format!(
                "Variable atom ID {id} is too large or does not exist"
            ))));
        };
        Some(Ok(system::atoms::atom_value(&self.atoms, name, i)))
    }
    fn nlocal(&self) -> usize {
        self.atoms.nlocal
    }
    fn atom_vector(&mut self, name: &str) -> Option<CmdResult<Vec<f64>>> {
        if !system::atoms::is_atom_keyword(name) {
            return None;
        }
        Some(Ok((0..self.atoms.nlocal)
            .map(|i| system::atoms::atom_value(&self.atoms, name, i))
            .collect()))
    }
    fn compute_peratom(&mut self, id: &str, index: Option<usize>) -> CmdResult<Vec<f64>> {
        self.formula_compute(id, |c, sim| c.peratom(sim, index))
    }
    fn compute_is_peratom(&mut self, id: &str) -> Option<bool> {
        let k = self.find_compute(id)?;
        self.computes[k]
            .as_ref()
            .map(|c| c.peratom_cols().is_some() && !c.has_scalar() && c.vector_len() == 0)
    }
    fn fix_peratom(&mut self, id: &str, index: Option<usize>) -> CmdResult<Vec<f64>> {
        let k = self.find_fix(id).ok_or_else(|| {
            CmdError::at(format!("Variable formula fix ID {id} does not exist"), id)
        })?;
        self.with_fix(k, |f, sim| f.peratom(sim, index))
            .flatten()
            .ok_or_else(|| CmdError::at(format!("Fix {id} does not calculate per-atom values"), id))
    }
    fn fix_is_peratom(&mut self, id: &str) -> Option<bool> {
        let k = self.find_fix(id)?;
        let mut fx = self.fixes[k].take()?;
        let has_global = fx.scalar(self).is_some() || fx.vector_len() > 0 || fx.array_cols() > 0;
        self.fixes[k] = Some(fx);
        Some(!has_global)
    }
    fn group_mask(&mut self, group: &str) -> CmdResult<Vec<f64>> {
        let bit = self.find_group(group)?;
        Ok((0..self.atoms.nlocal)
            .map(|i| {
                if self.atoms.mask[i] & bit != 0 {
                    1.0
                } else {
                    0.0
                }
            })
            .collect())
    }
    fn region_mask(&mut self, region: &str) -> CmdResult<Vec<f64>> {
        let k = self.find_region(region).ok_or_else(|| {
            CmdError::at(
                format!("Region ID {region} in variable formula does not exist"),
                region,
            )
        })?;
        self.region_prematch(k)?;
        let reg = &self.regions[k];
        Ok((0..self.atoms.nlocal)
            .map(|i| {
                if system::region::inside(&self.regions, reg, self.atoms.x[i]) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect())
    }
    fn feature(&mut self, func: &str, category: &str, name: &str) -> Option<CmdResult<f64>> {
        let b = |x: bool| Some(Ok(if x { 1.0 } else { 0.0 }));
        match (func, category) {
            ("is_defined", "compute") => b(self.find_compute(name).is_some()),
            ("is_defined", "fix") => b(self.find_fix(name).is_some()),
            ("is_defined", "group") => b(self.groups.find(name).is_some()),
            ("is_defined", "region") => b(self.find_region(name).is_some()),
            ("is_defined", "dump") => b(self.dumps.iter().any(|d| d.id == name)),
            ("is_defined", "variable") => b(self.vars.style(name).is_some()),
            ("is_active", "pair") => b(self.pair.as_ref().is_some_and(|p| p.name() == name)),
            ("is_active", "atom_style") => b(self.atoms.style.name == name),
            ("is_available", "command") => b(Sim::command_table().any(|c| c.name == name)),
            ("is_available", "pair_style") => {
                b(styles::pair::registry().iter().any(|p| p.name == name))
            }
            ("is_available", "fix") => b(styles::fix::registry().iter().any(|p| p.name == name)),
            ("is_available", "compute") => {
                b(styles::compute::registry().iter().any(|p| p.name == name))
            }
            ("is_available", "bond_style") => {
                b(styles::bond::registry().iter().any(|p| p.name == name))
            }
            _ => None,
        }
    }
    fn extract_setting(&mut self, name: &str) -> Option<f64> {
        Some(match name {
            "dimension" => self.domain.dimension as f64,
            "world_size" | "universe_size" => 1.0,
            "world_rank" | "universe_rank" => 0.0,
            "nthreads" => 1.0,
            "box_exist" => f64::from(u8::from(self.domain.box_exist)),
            "triclinic" => 0.0,
            "nlocal" => self.atoms.nlocal as f64,
            "nghost" => self.atoms.nghost() as f64,
            "nall" => self.atoms.nall() as f64,
            "ntypes" => self.atoms.ntypes as f64,
            "nbondtypes" => self.atoms.nbondtypes as f64,
            "molecule_flag" => f64::from(u8::from(self.atoms.style.molecular)),
            "rmass_flag" => 0.0,
            "sph_flag" => f64::from(u8::from(self.atoms.style.sph)),
            "bigint" | "tagint" | "imageint" => 8.0,
            "run_beginstep" if self.laststep > self.firststep || self.in_run => {
                self.beginstep as f64
            }
            "run_endstep" if self.laststep > self.firststep || self.in_run => self.endstep as f64,
            _ => return None,
        })
    }
    fn box_exists(&self) -> bool {
        self.domain.box_exist
    }
}
