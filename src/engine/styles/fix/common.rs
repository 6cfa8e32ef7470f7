//! Helpers shared by the fix styles: the common fields, per-component values that may be
//! constants, `NULL` or `v_name` variables (equal- or atom-style), the `region` keyword,
//! unwrapped coordinates and the `fix_modify energy` flag.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{energy_virial, Fix, FixBase};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::region;
use crate::engine::{parse_f64, Sim};
use crate::input::variables::VarStyle;
use std::collections::HashMap;

/// The boilerplate `id`, `style`, `groupbit` methods reading `self.b`.
macro_rules! base_methods {
    () => {
        fn id(&self) -> &str {
            &self.b.id
        }
        fn style(&self) -> &str {
            &self.b.style
        }
        fn groupbit(&self) -> u32 {
            self.b.groupbit
        }
    };
}
pub(crate) use base_methods;

/// The `hooks`, `setup` and `end_of_step` of a fix that samples (or acts) at run setup and at
/// every end of step alike, both through `self.$sample(sim)` (ave/atom, ave/time, ave/chunk,
/// dt/reset).
macro_rules! sample_hooks {
    ($sample:ident) => {
        fn hooks(&self) -> u32 {
            $crate::engine::styles::fix::api::hook::END_OF_STEP
                | $crate::engine::styles::fix::api::hook::SETUP
        }
        fn setup(&mut self, sim: &mut Sim) -> CmdResult {
            self.$sample(sim)
        }
        fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
            self.$sample(sim)
        }
    };
}
pub(crate) use sample_hooks;

pub fn base(sim: &Sim, id: &str, group: &str, style: &str) -> CmdResult<FixBase> {
    Ok(FixBase {
        id: id.to_string(),
        style: style.to_string(),
        group: group.to_string(),
        groupbit: sim.find_group(group)?,
        energy_flag: false,
        virial_flag: false,
    })
}

/// "Illegal fix STYLE command: why" pointing at `word` when there is one.
pub fn illegal(style: &str, why: &str, word: Option<&String>) -> CmdError {
    let msg = format!("Illegal fix {style} command: {why}");
    CmdError::at_opt(msg, word)
}

/// A fix that takes no arguments: LAMMPS's error at the first one given.
pub fn no_args(style: &str, args: &[String]) -> CmdResult {
    match args.first() {
        Some(w) => Err(illegal(style, "it takes no arguments", Some(w))),
        None => Ok(()),
    }
}

/// The half-step lengths of a velocity-Verlet fix (LAMMPS FixNVE::init): (dtv, dtf) =
/// (dt, ½ dt ftm2v).
pub fn verlet_steps(sim: &Sim) -> (f64, f64) {
    (sim.dt, 0.5 * sim.dt * sim.units.ftm2v)
}

/// "Illegal fix STYLE command: unknown keyword W" pointing at it.
pub fn unknown_keyword(style: &str, word: &String) -> CmdError {
    illegal(style, &format!("unknown keyword {word}"), Some(word))
}

/// At least `n` arguments, else "Illegal fix STYLE command: expected: fix ID group STYLE usage".
pub fn min_args(args: &[String], n: usize, style: &str, usage: &str) -> CmdResult {
    if args.len() < n {
        return Err(illegal(
            style,
            &format!("expected: fix ID group {style} {usage}"),
            args.last(),
        ));
    }
    Ok(())
}

/// An integer argument that must be > 0, else `msg` pointing at it.
pub fn positive_int(word: &String, msg: &str) -> CmdResult<i64> {
    let n = crate::engine::parse_int(word)?;
    if n <= 0 {
        return Err(CmdError::at(msg, word));
    }
    Ok(n)
}

/// Argument `i` or an error naming what is missing.
pub fn arg<'a>(args: &'a [String], i: usize, style: &str, what: &str) -> CmdResult<&'a String> {
    args.get(i)
        .ok_or_else(|| illegal(style, &format!("missing {what}"), args.last()))
}

/// One per-component value of a force fix.
#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    Null,
    Const(f64),
    /// `v_name`; equal or atom style is resolved at `init`.
    Var(String, bool),
}

impl Val {
    pub fn parse(word: &str, allow_null: bool) -> CmdResult<Val> {
        if allow_null && word == "NULL" {
            return Ok(Val::Null);
        }
        if let Some(v) = word.strip_prefix("v_") {
            return Ok(Val::Var(v.to_string(), false));
        }
        Ok(Val::Const(parse_f64(word)?))
    }
    pub fn is_null(&self) -> bool {
        matches!(self, Val::Null)
    }
    /// Check the variable exists and has a usable style; remember whether it is atom-style.
    pub fn init(&mut self, sim: &Sim, style: &str, allow_atom: bool) -> CmdResult {
        if let Val::Var(name, atom) = self {
            match sim.var_style(name) {
                None => {
                    return Err(CmdError::new(format!(
                        "Variable name {name} for fix {style} does not exist"
                    )))
                }
                Some(VarStyle::Equal) => *atom = false,
                Some(VarStyle::Atom) if allow_atom => *atom = true,
                Some(_) => {
                    return Err(CmdError::new(format!(
                        "Variable {name} for fix {style} is invalid style"
                    )))
                }
            }
        }
        Ok(())
    }
    /// Evaluate now for the atoms of a group (LAMMPS `compute_atom(ivar, igroup, ...)`: a
    /// formula with random() draws only for them): None for NULL, else one value per owned
    /// atom (constant ones repeated lazily).
    pub fn eval(&self, sim: &mut Sim, groupbit: u32) -> CmdResult<Evaluated> {
        Ok(match self {
            Val::Null => Evaluated::Null,
            Val::Const(c) => Evaluated::Scalar(*c),
            Val::Var(name, false) => Evaluated::Scalar(sim.eval_equal(name)?),
            Val::Var(name, true) => Evaluated::PerAtom(sim.eval_atom_group(name, groupbit)?),
        })
    }
}

/// Check that the equal-style variable `name` of fix `style` exists (LAMMPS's messages).
pub fn check_equal_var(sim: &Sim, name: &str, style: &str) -> CmdResult {
    match sim.var_style(name) {
        None => Err(CmdError::new(format!(
            "Variable name {name} for fix {style} does not exist"
        ))),
        Some(VarStyle::Equal) => Ok(()),
        Some(_) => Err(CmdError::new(format!(
            "Variable {name} for fix {style} is invalid style"
        ))),
    }
}

/// A value evaluated for this step.
#[derive(Debug, Clone)]
pub enum Evaluated {
    Null,
    Scalar(f64),
    PerAtom(Vec<f64>),
}

impl Evaluated {
    #[inline]
    pub fn get(&self, i: usize) -> Option<f64> {
        match self {
            Evaluated::Null => None,
            Evaluated::Scalar(v) => Some(*v),
            Evaluated::PerAtom(v) => Some(v.get(i).copied().unwrap_or(0.0)),
        }
    }
}

/// An optional `region R` keyword.
#[derive(Debug, Clone, Default)]
pub struct RegionSel {
    pub name: Option<String>,
    idx: Option<usize>,
}

impl RegionSel {
    pub fn set(&mut self, sim: &Sim, word: &str, style: &str) -> CmdResult {
        if sim.find_region(word).is_none() {
            return Err(CmdError::at(
                format!("Region {word} for fix {style} does not exist"),
                word,
            ));
        }
        self.name = Some(word.to_string());
        Ok(())
    }
    pub fn init(&mut self, sim: &Sim, style: &str) -> CmdResult {
        self.idx = None;
        if let Some(n) = &self.name {
            self.idx = Some(sim.find_region(n).ok_or_else(|| {
                CmdError::new(format!("Region {n} for fix {style} does not exist"))
            })?);
        }
        Ok(())
    }
    /// Per owned atom: in group and (if a region was given) inside it at the current x; a
    /// moving region's prematch first.
    pub fn mask(&self, sim: &mut Sim, groupbit: u32) -> CmdResult<Vec<bool>> {
        let k = self
            .idx
            .or_else(|| self.name.as_ref().and_then(|n| sim.find_region(n)));
        if let Some(k) = k {
            sim.region_prematch(k)?;
        }
        let a = &sim.atoms;
        let reg = k.map(|k| &sim.regions[k]);
        Ok((0..a.nlocal)
            .map(|i| {
                a.mask[i] & groupbit != 0
                    && reg.is_none_or(|r| region::inside(&sim.regions, r, a.x[i]))
            })
            .collect())
    }
}

/// Unwrapped position of owned atom i.
#[inline]
pub fn unwrapped(sim: &Sim, i: usize) -> V3 {
    sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i])
}

/// The unwrapped positions of a group's owned atoms by atom tag: what fix move and
/// spring/self keep from their definition (LAMMPS's xoriginal), `x0_restart_methods!`.
pub fn unwrapped_by_tag(sim: &Sim, groupbit: u32) -> HashMap<i64, V3> {
    let mut x0 = HashMap::new();
    for i in 0..sim.atoms.nlocal {
        if sim.atoms.mask[i] & groupbit != 0 {
            x0.insert(sim.atoms.tag[i], unwrapped(sim, i));
        }
    }
    x0
}

/// The restart methods of a fix with an `x0: HashMap<i64, V3>` (`unwrapped_by_tag`): LAMMPS
/// stores the original unwrapped position with each atom (0 for one the fix never saw).
macro_rules! x0_restart_methods {
    () => {
        fn restart_peratom_size(&self) -> usize {
            3
        }
        fn restart_peratom(&self, sim: &Sim, i: usize) -> Vec<f64> {
            self.x0
                .get(&sim.atoms.tag[i])
                .map_or(vec![0.0; 3], |x| x.to_vec())
        }
        fn restore_peratom(&mut self, tag: i64, vals: &[f64]) {
            if let [x, y, z, ..] = *vals {
                self.x0.insert(tag, [x, y, z]);
            }
        }
    };
}
pub(crate) use x0_restart_methods;

/// Shift `x` by periodic box lengths so it lies closest to `xold` (LAMMPS remap_near).
pub fn remap_near(sim: &Sim, x: &mut V3, xold: V3) {
    let p = sim.domain.prd();
    for d in 0..3 {
        if sim.domain.periodic(d) && p[d] > 0.0 {
            let n = ((x[d] - xold[d]) / p[d]).round();
            x[d] -= n * p[d];
        }
    }
}

/// `fix_modify ID energy|virial yes|no` of a fix that supports `energy` / `virial` as given
/// (`super::api::energy_virial`: `yes` is an error for a fix that does not contribute). The
/// flags land in `FixBase::energy_flag` / `virial_flag`; a fix with a virial reads the latter
/// in `Fix::virial`.
pub fn modify_energy(
    args: &[String],
    b: &mut FixBase,
    energy: bool,
    virial: bool,
) -> CmdResult<bool> {
    match energy_virial(args, &b.id, &b.style, energy, virial)? {
        None => Ok(false),
        Some((is_energy, v)) => {
            if is_energy {
                b.energy_flag = v;
            } else {
                b.virial_flag = v;
            }
            Ok(true)
        }
    }
}

/// Scale factors for `units lattice|box` (lattice default).
pub fn units_scale(sim: &Sim, lattice: bool) -> V3 {
    if lattice {
        [
            sim.domain.xlattice,
            sim.domain.ylattice,
            sim.domain.zlattice,
        ]
    } else {
        [1.0; 3]
    }
}

/// Parse `units box|lattice` at args[i]; returns whether lattice units were chosen.
pub fn parse_units(args: &[String], i: usize, style: &str) -> CmdResult<bool> {
    match args.get(i + 1).map(String::as_str) {
        Some("box") => Ok(false),
        Some("lattice") => Ok(true),
        Some(w) => Err(CmdError::at(
            format!("Illegal fix {style} command: units must be box or lattice"),
            w,
        )),
        None => Err(illegal(style, "missing value for units", args.get(i))),
    }
}

/// The fx fy fz values and the `region` keyword of the force fixes (setforce, aveforce,
/// addforce).
#[derive(Debug, Clone)]
pub struct XyzForce {
    pub vals: [Val; 3],
    pub region: RegionSel,
}

impl XyzForce {
    /// The three values at args[0..3] (`NULL` allowed where `allow_null`).
    pub fn parse(args: &[String], allow_null: bool) -> CmdResult<XyzForce> {
        Ok(XyzForce {
            vals: [
                Val::parse(&args[0], allow_null)?,
                Val::parse(&args[1], allow_null)?,
                Val::parse(&args[2], allow_null)?,
            ],
            region: RegionSel::default(),
        })
    }
    pub fn evaluates_variables(&self) -> bool {
        self.vals.iter().any(|v| matches!(v, Val::Var(..)))
    }
    pub fn init_vals(&mut self, sim: &Sim, style: &str, allow_atom: bool) -> CmdResult {
        for v in &mut self.vals {
            v.init(sim, style, allow_atom)?;
        }
        Ok(())
    }
    /// `init_vals`, then the region.
    pub fn init(&mut self, sim: &Sim, style: &str, allow_atom: bool) -> CmdResult {
        self.init_vals(sim, style, allow_atom)?;
        self.region.init(sim, style)
    }
    /// The three values evaluated now for the group, and which owned atoms are selected
    /// (in the group and the region).
    /// (LAMMPS: the region's prematch before the variables.)
    pub fn eval(&self, sim: &mut Sim, groupbit: u32) -> CmdResult<(Vec<Evaluated>, Vec<bool>)> {
        let sel = self.region.mask(sim, groupbit)?;
        let ev = self
            .vals
            .iter()
            .map(|v| v.eval(sim, groupbit))
            .collect::<CmdResult<_>>()?;
        Ok((ev, sel))
    }
}

/// `hooks` and `setup` of a fix that acts in post_force and applies it at run setup too
/// (LAMMPS's `setup() { post_force(vflag); }`).
macro_rules! force_hooks {
    () => {
        fn hooks(&self) -> u32 {
            $crate::engine::styles::fix::api::hook::POST_FORCE
                | $crate::engine::styles::fix::api::hook::SETUP
        }
        fn setup(&mut self, sim: &mut Sim) -> CmdResult {
            self.post_force(sim)
        }
    };
}
pub(crate) use force_hooks;

/// The `Fix` methods of a fix whose energy `self.$field` (or one element of it) joins the
/// potential energy under `fix_modify energy yes`: `energy`, and `modify_param` (energy, and
/// `fix_modify virial` where `virial` is true).
macro_rules! energy_methods {
    ($field:ident $([$k:literal])?, virial: $virial:literal) => {
        fn energy(&mut self, _sim: &mut $crate::engine::Sim) -> f64 {
            if self.b.energy_flag {
                self.$field$([$k])?
            } else {
                0.0
            }
        }
        fn modify_param(&mut self, args: &[String]) -> $crate::api::CmdResult<bool> {
            $crate::engine::styles::fix::common::modify_energy(args, &mut self.b, true, $virial)
        }
    };
}
pub(crate) use energy_methods;

/// The `Fix` methods the force fixes share, reading `self.x` (an `XyzForce`) and
/// `self.foriginal` (the group's total force before the change: f_ID[1..3], extensive):
/// evaluates_variables, `force_hooks`, vector.
macro_rules! xyz_force_methods {
    () => {
        fn evaluates_variables(&self) -> bool {
            self.x.evaluates_variables()
        }
        $crate::engine::styles::fix::common::force_hooks!();
        fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
            (1..=3).contains(&i).then(|| self.foriginal[i - 1])
        }
        fn vector_len(&self) -> usize {
            3
        }
        fn extensive(&self) -> bool {
            true
        }
    };
}
pub(crate) use xyz_force_methods;

/// setforce (`AVE` false) and aveforce (true): the components with their region, and the
/// group's total force before the change (f_ID[1..3]).
pub struct XyzFix<const AVE: bool> {
    pub b: FixBase,
    pub x: XyzForce,
    pub foriginal: [f64; 3],
}

/// `fix ID group setforce|aveforce fx fy fz [region R]`.
pub fn create_xyz<const AVE: bool>(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>>
where
    XyzFix<AVE>: Fix,
{
    let st = if AVE { "aveforce" } else { "setforce" };
    let x = parse_xyz_region(sim, st, args)?;
    Ok(Box::new(XyzFix::<AVE> {
        b: base(sim, id, group, st)?,
        x,
        foriginal: [0.0; 3],
    }))
}

/// The shared syntax of setforce and aveforce: `fx fy fz [region R]`, each component a
/// constant, NULL or a variable.
pub fn parse_xyz_region(sim: &Sim, st: &str, args: &[String]) -> CmdResult<XyzForce> {
    min_args(args, 3, st, "fx fy fz [region R]")?;
    let mut x = XyzForce::parse(args, true)?;
    let region = &mut x.region;
    let mut i = 3;
    while i < args.len() {
        match args[i].as_str() {
            "region" => {
                let w = arg(args, i + 1, st, "region ID")?;
                region.set(sim, w, st)?;
                i += 2;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse() {
        assert_eq!(Val::parse("NULL", true).unwrap(), Val::Null);
        assert!(Val::parse("NULL", false).is_err());
        assert_eq!(
            Val::parse("v_a", false).unwrap(),
            Val::Var("a".into(), false)
        );
        assert_eq!(Val::parse("2.5", false).unwrap(), Val::Const(2.5));
        assert_eq!(Evaluated::PerAtom(vec![1.0, 2.0]).get(1), Some(2.0));
    }
}
