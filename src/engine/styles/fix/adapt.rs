//! `fix ID group adapt N attribute args ... [reset yes|no] [scale yes|no] [mass yes|no]`
//! (LAMMPS FixAdapt): every N steps (and at each run's setup) set pair or bond coefficients
//! to the value of an equal-style variable, or to that value times the coefficient at the
//! run's start (`scale yes`); `reset yes` puts the start values back when the run ends.
//!
//! - `pair STYLE[:k] PARAM I J v_name`: a parameter the pair style exposes (LAMMPS's
//!   `Pair::extract`: soft `a`; lj/cut `epsilon`, `sigma`; morse `d0`, `r0`, `alpha`; the
//!   SPH styles expose none), for the type pairs I <= J of the ranges; then every type
//!   pair's `init_one` runs again (LAMMPS `Pair::reinit`), so mixed pairs, offsets and
//!   derived tables follow.
//! - `bond STYLE PARAM T v_name`: harmonic `k`, `r0`; zero `r0`.
//! - `atom diameter|diameter/disc|charge v_name`, `kspace v_name`, `angle ...` are parsed as
//!   LAMMPS does; dmp's atom styles have no diameter or charge, no kspace and no angles, so
//!   they stop at the run's init with LAMMPS's error.
//!
//! Order as in LAMMPS: `init` (each run) checks the variables and styles and copies the
//! current values as the originals; `setup_pre_force` and `pre_force` (steps that are a
//! multiple of N; N = 0: setup only) change them before the forces; `post_run` restores.

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods};
use crate::api::{logical, CmdError, CmdResult};
use crate::engine::styles::bond::api::BondStyle;
use crate::engine::styles::pair::api::{bounds, PairStyle, TypePairs};
use crate::engine::{parse_i64, Sim};
use crate::input::variables::VarStyle;

/// A pair or bond style's parameter table (`STYLE PARAM`) and the types of it adapted.
struct Table<T, O> {
    style: String,
    param: String,
    types: T,
    /// the entries at the run's start (`init`)
    orig: O,
}

enum What {
    Pair(Table<TypePairs, Vec<Vec<f64>>>),
    /// bond types lo..=hi
    Bond(Table<(usize, usize), Vec<f64>>),
    Kspace,
    /// `diameter`, `diameter/disc` or `charge`
    Atom(String),
}

struct Adapt {
    what: What,
    var: String,
}

pub struct FixAdapt {
    b: FixBase,
    nevery: u64,
    adapts: Vec<Adapt>,
    reset: bool,
    scale: bool,
}

fn missing(kind: &str) -> CmdError {
    CmdError::new(format!(
        "Illegal fix adapt {kind} command: missing argument(s)"
    ))
}

fn variable(word: &str) -> CmdResult<String> {
    match word.strip_prefix("v_") {
        Some(v) => Ok(v.to_string()),
        None => Err(CmdError::at(
            format!("Argument must be variable not {word}"),
            word,
        )),
    }
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let b = base(sim, id, group, "adapt")?;
    if args.len() < 2 {
        return Err(CmdError::new(
            "Illegal fix adapt command: missing argument(s)",
        ));
    }
    let n = crate::engine::parse_int(&args[0])?;
    if n < 0 {
        return Err(CmdError::at(
            format!("Illegal fix adapt every value {n}"),
            &args[0],
        ));
    }
    let ntypes = sim.atoms.ntypes;
    let nbondtypes = sim.atoms.nbondtypes;
    let mut adapts = Vec::new();
    let mut i = 1;
    while i < args.len() {
        let a = |k: usize| &args[i + k];
        match args[i].as_str() {
            "pair" => {
                if i + 6 > args.len() {
                    return Err(missing("pair"));
                }
                adapts.push(Adapt {
                    what: What::Pair(Table {
                        style: a(1).clone(),
                        param: a(2).clone(),
                        types: TypePairs::parse(a(3), a(4), ntypes)?,
                        orig: vec![vec![0.0; ntypes + 1]; ntypes + 1],
                    }),
                    var: variable(a(5))?,
                });
                i += 6;
            }
            "bond" | "angle" => {
                let kind = args[i].as_str();
                if i + 5 > args.len() {
                    return Err(missing(kind));
                }
                // dmp has no angles: LAMMPS's bounds over 0 angle types
                let nmax = if kind == "bond" { nbondtypes } else { 0 };
                adapts.push(Adapt {
                    what: What::Bond(Table {
                        style: a(1).clone(),
                        param: a(2).clone(),
                        types: bounds(a(3), nmax)?,
                        orig: vec![0.0; nbondtypes + 1],
                    }),
                    var: variable(a(4))?,
                });
                i += 5;
            }
            "kspace" => {
                if i + 2 > args.len() {
                    return Err(missing("kspace"));
                }
                adapts.push(Adapt {
                    what: What::Kspace,
                    var: variable(a(1))?,
                });
                i += 2;
            }
            "atom" => {
                if i + 3 > args.len() {
                    return Err(missing("atom"));
                }
                let p = a(1);
                if !matches!(p.as_str(), "diameter" | "diameter/disc" | "charge") {
                    return Err(CmdError::at(
                        format!("Unsupported per-atom property {p} for fix adapt"),
                        p,
                    ));
                }
                adapts.push(Adapt {
                    what: What::Atom(p.clone()),
                    var: variable(a(2))?,
                });
                i += 3;
            }
            _ => break,
        }
    }
    if adapts.is_empty() {
        return Err(CmdError::new("Nothing to adapt in fix adapt command"));
    }
    let (mut reset, mut scale) = (false, false);
    while i < args.len() {
        let kw = args[i].as_str();
        if !matches!(kw, "reset" | "scale" | "mass") {
            return Err(CmdError::at(
                format!("Unknown fix adapt keyword {kw}"),
                &args[i],
            ));
        }
        let Some(v) = args.get(i + 1) else {
            return Err(missing(kw));
        };
        let flag = logical(v)?;
        match kw {
            "reset" => reset = flag,
            "scale" => scale = flag,
            _ => {} // mass: only for diameter, which dmp's atom styles lack
        }
        i += 2;
    }
    Ok(Box::new(FixAdapt {
        b,
        nevery: n as u64,
        adapts,
        reset,
        scale,
    }))
}

/// LAMMPS `Force::pair_match(name, 1, nsub)`.
fn pair_match<'a>(
    top: &'a mut dyn PairStyle,
    name: &str,
    nsub: usize,
) -> Option<&'a mut dyn PairStyle> {
    if top.name() == name {
        return Some(top);
    }
    let subs = top.sub_styles()?;
    let hits: Vec<usize> = (0..subs.len())
        .filter(|&k| subs[k].name() == name)
        .collect();
    let k = if nsub > 0 {
        *hits.get(nsub - 1)?
    } else if hits.len() == 1 {
        hits[0]
    } else {
        return None;
    };
    Some(subs[k].as_mut())
}

/// `STYLE:k` → (STYLE, k); k = 0 without the annotation.
fn split_nsub(style: &str) -> CmdResult<(&str, usize)> {
    match style.split_once(':') {
        Some((s, k)) => {
            let n = parse_i64(k)?;
            Ok((s, n.max(0) as usize))
        }
        None => Ok((style, 0)),
    }
}

/// The pair table an adaptation writes; Err with LAMMPS's messages.
fn pair_table<'a>(sim: &'a mut Sim, style: &str, param: &str) -> CmdResult<&'a mut Vec<Vec<f64>>> {
    let (name, nsub) = split_nsub(style)?;
    let st = sim
        .pair
        .as_deref_mut()
        .and_then(|p| pair_match(p, name, nsub))
        .ok_or_else(|| CmdError::new(format!("Fix adapt pair style {name} not found")))?;
    st.extract(param).ok_or_else(|| {
        CmdError::new(format!(
            "Fix adapt pair style {name} param {param} not supported"
        ))
    })
}

/// LAMMPS `Force::bond_match`.
fn bond_match<'a>(top: &'a mut dyn BondStyle, name: &str) -> Option<&'a mut dyn BondStyle> {
    if top.name() == name {
        return Some(top);
    }
    let subs = top.sub_styles()?;
    let k = subs.iter().position(|s| s.name() == name)?;
    Some(subs[k].as_mut())
}

fn bond_table<'a>(sim: &'a mut Sim, style: &str, param: &str) -> CmdResult<&'a mut Vec<f64>> {
    let st = sim
        .bond
        .as_deref_mut()
        .and_then(|b| bond_match(b, style))
        .ok_or_else(|| CmdError::new(format!("Fix adapt bond style {style} does not exist")))?;
    st.extract(param).ok_or_else(|| {
        CmdError::new(format!(
            "Fix adapt bond style parameter {param} not supported"
        ))
    })
}

/// `Pair::reinit`: every type pair's init_one again (mixing, offsets, derived tables).
fn pair_reinit(sim: &mut Sim) -> CmdResult {
    let nt = sim.atoms.ntypes;
    if let Some(p) = sim.pair.as_mut() {
        for i in 1..=nt {
            for j in i..=nt {
                p.init_one(i, j)?;
            }
        }
    }
    Ok(())
}

impl FixAdapt {
    fn any_pair(&self) -> bool {
        self.adapts.iter().any(|a| matches!(a.what, What::Pair(_)))
    }
    /// FixAdapt::change_settings.
    fn change(&mut self, sim: &mut Sim) -> CmdResult {
        let scale = self.scale;
        for ad in &mut self.adapts {
            let value = sim.eval_equal(&ad.var)?;
            ad.entries(sim, |t, orig| {
                *t = if scale { value * *orig } else { value }
            })?;
        }
        self.reinit(sim)
    }
    /// FixAdapt::restore_settings.
    fn restore(&mut self, sim: &mut Sim) -> CmdResult {
        for ad in &mut self.adapts {
            ad.entries(sim, |t, orig| *t = *orig)?;
        }
        self.reinit(sim)
    }
    fn reinit(&self, sim: &mut Sim) -> CmdResult {
        if self.any_pair() {
            pair_reinit(sim)?;
        }
        Ok(())
    }
}

impl Adapt {
    /// `f(entry, original)` for every table entry the adaptation writes, in LAMMPS's order
    /// (pair: i <= j over the ranges; bond: the types of the range the table has).
    fn entries(&mut self, sim: &mut Sim, mut f: impl FnMut(&mut f64, &mut f64)) -> CmdResult {
        match &mut self.what {
            What::Pair(p) => {
                let t = pair_table(sim, &p.style, &p.param)?;
                for (i, j) in p.types.iter() {
                    f(&mut t[i][j], &mut p.orig[i][j]);
                }
            }
            What::Bond(b) => {
                let t = bond_table(sim, &b.style, &b.param)?;
                let (lo, hi) = b.types;
                for i in lo..=hi.min(t.len().saturating_sub(1)) {
                    f(&mut t[i], &mut b.orig[i]);
                }
            }
            What::Kspace | What::Atom(_) => {} // refused at init
        }
        Ok(())
    }
}

impl Fix for FixAdapt {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::SETUP_PRE_FORCE | hook::PRE_FORCE
    }
    fn evaluates_variables(&self) -> bool {
        true
    }
    /// FixAdapt::init: variables, styles and parameters checked in the order given; then the
    /// current values become the originals.
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        for ad in &mut self.adapts {
            let v = &ad.var;
            match sim.var_style(v) {
                None => {
                    return Err(CmdError::new(format!(
                        "Variable name {v} for fix adapt does not exist"
                    )))
                }
                Some(VarStyle::Equal | VarStyle::Internal) => {}
                Some(_) => {
                    return Err(CmdError::new(format!(
                        "Variable {v} for fix adapt is invalid style"
                    )))
                }
            }
            ad.entries(sim, |t, orig| *orig = *t)?;
            match &ad.what {
                What::Pair(p) => {
                    let (name, _) = split_nsub(&p.style)?;
                    let st = sim.pair.as_deref().expect("pair style found above");
                    if p.types.iter().any(|(i, j)| !st.check_ijtype(i, j, name)) {
                        return Err(CmdError::new(format!(
                            "Fix adapt type pair range is not valid for pair hybrid sub-style {name}"
                        )));
                    }
                }
                What::Bond(b) => {
                    let st = sim.bond.as_deref().expect("bond style found above");
                    let (lo, hi) = b.types;
                    if (lo..=hi).any(|t| !st.check_itype(t, &b.style)) {
                        return Err(CmdError::new(format!(
                            "Fix adapt type bond range is not valid for bond hybrid sub-style {}",
                            b.style
                        )));
                    }
                }
                What::Kspace => {
                    return Err(CmdError::new(
                        "Fix adapt expected a kspace style but none was defined",
                    ))
                }
                What::Atom(p) => {
                    let attr = if p == "charge" { "charge" } else { "diameter" };
                    return Err(CmdError::new(format!(
                        "Fix adapt requires atom attribute {attr}"
                    ))
                    .hint("dmp's atom styles (sph, bond, atomic) have neither diameter nor charge"));
                }
            }
        }
        Ok(())
    }
    fn setup_pre_force(&mut self, sim: &mut Sim) -> CmdResult {
        self.change(sim)
    }
    fn pre_force(&mut self, sim: &mut Sim) -> CmdResult {
        if self.nevery == 0 || !sim.ntimestep.is_multiple_of(self.nevery) {
            return Ok(());
        }
        self.change(sim)
    }
    fn post_run(&mut self, sim: &mut Sim) -> CmdResult {
        if self.reset {
            self.restore(sim)?;
        }
        Ok(())
    }
}
