//! The evaluator: an `Expr` to a value over `&mut dyn EvalEnv` (the engine's state) and
//! `&mut dyn VarScope` (the variables), whole-vector or, for atom-style formulas that draw
//! random numbers, atom by atom in LAMMPS's tree order.

use super::{parse, BOp, Cmp, Expr, Mode, UOp, Val, VarScope, VarStyle, ATOM_VECTORS};
use crate::api::{CmdError, CmdResult, EvalEnv};
use std::collections::{HashMap, HashSet};

pub struct Cx<'a> {
    pub vars: &'a mut dyn VarScope,
    pub env: &'a mut dyn EvalEnv,
    pub mode: Mode,
}

pub(super) fn err(msg: &str) -> CmdError {
    CmdError::new(msg)
}
pub(super) fn invalid_math(name: &str) -> CmdError {
    CmdError::at("Invalid math function in variable formula", name).hint(format!(
        "check the number and values of the arguments of {name}()"
    ))
}
/// A generator error (bad seed) pointing at the function.
pub(super) fn rng_err(name: &str, e: CmdError) -> CmdError {
    if e.msg.starts_with("Invalid math function") {
        invalid_math(name)
    } else {
        CmdError::at(e.msg, name)
    }
}
pub(super) const BOX_ERR: &str = "Variable evaluation before simulation box is defined";

pub(super) fn b(x: bool) -> f64 {
    if x {
        1.0
    } else {
        0.0
    }
}

pub(super) fn apply_bin(op: BOp, a: f64, c: f64) -> CmdResult<f64> {
    Ok(match op {
        BOp::Add => a + c,
        BOp::Sub => a - c,
        BOp::Mul => a * c,
        BOp::Div => {
            if c == 0.0 {
                return Err(err("Divide by 0 in variable formula"));
            }
            a / c
        }
        BOp::Mod => {
            if c == 0.0 {
                return Err(err("Modulo 0 in variable formula"));
            }
            a % c
        }
        BOp::Pow => {
            if c == 0.0 {
                1.0
            } else if a == 0.0 && c < 0.0 {
                return Err(err("Invalid power expression in variable formula"));
            } else {
                a.powf(c)
            }
        }
        BOp::Cmp(op) => b(op.holds(a, c)),
        BOp::And => b(a != 0.0 && c != 0.0),
        BOp::Or => b(a != 0.0 || c != 0.0),
    })
}

pub(super) fn zip2(a: Val, c: Val, f: impl Fn(f64, f64) -> CmdResult<f64>) -> CmdResult<Val> {
    Ok(match (a, c) {
        (Val::S(x), Val::S(y)) => Val::S(f(x, y)?),
        (Val::A(x), Val::S(y)) => Val::A(x.into_iter().map(|x| f(x, y)).collect::<CmdResult<_>>()?),
        (Val::S(x), Val::A(y)) => Val::A(y.into_iter().map(|y| f(x, y)).collect::<CmdResult<_>>()?),
        (Val::A(x), Val::A(y)) => {
            if x.len() != y.len() {
                return Err(err("Inconsistent lengths in vector-style variable formula"));
            }
            Val::A(
                x.into_iter()
                    .zip(y)
                    .map(|(x, y)| f(x, y))
                    .collect::<CmdResult<_>>()?,
            )
        }
    })
}

fn merge_len(a: usize, b: usize) -> CmdResult<usize> {
    if a > 0 && b > 0 && a != b {
        return Err(err("Inconsistent lengths in vector-style variable"));
    }
    Ok(a.max(b))
}

pub(super) fn map1(a: Val, f: impl Fn(f64) -> CmdResult<f64>) -> CmdResult<Val> {
    Ok(match a {
        Val::S(x) => Val::S(f(x)?),
        Val::A(x) => Val::A(x.into_iter().map(f).collect::<CmdResult<_>>()?),
    })
}

pub(super) fn scalar(v: Val, what: &str) -> CmdResult<f64> {
    match v {
        Val::S(x) => Ok(x),
        Val::A(_) => Err(err(&format!(
            "{what} argument must be a scalar in this variable formula"
        ))),
    }
}

/// Whether evaluating `e` in an atom-style formula draws random numbers: a random() or
/// normal() in it, or in an atom-style variable it references (LAMMPS builds those into the
/// same tree). Marks every such node (by address) in `marked`.
fn mark_random(
    e: &Expr,
    vars: &mut dyn VarScope,
    marked: &mut HashSet<usize>,
    visiting: &mut HashSet<String>,
) -> bool {
    // operator chains in a loop (as eval_chain): the leaf, then right operands bottom up
    let spine = left_spine(e, |_| true);
    let leaf = spine.last().map_or(e, |n| first_child(n));
    let mut any = mark_leaf(leaf, vars, marked, visiting);
    for node in spine.iter().rev() {
        if let Expr::Bin(_, _, c) = node {
            let y = mark_random(c, vars, marked, visiting);
            any = any || y;
        }
        if any {
            marked.insert(key(node));
        }
    }
    any
}

fn mark_leaf(
    e: &Expr,
    vars: &mut dyn VarScope,
    marked: &mut HashSet<usize>,
    visiting: &mut HashSet<String>,
) -> bool {
    let mut any = false;
    match e {
        Expr::Math(name, args) => {
            for a in args {
                any |= mark_random(a, vars, marked, visiting);
            }
            any |= name == "random" || name == "normal";
        }
        Expr::Ref('v', name, None)
            if vars.style(name) == Some(VarStyle::Atom) && visiting.insert(name.clone()) =>
        {
            if let Ok((_, ast)) = vars.ast(name) {
                any = mark_random(&ast, vars, marked, visiting);
            }
            visiting.remove(name);
        }
        _ => {}
    }
    if any {
        marked.insert(key(e));
    }
    any
}

/// The operator nodes from `e` down its chain of first operands while `take` accepts them
/// (`e` itself first); empty when `e` is no operator node.
fn left_spine(e: &Expr, take: impl Fn(&Expr) -> bool) -> Vec<&Expr> {
    let mut spine = Vec::new();
    let mut cur = e;
    while matches!(cur, Expr::Unary(..) | Expr::Bin(..)) && take(cur) {
        spine.push(cur);
        cur = first_child(cur);
    }
    spine
}

fn first_child(e: &Expr) -> &Expr {
    match e {
        Expr::Unary(_, a) | Expr::Bin(_, a, _) => a,
        _ => e,
    }
}

fn key(e: &Expr) -> usize {
    e as *const Expr as usize
}

/// Whether an atom-style formula draws random numbers (see `mark_random`).
pub fn draws_random(e: &Expr, vars: &mut dyn VarScope) -> bool {
    mark_random(e, vars, &mut HashSet::new(), &mut HashSet::new())
}

/// State of one atom-by-atom evaluation: nodes that draw, and the values of the others
/// (evaluated once for all atoms, by node address).
#[derive(Default)]
struct PerAtom {
    marked: HashSet<usize>,
    cache: HashMap<usize, Val>,
}

impl Cx<'_> {
    /// Atom-style formula with random()/normal(), LAMMPS's way (Variable::compute_atom with a
    /// parse tree): the tree is collapsed first, which creates the atom-style generator from
    /// the first random()/normal() it meets, then evaluated for each selected atom in index
    /// order (eval_tree), each random()/normal() node drawing once per atom.
    pub fn eval_per_atom(
        &mut self,
        ast: &Expr,
        n: usize,
        sel: Option<&[bool]>,
    ) -> CmdResult<Vec<f64>> {
        let mut pa = PerAtom::default();
        mark_random(ast, self.vars, &mut pa.marked, &mut HashSet::new());
        self.preseed(ast, &pa)?;
        let mut out = vec![0.0; n];
        for (i, o) in out.iter_mut().enumerate() {
            if sel.is_none_or(|s| s.get(i).copied().unwrap_or(false)) {
                *o = self.eval_at(ast, i, &mut pa)?;
            }
        }
        Ok(out)
    }

    /// collapse_tree's side effect: the first random()/normal() met (arguments before the
    /// function itself) creates the atom-style generator from its seed argument.
    fn preseed(&mut self, e: &Expr, pa: &PerAtom) -> CmdResult {
        // marked operator chains in a loop: the leaf, then right operands bottom up
        let spine = left_spine(e, |n| pa.marked.contains(&key(n)));
        let leaf = spine.last().map_or(e, |n| first_child(n));
        self.preseed_leaf(leaf, pa)?;
        for node in spine.iter().rev() {
            if let Expr::Bin(_, _, c) = node {
                self.preseed(c, pa)?;
            }
        }
        Ok(())
    }

    fn preseed_leaf(&mut self, e: &Expr, pa: &PerAtom) -> CmdResult {
        if !pa.marked.contains(&key(e)) {
            return Ok(());
        }
        match e {
            Expr::Math(name, args) => {
                for a in args {
                    self.preseed(a, pa)?;
                }
                if (name == "random" || name == "normal") && !self.vars.atom_rng_seeded() {
                    if args.len() != 3 {
                        return Err(invalid_math(name));
                    }
                    // a seed that is not one value collapses to 0: invalid
                    let seed = match self.eval(&args[2])? {
                        Val::S(x) => x,
                        Val::A(_) => 0.0,
                    };
                    self.vars.seed_atom(seed).map_err(|e| rng_err(name, e))?;
                }
                Ok(())
            }
            Expr::Ref('v', name, None) => {
                let (_, ast) = self.vars.ast(name)?;
                self.preseed(&ast, pa)
            }
            _ => Ok(()),
        }
    }

    /// Value of `e` for atom `i` (eval_tree's order: both operands left to right, except that
    /// /, % and ^ evaluate their right operand first, && and || stop early, ternary evaluates
    /// only the chosen branch).
    fn eval_at(&mut self, e: &Expr, i: usize, pa: &mut PerAtom) -> CmdResult<f64> {
        // chains of drawing nodes whose operands go left to right, in a loop
        let plain = |n: &Expr| match n {
            Expr::Bin(op, ..) => !matches!(
                op,
                BOp::Div | BOp::Mod | BOp::Pow | BOp::And | BOp::Or | BOp::Cmp(Cmp::Xor)
            ),
            _ => true,
        };
        let spine = left_spine(e, |n| pa.marked.contains(&key(n)) && plain(n));
        let leaf = spine.last().map_or(e, |n| first_child(n));
        let mut v = self.eval_at_node(leaf, i, pa)?;
        for node in spine.iter().rev() {
            v = match node {
                Expr::Unary(UOp::Neg, _) => -v,
                Expr::Unary(UOp::Not, _) => b(v == 0.0),
                Expr::Bin(op, _, c) => {
                    let y = self.eval_at(c, i, pa)?;
                    apply_bin(*op, v, y)?
                }
                _ => v,
            };
        }
        Ok(v)
    }

    fn eval_at_node(&mut self, e: &Expr, i: usize, pa: &mut PerAtom) -> CmdResult<f64> {
        let k = key(e);
        if !pa.marked.contains(&k) {
            if let std::collections::hash_map::Entry::Vacant(slot) = pa.cache.entry(k) {
                slot.insert(self.eval(e)?);
            }
            return Ok(match &pa.cache[&k] {
                Val::S(x) => *x,
                Val::A(a) => a.get(i).copied().unwrap_or(0.0),
            });
        }
        match e {
            Expr::Unary(UOp::Neg, a) => Ok(-self.eval_at(a, i, pa)?),
            Expr::Unary(UOp::Not, a) => Ok(b(self.eval_at(a, i, pa)? == 0.0)),
            Expr::Bin(op, a, c) => match op {
                BOp::Div | BOp::Mod | BOp::Pow => {
                    let y = self.eval_at(c, i, pa)?;
                    let x = self.eval_at(a, i, pa)?;
                    apply_bin(*op, x, y)
                }
                BOp::And => {
                    let x = self.eval_at(a, i, pa)? != 0.0;
                    Ok(b(x && self.eval_at(c, i, pa)? != 0.0))
                }
                BOp::Or => {
                    let x = self.eval_at(a, i, pa)? != 0.0;
                    Ok(b(x || self.eval_at(c, i, pa)? != 0.0))
                }
                BOp::Cmp(Cmp::Xor) => {
                    // (first == 0 && second != 0) || (first != 0 && second == 0), each operand
                    // evaluated afresh
                    let one = self.eval_at(a, i, pa)? == 0.0 && self.eval_at(c, i, pa)? != 0.0;
                    let two =
                        one || (self.eval_at(a, i, pa)? != 0.0 && self.eval_at(c, i, pa)? == 0.0);
                    Ok(b(two))
                }
                _ => {
                    let x = self.eval_at(a, i, pa)?;
                    let y = self.eval_at(c, i, pa)?;
                    apply_bin(*op, x, y)
                }
            },
            Expr::Math(name, args) => match name.as_str() {
                "random" | "normal" => {
                    if args.len() != 3 {
                        return Err(invalid_math(name));
                    }
                    let normal = name == "normal";
                    let lo = self.eval_at(&args[0], i, pa)?;
                    let hi = self.eval_at(&args[1], i, pa)?;
                    if normal && hi < 0.0 {
                        return Err(invalid_math(name));
                    }
                    if !self.vars.atom_rng_seeded() {
                        let seed = self.eval_at(&args[2], i, pa)?;
                        self.vars.seed_atom(seed).map_err(|e| rng_err(name, e))?;
                    }
                    self.vars.draw_atom(normal, lo, hi)
                }
                "ternary" => {
                    if args.len() != 3 {
                        return Err(invalid_math(name));
                    }
                    if self.eval_at(&args[0], i, pa)? != 0.0 {
                        self.eval_at(&args[1], i, pa)
                    } else {
                        self.eval_at(&args[2], i, pa)
                    }
                }
                _ => {
                    let mut vals = Vec::with_capacity(args.len());
                    for a in args {
                        vals.push(Expr::Num(self.eval_at(a, i, pa)?));
                    }
                    scalar(self.math(name, &vals)?, name)
                }
            },
            Expr::Ref('v', name, None) => {
                let (_, ast) = self.vars.ast(name)?;
                self.eval_at(&ast, i, pa)
            }
            _ => match self.eval(e)? {
                Val::S(x) => Ok(x),
                Val::A(a) => Ok(a.get(i).copied().unwrap_or(0.0)),
            },
        }
    }

    /// Operators along the left spine (`a+b+c+…`, `- - -x`) in a loop: a 100,000-term sum
    /// is a tree 100,000 deep. Same order as the recursion: the leftmost operand, then each
    /// right operand bottom up.
    fn eval_chain(&mut self, e: &Expr) -> CmdResult<Val> {
        let spine = left_spine(e, |_| true);
        let leaf = spine.last().map_or(e, |n| first_child(n));
        let mut v = self.eval(leaf)?;
        for node in spine.iter().rev() {
            v = match node {
                Expr::Unary(UOp::Neg, _) => map1(v, |x| Ok(-x))?,
                Expr::Unary(UOp::Not, _) => map1(v, |x| Ok(b(x == 0.0)))?,
                Expr::Bin(op, _, c) => {
                    let c = self.eval(c)?;
                    zip2(v, c, |x, y| apply_bin(*op, x, y))?
                }
                _ => v,
            };
        }
        Ok(v)
    }

    /// LAMMPS `size_tree_vector` of a vector-style formula: the common length of its vector
    /// operands (0: none); two that differ are "Inconsistent lengths". Only vector-style
    /// variables (kept for the step) and global computes and fixes are evaluated for it;
    /// nothing draws.
    pub fn vector_len(&mut self, e: &Expr) -> CmdResult<usize> {
        let spine = left_spine(e, |_| true);
        let leaf = spine.last().map_or(e, |n| first_child(n));
        let mut n = self.leaf_len(leaf)?;
        for node in spine.iter().rev() {
            if let Expr::Bin(_, _, c) = node {
                n = merge_len(n, self.vector_len(c)?)?;
            }
        }
        Ok(n)
    }

    fn leaf_len(&mut self, e: &Expr) -> CmdResult<usize> {
        match e {
            Expr::Math(_, args) => {
                let mut n = 0;
                for a in args {
                    n = merge_len(n, self.vector_len(a)?)?;
                }
                Ok(n)
            }
            Expr::Ref('v', name, None) if self.vars.style(name) == Some(VarStyle::Vector) => {
                Ok(self.vars.compute_vector(name, self.env)?.len())
            }
            Expr::Ref('c' | 'f', _, None) => Ok(match self.eval(e)? {
                Val::A(v) => v.len(),
                Val::S(_) => 0,
            }),
            _ => Ok(0),
        }
    }

    pub fn eval(&mut self, e: &Expr) -> CmdResult<Val> {
        match e {
            Expr::Num(v) => Ok(Val::S(*v)),
            Expr::Unary(..) | Expr::Bin(..) => self.eval_chain(e),
            Expr::Math(name, args) => self.math(name, args),
            Expr::Call(name, args) => self.call(name, args),
            Expr::Ref(k, id, idx) => self.reference(*k, id, *idx),
            Expr::Ref2(k, id, i, j) => self.reference2(*k, id, *i, *j),
            Expr::AtomVal(name, id) => {
                if !self.env.box_exists() {
                    return Err(err(BOX_ERR));
                }
                match self.env.atom_by_id(name, *id) {
                    Some(r) => Ok(Val::S(r?)),
                    None => Err(CmdError::at(
                        format!("Invalid atom vector '{name}' in variable formula"),
                        name.as_str(),
                    )),
                }
            }
            Expr::Word(w) => self.word(w),
        }
    }

    /// A bare word: a constant, else (box needed from here on, as LAMMPS checks it first) an
    /// atom vector or a thermo keyword.
    fn word(&mut self, w: &str) -> CmdResult<Val> {
        if ATOM_VECTORS.contains(&w) {
            if !self.env.box_exists() {
                return Err(CmdError::at(BOX_ERR, w));
            }
            if self.mode != Mode::Atom {
                return Err(
                    CmdError::at("Atom vector in equal-style variable formula", w).hint(format!(
                        "use {w}[ID] for one atom, or an atom-style variable"
                    )),
                );
            }
            return match self.env.atom_vector(w) {
                Some(r) => Ok(Val::A(r?)),
                None => Err(CmdError::at(
                    format!("Invalid atom vector '{w}' in variable formula"),
                    w,
                )),
            };
        }
        let c = match w {
            "PI" => Some(std::f64::consts::PI),
            "version" => Some(20250722.0),
            "yes" | "on" | "true" => Some(1.0),
            "no" | "off" | "false" => Some(0.0),
            _ => None,
        };
        if let Some(c) = c {
            return Ok(Val::S(c));
        }
        if self.mode == Mode::Atom {
            if let Some(r) = self.env.atom_vector(w) {
                return Ok(Val::A(r?));
            }
        }
        if !self.env.box_exists() {
            return Err(CmdError::at(BOX_ERR, w));
        }
        match self.env.thermo_keyword(w) {
            Some(r) => Ok(Val::S(r?)),
            None => Err(CmdError::at(
                format!("Invalid thermo keyword '{w}' in variable formula"),
                w,
            )),
        }
    }
}

/// Evaluate an equal-style formula text.
pub fn eval_formula(f: &str, vars: &mut dyn VarScope, env: &mut dyn EvalEnv) -> CmdResult<f64> {
    let ast = parse(f)?;
    match (Cx {
        vars,
        env,
        mode: Mode::Equal,
    })
    .eval(&ast)?
    {
        Val::S(x) => Ok(x),
        Val::A(_) => Err(CmdError::new("Formula gave per-atom values")),
    }
}
