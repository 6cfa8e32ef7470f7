//! Embedding dmp in another program (the Python module `dmp`): a `Session` owns one
//! interpreter and its native engine and keeps their state between calls, as a LAMMPS handle
//! from `lammps_open` does, and answers what LAMMPS's library interface answers (globals,
//! box, variables, computes, fixes, per-atom data, gather/scatter by atom ID). It also holds
//! the interrupt flag a long `run` polls, so Ctrl-C in the host stops it between steps.
//!
//! Everything here reads the engine through its public items; nothing in the engine knows
//! it is embedded.

use crate::api::{CmdError, CmdResult, EvalEnv, StyleDoc};
use crate::engine::{NativeEngine, Sim};
use crate::input::boundary::{CommandCtx, Engine};
use crate::input::variables::{VarStyle, Variables};
use crate::input::{DeckError, Interpreter};
use crate::output::Output;

mod types;

/// LAMMPS's version number as `lammps_version` reports it (the version dmp reproduces).
pub const LAMMPS_VERSION: i64 = 20250722;

pub use crate::engine::system::interrupt::{
    interrupt, poll_interrupt, set_interrupt_poll, INTERRUPTED,
};

pub use types::dtype;

/// A value of a global property or variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Int(i64),
    Double(f64),
    Ints(Vec<i64>),
    Doubles(Vec<f64>),
    Str(String),
}

/// Where a per-atom property lives in dmp's memory: `rows` × `cols` elements of `dtype`
/// (one of `dtype::*`; `usize` and `i64` storage are both 8-byte integers) from `addr`.
/// Valid until atoms are added, removed, sorted or the session runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtomView {
    pub addr: usize,
    pub dtype: i32,
    pub rows: usize,
    pub cols: usize,
}

/// One thermo column of the last output: header name, value, integer or not.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermoField {
    pub name: String,
    pub value: f64,
    pub int: bool,
}

/// The engine as the interpreter sees it: the session's `NativeEngine` through a pointer.
/// The session frees the engine after the interpreter, and reaches it only between
/// interpreter calls (it holds `&mut self` for both), so the two never alias.
struct Shared(*mut NativeEngine);

impl Shared {
    fn get(&mut self) -> &mut NativeEngine {
        // SAFETY: see the type's comment; the pointer comes from Box::into_raw and outlives us.
        unsafe { &mut *self.0 }
    }
}

impl Engine for Shared {
    fn command(&mut self, name: &str, args: &[String], ctx: &mut CommandCtx) -> CmdResult<bool> {
        self.get().command(name, args, ctx)
    }
    fn clear(&mut self) {
        self.get().clear()
    }
    fn env(&mut self) -> &mut dyn EvalEnv {
        self.get().env()
    }
    fn command_names(&self) -> Vec<&'static str> {
        // SAFETY: as get(), read-only.
        unsafe { &*self.0 }.command_names()
    }
    fn styles(&self) -> Vec<StyleDoc> {
        // SAFETY: as get(), read-only.
        unsafe { &*self.0 }.styles()
    }
    fn finish(&mut self, out: &mut Output) {
        self.get().finish(out)
    }
}

/// One dmp instance driven call by call.
pub struct Session {
    it: Option<Interpreter>,
    eng: *mut NativeEngine,
    closed: bool,
}

impl Drop for Session {
    fn drop(&mut self) {
        self.close();
        drop(self.it.take());
        // SAFETY: created by Box::into_raw in new(); the interpreter holding the other
        // pointer is gone.
        drop(unsafe { Box::from_raw(self.eng) });
    }
}

impl Session {
    /// A session with `lmp`'s command-line options (`-log`, `-screen`, `-var`, `-echo`,
    /// `-nocite`, `-skiprun`); prints the banner as `lammps_open` does.
    pub fn new(args: &[String]) -> Result<Session, String> {
        let a = crate::cli::parse_lmp_args(args, false)?;
        if a.allow_write_anywhere {
            crate::output::set_allow_write_anywhere(true);
        }
        let mut out = Output::default();
        match a.screen.as_deref() {
            Some("none") => out.screen = None,
            Some(f) => {
                let file = crate::output::create_file(f, false)
                    .map_err(|e| format!("Cannot open screen file {f}: {e}"))?;
                out.screen = Some(Box::new(std::io::BufWriter::new(file)));
            }
            None => {}
        }
        let log = a.log.clone().unwrap_or_else(|| "log.lammps".into());
        out.open_log(&log, false)
            .map_err(|e| format!("Cannot open logfile {log}: {e}"))?;
        let eng = Box::into_raw(Box::new(NativeEngine { sim: Sim::new() }));
        let mut it = Interpreter::new(Box::new(Shared(eng)), out);
        for (n, v) in &a.vars {
            it.set_command_line_var(n, v.clone());
        }
        if let Some(e) = &a.echo {
            it.set_echo(e).map_err(|e| e.message())?;
        }
        it.set_skiprun(a.skiprun);
        it.set_allow_shell(a.allow_shell);
        it.banner();
        it.out.flush();
        Ok(Session {
            it: Some(it),
            eng,
            closed: false,
        })
    }

    fn it(&mut self) -> &mut Interpreter {
        self.it.as_mut().expect("interpreter lives until drop")
    }

    /// The engine state (atoms, box, computes…).
    pub fn sim(&mut self) -> &mut Sim {
        // SAFETY: no interpreter call is running while we hold &mut self.
        unsafe { &mut (*self.eng).sim }
    }

    /// The interpreter's variables and the engine state together (formulas need both).
    fn vars_sim(&mut self) -> (&mut Variables, &mut Sim) {
        // SAFETY: as sim(); `vars` is a field of the interpreter, disjoint from the engine.
        let sim = unsafe { &mut (*self.eng).sim };
        (&mut self.it().vars, sim)
    }

    fn check_open(&self) -> Result<(), DeckError> {
        if self.closed {
            return Err(DeckError::bare("the dmp instance was closed"));
        }
        Ok(())
    }

    /// Print a failed call's message where the output goes (as LAMMPS prints its errors).
    fn report(&mut self, r: Result<(), DeckError>) -> Result<(), DeckError> {
        if let Err(e) = &r {
            let out = &mut self.it().out;
            out.both(&format!("{e}\n"));
            out.flush();
        }
        r
    }

    /// One input line (`lammps_command`).
    pub fn command(&mut self, line: &str) -> Result<(), DeckError> {
        self.check_open()?;
        let r = self.it().run_string("command", line);
        self.report(r)
    }

    /// A block of input lines (`lammps_commands_string`; `&` continuation and triple quotes
    /// work across lines).
    pub fn commands_string(&mut self, text: &str) -> Result<(), DeckError> {
        self.check_open()?;
        let r = self.it().run_string("commands_string", text);
        self.report(r)
    }

    /// An input file (`lammps_file`).
    pub fn file(&mut self, path: &str) -> Result<(), DeckError> {
        self.check_open()?;
        let r = self.it().run_file(path);
        self.report(r)
    }

    /// End of input: flush dumps, print the total wall time. Later commands fail.
    pub fn close(&mut self) {
        if !self.closed {
            self.closed = true;
            self.it().finish();
        }
    }

    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Substitute `$x`, `${x}`, `$(expr)` in a line as the input reader would.
    pub fn expand(&mut self, line: &str) -> CmdResult<String> {
        let (vars, sim) = self.vars_sim();
        vars.substitute(line, sim)
    }

    /// An immediate (equal-style) formula (`lammps_eval`).
    pub fn eval(&mut self, expr: &str) -> CmdResult<f64> {
        let (vars, sim) = self.vars_sim();
        vars.eval_formula(expr, sim)
    }

    pub fn natoms(&mut self) -> usize {
        let s = self.sim();
        if s.natoms > 0 {
            s.natoms
        } else {
            s.atoms.nlocal
        }
    }

    /// `lammps_extract_setting`: None for an unknown name (LAMMPS returns -1).
    pub fn extract_setting(&mut self, name: &str) -> Option<i64> {
        let s = self.sim();
        match name {
            "nmax" => Some(s.atoms.x.capacity().max(s.atoms.nall()) as i64),
            "tagint" | "imageint" => Some(4),
            "bigint" => Some(8),
            "sph_flag" if !s.atoms.style.sph => Some(-1),
            _ => EvalEnv::extract_setting(s, name).map(|v| v as i64),
        }
    }

    /// A thermo keyword's value now (`lammps_get_thermo`); LAMMPS gives 0 for unknown names.
    pub fn get_thermo(&mut self, name: &str) -> CmdResult<f64> {
        let sim = self.sim();
        if !sim.domain.box_exist {
            return Err(CmdError::new(
                "lammps_get_thermo(): Thermo keywords require a simulation box",
            ));
        }
        match crate::engine::output::thermo::keyword_value(sim, name) {
            Some(r) => r,
            None => Ok(0.0),
        }
    }

    /// The step of the last thermo output, None before the first run. dmp prints thermo on
    /// the last step of every run, as LAMMPS does, so that is the current step.
    pub fn last_thermo_step(&mut self) -> Option<u64> {
        let s = self.sim();
        (!s.first_run).then_some(s.ntimestep)
    }

    /// The columns of the last thermo output (`lammps_last_thermo`). LAMMPS caches the
    /// values it printed; dmp evaluates the thermo line again at full precision. After a run
    /// nothing has changed since the last output, so the values are the printed ones (a
    /// scatter or `set` in between shows the changed state instead).
    pub fn last_thermo(&mut self) -> CmdResult<Option<Vec<ThermoField>>> {
        if self.last_thermo_step().is_none() {
            return Ok(None);
        }
        use crate::engine::output::thermo::{self, LineStyle};
        let sim = self.sim();
        let th = &mut sim.thermo;
        // one line, every float as %.17e (exact, always with an exponent) and ints as %d, so
        // the columns split on spaces and the type shows in the text
        let saved = (
            th.line,
            th.format_line.take(),
            std::mem::take(&mut th.format_col),
            th.format_float.replace("%.17e".into()),
            th.format_int.replace("%d".into()),
        );
        th.line = LineStyle::One;
        let head = thermo::header_text(sim);
        let line = thermo::line_text(sim, false);
        let th = &mut sim.thermo;
        th.line = saved.0;
        th.format_line = saved.1;
        th.format_col = saved.2;
        th.format_float = saved.3;
        th.format_int = saved.4;
        let line = line?;
        let mut out = Vec::new();
        for (name, text) in head.split_whitespace().zip(line.split_whitespace()) {
            let int = !text.contains(['e', 'n', 'i']);
            let value = match text.trim_start_matches('-') {
                t if t.starts_with("nan") => f64::NAN,
                _ => text.parse::<f64>().map_err(|_| {
                    CmdError::new(format!("thermo value '{text}' of {name} is not a number"))
                })?,
            };
            out.push(ThermoField {
                name: name.to_string(),
                value,
                int,
            });
        }
        Ok(Some(out))
    }

    /// The data type `extract_global` gives `name` (`dtype::*`), None if unknown.
    pub fn extract_global_datatype(&mut self, name: &str) -> Option<i32> {
        self.extract_global(name).map(|v| match (name, v) {
            ("periodicity" | "procgrid", _) => dtype::INT,
            ("nlocal" | "nghost" | "nmax" | "ntypes" | "triclinic" | "q_flag", _) => dtype::INT,
            (_, Value::Int(_) | Value::Ints(_)) => dtype::INT64,
            (_, Value::Double(_) | Value::Doubles(_)) => dtype::DOUBLE,
            (_, Value::Str(_)) => dtype::STRING,
        })
    }

    /// `lammps_extract_global` for the properties dmp has.
    pub fn extract_global(&mut self, name: &str) -> Option<Value> {
        let nmax = self.extract_setting("nmax").unwrap_or(0);
        let s = self.sim();
        let d = &s.domain;
        let u = &s.units;
        let per = |k: usize| i64::from(d.periodic(k));
        Some(match name {
            "units" => Value::Str(u.name.to_string()),
            "atom_style" => Value::Str(
                if s.atoms.style.substyles.len() > 1 {
                    "hybrid"
                } else {
                    s.atoms.style.name.as_str()
                }
                .to_string(),
            ),
            "pair_style" => Value::Str(s.pair.as_ref()?.name().to_string()),
            "bond_style" => Value::Str(s.bond.as_ref()?.name().to_string()),
            "dt" => Value::Double(s.dt),
            "ntimestep" => Value::Int(s.ntimestep as i64),
            "atime" => Value::Double(s.atime),
            "atimestep" => Value::Int(s.atimestep as i64),
            "boxlo" | "sublo" => Value::Doubles(d.boxlo.to_vec()),
            "boxhi" | "subhi" => Value::Doubles(d.boxhi.to_vec()),
            "boxxlo" => Value::Double(d.boxlo[0]),
            "boxxhi" => Value::Double(d.boxhi[0]),
            "boxylo" => Value::Double(d.boxlo[1]),
            "boxyhi" => Value::Double(d.boxhi[1]),
            "boxzlo" => Value::Double(d.boxlo[2]),
            "boxzhi" => Value::Double(d.boxhi[2]),
            "xy" | "yz" | "xz" => Value::Double(0.0),
            "xlattice" => Value::Double(d.xlattice),
            "ylattice" => Value::Double(d.ylattice),
            "zlattice" => Value::Double(d.zlattice),
            "periodicity" => Value::Ints(vec![per(0), per(1), per(2)]),
            "procgrid" => Value::Ints(vec![1, 1, 1]),
            "triclinic" | "q_flag" => Value::Int(0),
            "natoms" => Value::Int(self.natoms() as i64),
            "nbonds" => Value::Int(self.sim().atoms.nbonds() as i64),
            "nangles" | "ndihedrals" | "nimpropers" => Value::Int(0),
            "nlocal" => Value::Int(s.atoms.nlocal as i64),
            "nghost" => Value::Int(s.atoms.nghost() as i64),
            "nmax" => Value::Int(nmax),
            "ntypes" => Value::Int(s.atoms.ntypes as i64),
            "special_lj" => Value::Doubles(s.special_lj.to_vec()),
            "special_coul" => Value::Doubles(s.special_coul.to_vec()),
            "boltz" => Value::Double(u.boltz),
            "mvv2e" => Value::Double(u.mvv2e),
            "ftm2v" => Value::Double(u.ftm2v),
            "nktv2p" => Value::Double(u.nktv2p),
            _ => return None,
        })
    }

    /// `lammps_extract_box`: lo, hi, xy, yz, xz, periodicity, box_change.
    pub fn extract_box(&mut self) -> ([f64; 3], [f64; 3], [i32; 3]) {
        let d = &self.sim().domain;
        let p = |k| i32::from(d.periodic(k));
        (d.boxlo, d.boxhi, [p(0), p(1), p(2)])
    }

    /// `lammps_reset_box` (orthogonal boxes only: dmp has no tilt). Atoms are not moved,
    /// as in LAMMPS; the next run re-wraps and re-neighbors them.
    pub fn reset_box(&mut self, lo: [f64; 3], hi: [f64; 3], tilt: [f64; 3]) -> CmdResult {
        if tilt.iter().any(|&t| t != 0.0) {
            return Err(CmdError::new(
                "lammps_reset_box(): dmp supports orthogonal boxes only (xy, yz, xz must be 0)",
            ));
        }
        let d = &mut self.sim().domain;
        if !d.box_exist {
            return Err(CmdError::new(
                "lammps_reset_box(): Box command before simulation box is defined",
            ));
        }
        d.set_initial_box(lo, hi, false).map_err(CmdError::new)
    }

    /// The LAMMPS variable data type (`LMP_VAR_*`) of a variable, None if it does not exist.
    pub fn variable_datatype(&mut self, name: &str) -> Option<i32> {
        Some(match self.it().vars.style(name)? {
            VarStyle::Equal | VarStyle::Internal => 0,
            VarStyle::Atom => 1,
            VarStyle::Vector => 2,
            _ => 3,
        })
    }

    /// `lammps_extract_variable` with the type `vartype` (`LMP_VAR_*`). `group` is used by
    /// atom-style variables only, as in LAMMPS (atoms outside it get 0).
    pub fn extract_variable(
        &mut self,
        name: &str,
        group: Option<&str>,
        vartype: i32,
    ) -> CmdResult<Option<Value>> {
        if self.it().vars.style(name).is_none() {
            return Ok(None);
        }
        let (vars, sim) = self.vars_sim();
        Ok(Some(match vartype {
            0 => Value::Double(vars.compute_equal(name, sim)?),
            1 => {
                sim.vars = vars.clone();
                let bit = sim.find_group(group.unwrap_or("all"))?;
                let mut v = sim.eval_atom_group(name, bit)?;
                // LAMMPS gives 0 to every atom outside the group, whatever the formula
                for (i, x) in v.iter_mut().enumerate() {
                    if !sim.in_group(i, bit) {
                        *x = 0.0;
                    }
                }
                Value::Doubles(v)
            }
            2 => Value::Doubles(vars.compute_vector(name, sim)?),
            3 => Value::Str(vars.string_value(name, sim)?),
            _ => return Ok(None),
        }))
    }

    /// `lammps_set_string_variable`: 0, or -1 when `name` is not a string-style variable.
    pub fn set_string_variable(&mut self, name: &str, value: &str) -> CmdResult<i32> {
        if self.it().vars.style(name) != Some(VarStyle::String) {
            return Ok(-1);
        }
        let (vars, sim) = self.vars_sim();
        let args = [name.to_string(), "string".into(), value.to_string()];
        vars.define(&args, sim, &mut |s, _, _| Ok(s.to_string()))?;
        Ok(0)
    }

    /// `lammps_set_internal_variable`: 0, or -1 when `name` is not internal-style.
    pub fn set_internal_variable(&mut self, name: &str, value: f64) -> CmdResult<i32> {
        match self.it().vars.style(name) {
            None => Err(CmdError::at(
                format!("lammps_set_internal_variable(): Variable {name} does not exist"),
                name,
            )),
            Some(VarStyle::Internal) => {
                self.it().vars.set_internal(name, value);
                Ok(0)
            }
            Some(_) => Ok(-1),
        }
    }

    fn compute_index(&mut self, id: &str) -> CmdResult<usize> {
        self.sim().find_compute(id).ok_or_else(|| {
            CmdError::at(
                format!("lammps_extract_compute(): Could not find compute with ID {id}"),
                id,
            )
        })
    }

    /// Sizes of a compute: (has scalar, global vector length, per-atom columns: None none,
    /// Some(0) a vector, Some(n) n columns).
    pub fn compute_shape(&mut self, id: &str) -> CmdResult<(bool, usize, Option<usize>)> {
        let k = self.compute_index(id)?;
        let c = self.sim().computes[k]
            .as_ref()
            .ok_or_else(|| CmdError::new(format!("compute {id} is busy")))?;
        Ok((c.has_scalar(), c.vector_len(), c.peratom_cols()))
    }

    /// A compute's global scalar, evaluated now as `lammps_extract_compute` does.
    pub fn compute_scalar(&mut self, id: &str) -> CmdResult<f64> {
        let k = self.compute_index(id)?;
        self.sim()
            .with_compute(k, |c, sim| c.scalar(sim))
            .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} is busy"))))
    }

    /// A compute's global vector (a copy: dmp computes elements on demand).
    pub fn compute_vector(&mut self, id: &str) -> CmdResult<Vec<f64>> {
        let k = self.compute_index(id)?;
        self.sim()
            .with_compute(k, |c, sim| {
                (1..=c.vector_len())
                    .map(|i| c.vector(sim, i))
                    .collect::<CmdResult<Vec<f64>>>()
            })
            .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} is busy"))))
    }

    /// A compute's per-atom values for the owned atoms, row-major (nlocal × max(cols, 1)),
    /// and the column count (0 for a vector). A copy: dmp computes per-atom values on demand.
    pub fn compute_peratom(&mut self, id: &str) -> CmdResult<(Vec<f64>, usize)> {
        let k = self.compute_index(id)?;
        let Some(cols) = self.compute_shape(id)?.2 else {
            return Err(CmdError::at(
                format!("lammps_extract_compute(): Compute {id} does not compute per-atom data"),
                id,
            ));
        };
        let n = self.sim().atoms.nlocal;
        self.sim()
            .with_compute(k, |c, sim| {
                if cols == 0 {
                    return c.peratom(sim, None).map(|v| (v, 0));
                }
                let mut out = vec![0.0; n * cols];
                for j in 0..cols {
                    let col = c.peratom(sim, Some(j + 1))?;
                    for (i, v) in col.iter().take(n).enumerate() {
                        out[i * cols + j] = *v;
                    }
                }
                Ok((out, cols))
            })
            .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} is busy"))))
    }

    fn fix_index(&mut self, id: &str) -> CmdResult<usize> {
        self.sim().find_fix(id).ok_or_else(|| {
            CmdError::at(
                format!("lammps_extract_fix(): Could not find fix with ID {id}"),
                id,
            )
        })
    }

    /// A fix's global scalar (`nrow` None) or element `nrow` (0-based) of its global vector.
    pub fn fix_global(&mut self, id: &str, nrow: Option<usize>) -> CmdResult<f64> {
        let k = self.fix_index(id)?;
        let r = self.sim().with_fix(k, |f, sim| match nrow {
            None => f.scalar(sim),
            Some(i) => f.vector(sim, i + 1),
        });
        r.flatten().ok_or_else(|| {
            CmdError::at(
                format!("lammps_extract_fix(): Fix {id} does not compute that global value"),
                id,
            )
        })
    }

    pub fn fix_vector_len(&mut self, id: &str) -> CmdResult<usize> {
        let k = self.fix_index(id)?;
        Ok(self.sim().fixes[k].as_ref().map_or(0, |f| f.vector_len()))
    }

    /// A fix's per-atom vector for the owned atoms (a copy), None if it has none.
    pub fn fix_peratom(&mut self, id: &str) -> CmdResult<Option<Vec<f64>>> {
        let k = self.fix_index(id)?;
        Ok(self
            .sim()
            .with_fix(k, |f, sim| f.peratom(sim, None))
            .flatten())
    }

    /// Where per-atom property `name` lives (`lammps_extract_atom`), None if dmp's atom
    /// style does not have it. `image` is not offered: dmp keeps three ints per atom where
    /// LAMMPS packs one (gather_atoms("image", 0, 3) gives the flags).
    pub fn atom_view(&mut self, name: &str) -> Option<AtomView> {
        let a = &mut self.sim().atoms;
        let (nall, nlocal, sph) = (a.nall(), a.nlocal, a.style.sph);
        let f2 = |v: &mut Vec<[f64; 3]>, rows| AtomView {
            addr: v.as_mut_ptr() as usize,
            dtype: dtype::DOUBLE_2D,
            rows,
            cols: 3,
        };
        let f1 = |v: &mut Vec<f64>, rows| AtomView {
            addr: v.as_mut_ptr() as usize,
            dtype: dtype::DOUBLE,
            rows,
            cols: 1,
        };
        Some(match name {
            "x" => f2(&mut a.x, nall),
            "v" => f2(&mut a.v, nlocal),
            "f" => f2(&mut a.f, nall),
            "vest" if sph => f2(&mut a.vest, nall),
            "rho" if sph => f1(&mut a.rho, nall),
            "drho" if sph => f1(&mut a.drho, nlocal),
            "esph" if sph => f1(&mut a.esph, nall),
            "desph" if sph => f1(&mut a.desph, nlocal),
            "cv" if sph => f1(&mut a.cv, nall),
            "mass" => {
                let n = a.mass.len();
                f1(&mut a.mass, n)
            }
            "id" => AtomView {
                addr: a.tag.as_mut_ptr() as usize,
                dtype: dtype::INT64,
                rows: nall,
                cols: 1,
            },
            "type" => AtomView {
                addr: a.typ.as_mut_ptr() as usize,
                dtype: dtype::INT64,
                rows: nall,
                cols: 1,
            },
            "mask" => AtomView {
                addr: a.mask.as_mut_ptr() as usize,
                dtype: dtype::INT,
                rows: nall,
                cols: 1,
            },
            "molecule" if a.style.molecular => AtomView {
                addr: a.molecule.as_mut_ptr() as usize,
                dtype: dtype::INT64,
                rows: nall,
                cols: 1,
            },
            _ => return None,
        })
    }

    /// Owned atoms' local indices in atom-ID order 1..=natoms (gather/scatter need
    /// consecutive IDs, as LAMMPS's do).
    fn by_id(&mut self, who: &str) -> CmdResult<Vec<usize>> {
        let a = &self.sim().atoms;
        let n = a.nlocal;
        let mut order = vec![usize::MAX; n];
        for i in 0..n {
            let t = a.tag[i];
            if t < 1 || t as usize > n || order[t as usize - 1] != usize::MAX {
                return Err(CmdError::new(format!(
                    "lammps_{who}(): Atom-IDs must exist and be consecutive"
                )));
            }
            order[t as usize - 1] = i;
        }
        Ok(order)
    }

    /// Per-atom property `name`, `count` values per atom, ordered by atom ID
    /// (`lammps_gather_atoms`).
    pub fn gather(&mut self, name: &str, count: usize) -> CmdResult<Vec<f64>> {
        let order = self.by_id("gather_atoms")?;
        let a = &self.sim().atoms;
        let sph = a.style.sph;
        let v3 = |v: &Vec<[f64; 3]>, i: usize, k: usize| v[i][k];
        let get: Box<dyn Fn(usize, usize) -> f64 + '_> = match (name, count) {
            ("x", 3) => Box::new(|i, k| v3(&a.x, i, k)),
            ("v", 3) => Box::new(|i, k| v3(&a.v, i, k)),
            ("f", 3) => Box::new(|i, k| v3(&a.f, i, k)),
            ("vest", 3) if sph => Box::new(|i, k| v3(&a.vest, i, k)),
            ("image", 3) => Box::new(|i, k| f64::from(a.image[i][k])),
            ("image", 1) => Box::new(|i, _| {
                let m = |k: usize| (i64::from(a.image[i][k]) + 512) & 1023;
                (m(0) | (m(1) << 10) | (m(2) << 20)) as f64
            }),
            ("rho", 1) if sph => Box::new(|i, _| a.rho[i]),
            ("drho", 1) if sph => Box::new(|i, _| a.drho[i]),
            ("esph", 1) if sph => Box::new(|i, _| a.esph[i]),
            ("desph", 1) if sph => Box::new(|i, _| a.desph[i]),
            ("cv", 1) if sph => Box::new(|i, _| a.cv[i]),
            ("id", 1) => Box::new(|i, _| a.tag[i] as f64),
            ("type", 1) => Box::new(|i, _| a.typ[i] as f64),
            ("mask", 1) => Box::new(|i, _| f64::from(a.mask[i])),
            ("molecule", 1) => Box::new(|i, _| a.molecule[i] as f64),
            ("mass", 1) => Box::new(|i, _| a.mass_of(i)),
            _ => return Err(unknown_property("gather_atoms", name, count)),
        };
        let mut out = Vec::with_capacity(order.len() * count);
        for &i in &order {
            for k in 0..count {
                out.push(get(i, k));
            }
        }
        Ok(out)
    }

    /// Set per-atom property `name` from `data` (`count` values per atom, in atom-ID order),
    /// `lammps_scatter_atoms`. Ghost copies are refreshed by the next run's setup.
    pub fn scatter(&mut self, name: &str, count: usize, data: &[f64]) -> CmdResult {
        let order = self.by_id("scatter_atoms")?;
        if data.len() < order.len() * count {
            return Err(CmdError::new(format!(
                "lammps_scatter_atoms(): {} values given for {} atoms x {count}",
                data.len(),
                order.len()
            )));
        }
        let sim = self.sim();
        let ntypes = sim.atoms.ntypes;
        let a = &mut sim.atoms;
        let sph = a.style.sph;
        for (n, &i) in order.iter().enumerate() {
            let d = &data[n * count..(n + 1) * count];
            match (name, count) {
                ("x", 3) => a.x[i] = [d[0], d[1], d[2]],
                ("v", 3) => a.v[i] = [d[0], d[1], d[2]],
                ("f", 3) => a.f[i] = [d[0], d[1], d[2]],
                ("vest", 3) if sph => a.vest[i] = [d[0], d[1], d[2]],
                ("image", 3) => a.image[i] = [d[0] as i32, d[1] as i32, d[2] as i32],
                ("rho", 1) if sph => a.rho[i] = d[0],
                ("drho", 1) if sph => a.drho[i] = d[0],
                ("esph", 1) if sph => a.esph[i] = d[0],
                ("desph", 1) if sph => a.desph[i] = d[0],
                ("cv", 1) if sph => a.cv[i] = d[0],
                ("type", 1) => {
                    let t = d[0];
                    if t.fract() != 0.0 || t < 1.0 || t as usize > ntypes {
                        return Err(CmdError::new(format!(
                            "lammps_scatter_atoms(): Invalid atom type {t} (1..{ntypes})"
                        )));
                    }
                    a.typ[i] = t as usize;
                }
                ("mask", 1) => a.mask[i] = d[0] as u32,
                ("molecule", 1) => a.molecule[i] = d[0] as i64,
                _ => return Err(unknown_property("scatter_atoms", name, count)),
            }
        }
        Ok(())
    }

    /// Styles of a LAMMPS category (`pair`, `bond`, `fix`, `compute`, `atom`, `region`,
    /// `dump`, `command`, `integrate`), as `lammps_style_name` lists them.
    pub fn available_styles(&mut self, category: &str) -> Vec<String> {
        let kind = match category {
            "atom" => "atom_style",
            "pair" => "pair_style",
            "bond" => "bond_style",
            "integrate" => return vec!["verlet".into()],
            other => other,
        };
        let eng = unsafe { &*self.eng };
        let mut v: Vec<String> = eng
            .styles()
            .iter()
            .filter(|s| s.kind == kind)
            .map(|s| s.name.to_string())
            .collect();
        if category == "command" {
            // the input-language commands the interpreter runs itself
            v.extend(
                crate::input::commands::INPUT_COMMANDS
                    .iter()
                    .map(|(n, _)| n.to_string()),
            );
            v.push("run".into());
        }
        v.sort();
        v.dedup();
        v
    }

    /// IDs defined in a category (`compute`, `fix`, `group`, `region`, `variable`, `dump`).
    pub fn available_ids(&mut self, category: &str) -> Vec<String> {
        if category == "variable" {
            return self.it().vars.names();
        }
        let s = self.sim();
        match category {
            "compute" => s.computes.iter().flatten().map(|c| c.id().into()).collect(),
            "fix" => s.fixes.iter().flatten().map(|f| f.id().into()).collect(),
            "group" => s.groups.list().map(String::from).collect(),
            "region" => s.regions.iter().map(|r| r.id.clone()).collect(),
            "dump" => s.dumps.iter().map(|d| d.id.clone()).collect(),
            _ => Vec::new(),
        }
    }
}

fn unknown_property(who: &str, name: &str, count: usize) -> CmdError {
    CmdError::at(
        format!("lammps_{who}(): unsupported property '{name}' with count {count} in dmp"),
        name,
    )
}

#[cfg(test)]
mod tests;
