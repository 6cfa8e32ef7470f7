//! Equal-, atom- and vector-style formulas: a nom 8 parser to an AST, and an evaluator over
//! `&mut dyn EvalEnv` with LAMMPS's semantics (unary operators bind tightest, every binary
//! operator is left-associative including `^`, booleans are 1.0/0.0, LAMMPS's error texts).

use super::variables::{VarStyle, Variables};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::format::fmt_g;
use nom::branch::alt;
use nom::bytes::complete::{tag, take_while, take_while1};
use nom::character::complete::{char as nchar, multispace0, satisfy};
use nom::combinator::{opt, recognize};
use nom::sequence::pair;
use nom::{IResult, Parser};
use std::collections::{HashMap, HashSet};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BOp {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
    Xor,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UOp {
    Neg,
    Not,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Num(f64),
    Unary(UOp, Box<Expr>),
    Bin(BOp, Box<Expr>, Box<Expr>),
    /// A math function with its arguments parsed as formulas.
    Math(String, Vec<Expr>),
    /// A group, special or feature function with its raw (trimmed) arguments.
    Call(String, Vec<String>),
    /// `c_ID`, `f_ID`, `v_name` (kind `c`, `f`, `v`) with an optional 1-based `[i]`.
    Ref(char, String, Option<usize>),
    /// `x[ID]`-style value of one atom.
    AtomVal(String, i64),
    /// Constant, thermo keyword or per-atom keyword.
    Word(String),
}

pub const MATH_FUNCS: &[&str] = &[
    "sqrt",
    "exp",
    "ln",
    "log",
    "abs",
    "sign",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "random",
    "normal",
    "ceil",
    "floor",
    "round",
    "ternary",
    "ramp",
    "stagger",
    "logfreq",
    "logfreq2",
    "logfreq3",
    "stride",
    "stride2",
    "vdisplace",
    "swiggle",
    "cwiggle",
];
pub const GROUP_FUNCS: &[&str] = &[
    "count", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom", "torque",
    "inertia", "omega",
];
pub const SPECIAL_FUNCS: &[&str] = &[
    "sum", "min", "max", "ave", "trap", "slope", "gmask", "rmask", "grmask", "next",
];
pub const FEATURE_FUNCS: &[&str] = &[
    "is_active",
    "is_defined",
    "is_available",
    "extract_setting",
    "is_file",
    "is_os",
];
/// Per-atom keywords of atom-style formulas (and `x[ID]` values).
pub const ATOM_VECTORS: &[&str] = &[
    "id", "mass", "type", "mol", "radius", "q", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz",
];

type PRes<'a, T> = IResult<&'a str, T>;

/// Parse a whole formula.
pub fn parse(text: &str) -> CmdResult<Expr> {
    match expr(text) {
        Ok((rest, e)) => {
            let rest = rest.trim_start();
            if rest.is_empty() {
                Ok(e)
            } else {
                Err(syntax_error(rest))
            }
        }
        Err(nom::Err::Failure(e)) | Err(nom::Err::Error(e)) => Err(syntax_error(e.input)),
        Err(nom::Err::Incomplete(_)) => Err(syntax_error("")),
    }
}

fn syntax_error(at: &str) -> CmdError {
    let mut e = CmdError::new("Invalid syntax in variable formula");
    let at = at.trim();
    if !at.is_empty() {
        let shown: String = at.chars().take(20).collect();
        e = e.hint(format!("could not parse from '{shown}'"));
    }
    e
}

fn expr(i: &str) -> PRes<'_, Expr> {
    level(i, &[("||", BOp::Or), ("|^", BOp::Xor)], and_expr)
}
fn and_expr(i: &str) -> PRes<'_, Expr> {
    level(i, &[("&&", BOp::And)], eq_expr)
}
fn eq_expr(i: &str) -> PRes<'_, Expr> {
    level(i, &[("==", BOp::Eq), ("!=", BOp::Ne)], cmp_expr)
}
fn cmp_expr(i: &str) -> PRes<'_, Expr> {
    level(
        i,
        &[
            ("<=", BOp::Le),
            (">=", BOp::Ge),
            ("<", BOp::Lt),
            (">", BOp::Gt),
        ],
        add_expr,
    )
}
fn add_expr(i: &str) -> PRes<'_, Expr> {
    level(i, &[("+", BOp::Add), ("-", BOp::Sub)], mul_expr)
}
fn mul_expr(i: &str) -> PRes<'_, Expr> {
    level(
        i,
        &[("*", BOp::Mul), ("/", BOp::Div), ("%", BOp::Mod)],
        pow_expr,
    )
}
fn pow_expr(i: &str) -> PRes<'_, Expr> {
    level(i, &[("^", BOp::Pow)], unary)
}

/// One left-associative precedence level.
fn level<'a>(
    i: &'a str,
    ops: &[(&'static str, BOp)],
    next: fn(&'a str) -> PRes<'a, Expr>,
) -> PRes<'a, Expr> {
    let (mut i, mut lhs) = next(i)?;
    loop {
        let (j, _) = multispace0(i)?;
        let Some((t, op)) = ops.iter().find(|(t, _)| j.starts_with(t)) else {
            return Ok((i, lhs));
        };
        let (j, rhs) = match next(&j[t.len()..]) {
            Ok(r) => r,
            Err(nom::Err::Error(e)) => return Err(nom::Err::Failure(e)),
            Err(e) => return Err(e),
        };
        lhs = Expr::Bin(*op, Box::new(lhs), Box::new(rhs));
        i = j;
    }
}

fn unary(i: &str) -> PRes<'_, Expr> {
    let (i, _) = multispace0(i)?;
    // `!` must not be the start of `!=`
    if let Some(r) = i.strip_prefix('-') {
        let (r, e) = unary(r)?;
        return Ok((r, Expr::Unary(UOp::Neg, Box::new(e))));
    }
    if i.starts_with('!') && !i.starts_with("!=") {
        let (r, e) = unary(&i[1..])?;
        return Ok((r, Expr::Unary(UOp::Not, Box::new(e))));
    }
    primary(i)
}

fn primary(i: &str) -> PRes<'_, Expr> {
    let (i, _) = multispace0(i)?;
    alt((number, paren, word)).parse(i)
}

fn paren(i: &str) -> PRes<'_, Expr> {
    let (i, _) = nchar('(').parse(i)?;
    let (i, e) = expr(i)?;
    let (i, _) = multispace0(i)?;
    let (i, _) = nchar(')').parse(i)?;
    Ok((i, e))
}

/// LAMMPS number: digits and dots, then an optional exponent; value = atof of that text.
fn number(i: &str) -> PRes<'_, Expr> {
    let (i, text) = recognize(pair(
        take_while1(|c: char| c.is_ascii_digit() || c == '.'),
        opt(pair(
            alt((tag("e"), tag("E"))),
            pair(
                opt(alt((tag("+"), tag("-")))),
                take_while(|c: char| c.is_ascii_digit()),
            ),
        )),
    ))
    .parse(i)?;
    Ok((i, Expr::Num(atof(text))))
}

/// C `atof`: the value of the longest numeric prefix, 0 if none.
pub fn atof(s: &str) -> f64 {
    let s = s.trim_start();
    let b = s.as_bytes();
    let mut best = 0.0;
    // try successively shorter prefixes; inputs are short
    let mut end = 0;
    let mut seen_digit = false;
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
        seen_digit = true;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
            seen_digit = true;
        }
    }
    if seen_digit {
        end = i;
        if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
            let mut j = i + 1;
            if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                j += 1;
            }
            let ds = j;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            if j > ds {
                end = j;
            }
        }
    }
    if end > 0 {
        if let Ok(v) = s[..end].parse::<f64>() {
            best = v;
        } else if let Ok(v) = format!("{}0", &s[..end]).parse::<f64>() {
            best = v;
        }
    }
    best
}

/// Whether a whole string is a number (LAMMPS `utils::is_double`).
pub fn is_double(s: &str) -> bool {
    let s = s.trim();
    if s.is_empty() {
        return false;
    }
    let lower = s.to_ascii_lowercase();
    if lower.contains("inf") || lower.contains("nan") || lower.contains('x') {
        return false;
    }
    s.parse::<f64>().is_ok()
}

fn ident(i: &str) -> PRes<'_, &str> {
    recognize(pair(
        satisfy(|c| c.is_ascii_alphabetic()),
        take_while(|c: char| c.is_ascii_alphanumeric() || c == '_'),
    ))
    .parse(i)
}

fn bracket_int(i: &str) -> PRes<'_, i64> {
    let (i, _) = nchar('[').parse(i)?;
    let (i, sign) = opt(nchar('-')).parse(i)?;
    let (i, d) = take_while1(|c: char| c.is_ascii_digit()).parse(i)?;
    let (i, _) = nchar(']').parse(i)?;
    let v: i64 = d.parse().unwrap_or(i64::MAX);
    Ok((i, if sign.is_some() { -v } else { v }))
}

fn word(i: &str) -> PRes<'_, Expr> {
    let (rest, name) = ident(i)?;
    for (p, k) in [("c_", 'c'), ("f_", 'f'), ("v_", 'v')] {
        if let Some(id) = name.strip_prefix(p) {
            if id.is_empty() {
                return Err(nom::Err::Failure(nom::error::Error::new(
                    i,
                    nom::error::ErrorKind::Verify,
                )));
            }
            if rest.starts_with('[') {
                let (r, n) = bracket_int(rest).map_err(to_failure)?;
                if n < 1 {
                    return Err(nom::Err::Failure(nom::error::Error::new(
                        rest,
                        nom::error::ErrorKind::Verify,
                    )));
                }
                return Ok((r, Expr::Ref(k, id.to_string(), Some(n as usize))));
            }
            return Ok((rest, Expr::Ref(k, id.to_string(), None)));
        }
    }
    if rest.starts_with('(') {
        let (r, args) = call_args(rest)?;
        if MATH_FUNCS.contains(&name) {
            let mut parsed = Vec::with_capacity(args.len());
            for a in &args {
                match expr(a) {
                    Ok((tail, e)) if tail.trim().is_empty() => parsed.push(e),
                    _ => {
                        return Err(nom::Err::Failure(nom::error::Error::new(
                            rest,
                            nom::error::ErrorKind::Verify,
                        )))
                    }
                }
            }
            return Ok((r, Expr::Math(name.to_string(), parsed)));
        }
        return Ok((r, Expr::Call(name.to_string(), args)));
    }
    if rest.starts_with('[') {
        let (r, n) = bracket_int(rest).map_err(to_failure)?;
        return Ok((r, Expr::AtomVal(name.to_string(), n)));
    }
    Ok((rest, Expr::Word(name.to_string())))
}

fn to_failure(e: nom::Err<nom::error::Error<&str>>) -> nom::Err<nom::error::Error<&str>> {
    match e {
        nom::Err::Error(x) => nom::Err::Failure(x),
        o => o,
    }
}

/// `(a, b(c,d), e)` → raw args split at top-level commas.
fn call_args(i: &str) -> PRes<'_, Vec<String>> {
    let b = i.as_bytes();
    let mut depth = 0usize;
    let mut args = Vec::new();
    let mut start = 1;
    for (k, &c) in b.iter().enumerate() {
        match c {
            b'(' => depth += 1,
            b')' => {
                depth -= 1;
                if depth == 0 {
                    let last = i[start..k].trim();
                    if !(args.is_empty() && last.is_empty()) {
                        args.push(last.to_string());
                    }
                    return Ok((&i[k + 1..], args));
                }
            }
            b',' if depth == 1 => {
                args.push(i[start..k].trim().to_string());
                start = k + 1;
            }
            _ => {}
        }
    }
    Err(nom::Err::Failure(nom::error::Error::new(
        i,
        nom::error::ErrorKind::Char,
    )))
}

// ---------------------------------------------------------------------------------------
// evaluation

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Equal,
    Atom,
    Vector,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    S(f64),
    /// Per-atom values (atom mode) or vector elements (vector mode).
    A(Vec<f64>),
}

pub struct Cx<'a> {
    pub vars: &'a mut Variables,
    pub env: &'a mut dyn EvalEnv,
    pub mode: Mode,
}

fn err(msg: &str) -> CmdError {
    CmdError::new(msg)
}
fn invalid_math(name: &str) -> CmdError {
    CmdError::at("Invalid math function in variable formula", name).hint(format!(
        "check the number and values of the arguments of {name}()"
    ))
}
/// A generator error (bad seed) pointing at the function.
fn rng_err(name: &str, e: CmdError) -> CmdError {
    if e.msg.starts_with("Invalid math function") {
        invalid_math(name)
    } else {
        CmdError::at(e.msg, name)
    }
}
const BOX_ERR: &str = "Variable evaluation before simulation box is defined";
const MAXBIGINT: f64 = i64::MAX as f64;

fn b(x: bool) -> f64 {
    if x {
        1.0
    } else {
        0.0
    }
}

fn apply_bin(op: BOp, a: f64, c: f64) -> CmdResult<f64> {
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
        BOp::Lt => b(a < c),
        BOp::Le => b(a <= c),
        BOp::Gt => b(a > c),
        BOp::Ge => b(a >= c),
        BOp::Eq => b(a == c),
        BOp::Ne => b(a != c),
        BOp::And => b(a != 0.0 && c != 0.0),
        BOp::Or => b(a != 0.0 || c != 0.0),
        BOp::Xor => b((a == 0.0) != (c == 0.0)),
    })
}

fn zip2(a: Val, c: Val, f: impl Fn(f64, f64) -> CmdResult<f64>) -> CmdResult<Val> {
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

fn map1(a: Val, f: impl Fn(f64) -> CmdResult<f64>) -> CmdResult<Val> {
    Ok(match a {
        Val::S(x) => Val::S(f(x)?),
        Val::A(x) => Val::A(x.into_iter().map(f).collect::<CmdResult<_>>()?),
    })
}

fn scalar(v: Val, what: &str) -> CmdResult<f64> {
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
    vars: &mut Variables,
    marked: &mut HashSet<usize>,
    visiting: &mut HashSet<String>,
) -> bool {
    let mut any = false;
    match e {
        Expr::Unary(_, a) => any = mark_random(a, vars, marked, visiting),
        Expr::Bin(_, a, c) => {
            let x = mark_random(a, vars, marked, visiting);
            let y = mark_random(c, vars, marked, visiting);
            any = x || y;
        }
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

fn key(e: &Expr) -> usize {
    e as *const Expr as usize
}

/// Whether an atom-style formula draws random numbers (see `mark_random`).
pub fn draws_random(e: &Expr, vars: &mut Variables) -> bool {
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
        if !pa.marked.contains(&key(e)) {
            return Ok(());
        }
        match e {
            Expr::Unary(_, a) => self.preseed(a, pa),
            Expr::Bin(_, a, c) => {
                self.preseed(a, pa)?;
                self.preseed(c, pa)
            }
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
                BOp::Xor => {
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

    fn timestep(&mut self) -> f64 {
        match self.env.thermo_keyword("step") {
            Some(Ok(v)) => v,
            _ => 0.0,
        }
    }

    fn run_span(&mut self, name: &str) -> CmdResult<(f64, f64, f64)> {
        let begin = self.env.extract_setting("run_beginstep");
        let end = self.env.extract_setting("run_endstep");
        match (begin, end) {
            (Some(b0), Some(e0)) => Ok((b0, e0, self.timestep())),
            _ => Err(CmdError::at(
                format!("Cannot use {name} in variable formula between runs"),
                name,
            )),
        }
    }

    fn dt(&mut self) -> f64 {
        match self.env.thermo_keyword("dt") {
            Some(Ok(v)) => v,
            _ => 0.0,
        }
    }

    pub fn eval(&mut self, e: &Expr) -> CmdResult<Val> {
        match e {
            Expr::Num(v) => Ok(Val::S(*v)),
            Expr::Unary(UOp::Neg, a) => {
                let a = self.eval(a)?;
                map1(a, |x| Ok(-x))
            }
            Expr::Unary(UOp::Not, a) => {
                let a = self.eval(a)?;
                map1(a, |x| Ok(b(x == 0.0)))
            }
            Expr::Bin(op, a, c) => {
                let a = self.eval(a)?;
                let c = self.eval(c)?;
                zip2(a, c, |x, y| apply_bin(*op, x, y))
            }
            Expr::Math(name, args) => self.math(name, args),
            Expr::Call(name, args) => self.call(name, args),
            Expr::Ref(k, id, idx) => self.reference(*k, id, *idx),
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

    fn word(&mut self, w: &str) -> CmdResult<Val> {
        if ATOM_VECTORS.contains(&w) {
            if self.mode != Mode::Atom {
                return Err(
                    CmdError::at("Atom vector in equal-style variable formula", w).hint(format!(
                        "use {w}[ID] for one atom, or an atom-style variable"
                    )),
                );
            }
            if !self.env.box_exists() {
                return Err(err(BOX_ERR));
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

    fn reference(&mut self, k: char, id: &str, idx: Option<usize>) -> CmdResult<Val> {
        match k {
            'v' => self.var_ref(id, idx),
            _ => {
                if !self.env.box_exists() {
                    return Err(CmdError::at(BOX_ERR, format!("{k}_{id}")));
                }
                let peratom = if k == 'c' {
                    self.env.compute_is_peratom(id)
                } else {
                    self.env.fix_is_peratom(id)
                };
                if peratom == Some(true) {
                    if self.mode != Mode::Atom {
                        let what = if k == 'c' { "compute" } else { "fix" };
                        return Err(CmdError::at(
                            format!("Mismatched {what} in variable formula"),
                            format!("{k}_{id}"),
                        )
                        .hint(format!(
                            "{k}_{id} is per-atom: use it in an atom-style variable, or reduce it with compute reduce"
                        )));
                    }
                    let v = if k == 'c' {
                        self.env.compute_peratom(id, idx)?
                    } else {
                        self.env.fix_peratom(id, idx)?
                    };
                    return Ok(Val::A(v));
                }
                let v = if k == 'c' {
                    self.env.compute_global(id, idx)?
                } else {
                    self.env.fix_global(id, idx)?
                };
                Ok(Val::S(v))
            }
        }
    }

    fn var_ref(&mut self, name: &str, idx: Option<usize>) -> CmdResult<Val> {
        let Some(style) = self.vars.style(name) else {
            return Err(CmdError::at(
                format!("Invalid variable reference v_{name} in variable formula"),
                format!("v_{name}"),
            ));
        };
        match (style, idx) {
            (VarStyle::Internal, None) => Ok(Val::S(self.vars.compute_equal(name, self.env)?)),
            (VarStyle::Atom, None) => {
                if self.mode != Mode::Atom {
                    return Err(CmdError::at(
                        "Atom-style variable in equal-style variable formula",
                        format!("v_{name}"),
                    ));
                }
                Ok(Val::A(self.vars.compute_atom(name, self.env)?))
            }
            (VarStyle::Atom, Some(i)) => {
                let v = self.vars.compute_atom(name, self.env)?;
                // v_name[i] of an atom-style variable: value of atom with ID i
                let ids = match self.env.atom_vector("id") {
                    Some(r) => r?,
                    None => (1..=v.len()).map(|k| k as f64).collect(),
                };
                match ids.iter().position(|&x| x == i as f64) {
                    Some(p) => Ok(Val::S(v[p])),
                    None => Err(err(&format!(
                        "Variable atom ID {i} is out of range or does not exist"
                    ))),
                }
            }
            (VarStyle::Vector, None) => {
                if self.mode != Mode::Vector {
                    return Err(CmdError::at(
                        "Vector-style variable in equal-style variable formula",
                        format!("v_{name}"),
                    ));
                }
                Ok(Val::A(self.vars.compute_vector(name, self.env)?))
            }
            (VarStyle::Vector, Some(i)) => {
                let v = self.vars.compute_vector(name, self.env)?;
                match v.get(i - 1) {
                    Some(x) => Ok(Val::S(*x)),
                    None => Err(err(&format!(
                        "Variable vector v_{name} index {i} is out of range"
                    ))),
                }
            }
            (_, Some(_)) => Err(CmdError::at(
                format!("Mismatched variable in variable formula: v_{name} is not a vector"),
                format!("v_{name}"),
            )),
            (_, None) => {
                // Nested references are retrieved as their string and parsed back: this is
                // where LAMMPS's %.15g rounding of equal-style values comes from.
                let s = self.vars.string_value(name, self.env)?;
                if is_double(&s) {
                    Ok(Val::S(atof(&s)))
                } else {
                    Err(CmdError::at(
                        format!("Variable {name}: Non-numeric variable value in variable formula"),
                        format!("v_{name}"),
                    )
                    .hint(format!("its value is '{s}'")))
                }
            }
        }
    }

    fn args_s(&mut self, name: &str, args: &[Expr], n: usize) -> CmdResult<Vec<Val>> {
        if args.len() != n {
            return Err(invalid_math(name));
        }
        args.iter().map(|a| self.eval(a)).collect()
    }

    fn math(&mut self, name: &str, args: &[Expr]) -> CmdResult<Val> {
        let one = |cx: &mut Self, f: fn(f64) -> CmdResult<f64>| -> CmdResult<Val> {
            let v = cx.args_s(name, args, 1)?;
            let v = v.into_iter().next().unwrap_or(Val::S(0.0));
            map1(v, f)
        };
        match name {
            "sqrt" => one(self, |x| {
                if x < 0.0 {
                    Err(err("Sqrt of negative value in variable formula"))
                } else {
                    Ok(x.sqrt())
                }
            }),
            "exp" => one(self, |x| Ok(x.exp())),
            "ln" => one(self, |x| {
                if x <= 0.0 {
                    Err(err("Log of zero/negative value in variable formula"))
                } else {
                    Ok(x.ln())
                }
            }),
            "log" => one(self, |x| {
                if x <= 0.0 {
                    Err(err("Log of zero/negative value in variable formula"))
                } else {
                    Ok(x.log10())
                }
            }),
            "abs" => one(self, |x| Ok(x.abs())),
            "sign" => one(self, |x| Ok(if x >= 0.0 { 1.0 } else { -1.0 })),
            "sin" => one(self, |x| Ok(x.sin())),
            "cos" => one(self, |x| Ok(x.cos())),
            "tan" => one(self, |x| Ok(x.tan())),
            "asin" => one(self, |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err(err("Arcsin of invalid value in variable formula"))
                } else {
                    Ok(x.asin())
                }
            }),
            "acos" => one(self, |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err(err("Arccos of invalid value in variable formula"))
                } else {
                    Ok(x.acos())
                }
            }),
            "atan" => one(self, |x| Ok(x.atan())),
            "ceil" => one(self, |x| Ok(x.ceil())),
            "floor" => one(self, |x| Ok(x.floor())),
            // LAMMPS rounds half up: round(2.5) = 3, round(-2.5) = -2
            "round" => one(self, |x| Ok((x + 0.5).floor() + 0.0)),
            "atan2" => {
                let mut v = self.args_s(name, args, 2)?;
                let x = v.pop().unwrap_or(Val::S(0.0));
                let y = v.pop().unwrap_or(Val::S(0.0));
                zip2(y, x, |y, x| Ok(y.atan2(x)))
            }
            "ternary" => {
                let v = self.args_s(name, args, 3)?;
                let mut it = v.into_iter();
                let (c, t, f) = (
                    it.next().unwrap_or(Val::S(0.0)),
                    it.next().unwrap_or(Val::S(0.0)),
                    it.next().unwrap_or(Val::S(0.0)),
                );
                match c {
                    Val::S(c) => Ok(if c != 0.0 { t } else { f }),
                    Val::A(cs) => {
                        let n = cs.len();
                        let get = |v: &Val, k: usize| match v {
                            Val::S(x) => *x,
                            Val::A(a) => a.get(k).copied().unwrap_or(0.0),
                        };
                        Ok(Val::A(
                            (0..n)
                                .map(|k| if cs[k] != 0.0 { get(&t, k) } else { get(&f, k) })
                                .collect(),
                        ))
                    }
                }
            }
            "random" | "normal" => {
                let v = self.args_s(name, args, 3)?;
                let v: Vec<f64> = v
                    .into_iter()
                    .map(|x| scalar(x, name))
                    .collect::<CmdResult<_>>()?;
                let normal = name == "normal";
                if normal && v[1] < 0.0 {
                    return Err(invalid_math(name));
                }
                if self.mode == Mode::Equal {
                    return Ok(Val::S(
                        self.vars
                            .draw_equal(normal, v[0], v[1], v[2])
                            .map_err(|e| rng_err(name, e))?,
                    ));
                }
                // atom- and vector-style formulas draw from the atom-style generator (atom-style
                // ones with random() are evaluated atom by atom in eval_per_atom; this is the
                // whole-vector form, one draw per element in index order)
                self.vars.seed_atom(v[2]).map_err(|e| rng_err(name, e))?;
                let n = if self.mode == Mode::Atom {
                    self.env.nlocal()
                } else {
                    1
                };
                let mut out = Vec::with_capacity(n);
                for _ in 0..n {
                    out.push(self.vars.draw_atom(normal, v[0], v[1])?);
                }
                Ok(if self.mode == Mode::Atom {
                    Val::A(out)
                } else {
                    Val::S(out[0])
                })
            }
            "ramp" => {
                let v = self.args_s(name, args, 2)?;
                let (b0, e0, t) = self.run_span(name)?;
                let delta = if e0 > b0 { (t - b0) / (e0 - b0) } else { 0.0 };
                let mut it = v.into_iter();
                let x = it.next().unwrap_or(Val::S(0.0));
                let y = it.next().unwrap_or(Val::S(0.0));
                zip2(x, y, |x, y| Ok(x + delta * (y - x)))
            }
            "vdisplace" => {
                let v = self.args_s(name, args, 2)?;
                let (b0, _, t) = self.run_span(name)?;
                let delta = self.dt() * (t - b0);
                let mut it = v.into_iter();
                let x = it.next().unwrap_or(Val::S(0.0));
                let y = it.next().unwrap_or(Val::S(0.0));
                zip2(x, y, |x, y| Ok(x + y * delta))
            }
            "swiggle" | "cwiggle" => {
                let v = self.args_s(name, args, 3)?;
                let v: Vec<f64> = v
                    .into_iter()
                    .map(|x| scalar(x, name))
                    .collect::<CmdResult<_>>()?;
                if v[2] <= 0.0 {
                    return Err(invalid_math(name));
                }
                let (b0, _, t) = self.run_span(name)?;
                let omega = 2.0 * std::f64::consts::PI / v[2];
                let arg = omega * self.dt() * (t - b0);
                Ok(Val::S(if name == "swiggle" {
                    v[0] + v[1] * arg.sin()
                } else {
                    v[0] + v[1] * (1.0 - arg.cos())
                }))
            }
            "stagger" | "logfreq" | "logfreq2" | "logfreq3" | "stride" | "stride2" => {
                let n = match name {
                    "stagger" => 2,
                    "stride2" => 6,
                    _ => 3,
                };
                let v = self.args_s(name, args, n)?;
                let v: Vec<i64> = v
                    .into_iter()
                    .map(|x| scalar(x, name).map(|x| x as i64))
                    .collect::<CmdResult<_>>()?;
                let t = self.timestep() as i64;
                stepped(name, &v, t).map(Val::S)
            }
            _ => Err(CmdError::at(
                format!(
                    "Invalid math/group/special/feature function '{name}()' in variable formula"
                ),
                name,
            )),
        }
    }

    fn call(&mut self, name: &str, args: &[String]) -> CmdResult<Val> {
        if GROUP_FUNCS.contains(&name) {
            if let Some(r) = self.env.group_function(name, args) {
                return Ok(Val::S(r?));
            }
            // no engine: only group "all" exists, and it is empty
            let g = args.first().map(String::as_str).unwrap_or("");
            if g != "all" {
                return Err(CmdError::at(
                    format!("Group ID {g} in variable formula does not exist"),
                    g,
                ));
            }
            return match name {
                "count" | "mass" | "charge" => Ok(Val::S(0.0)),
                _ => Err(CmdError::at(BOX_ERR, name)),
            };
        }
        match name {
            "sum" | "min" | "max" | "ave" | "trap" | "slope" => {
                if args.len() != 1 {
                    return Err(CmdError::at(
                        format!("Invalid special function {name}() in variable formula"),
                        name,
                    ));
                }
                let v = self.global_vector(&args[0])?;
                Ok(Val::S(reduce(name, &v)))
            }
            "gmask" | "rmask" | "grmask" => {
                if self.mode != Mode::Atom {
                    let mut n = name.to_string();
                    n[..1].make_ascii_uppercase();
                    return Err(CmdError::at(
                        format!("{n} function in equal-style variable formula"),
                        name,
                    ));
                }
                let want = if name == "grmask" { 2 } else { 1 };
                if args.len() != want {
                    return Err(CmdError::at(
                        format!("Invalid special function {name}() in variable formula"),
                        name,
                    ));
                }
                match name {
                    "gmask" => Ok(Val::A(self.env.group_mask(&args[0])?)),
                    "rmask" => Ok(Val::A(self.env.region_mask(&args[0])?)),
                    _ => {
                        let g = self.env.group_mask(&args[0])?;
                        let r = self.env.region_mask(&args[1])?;
                        Ok(Val::A(g.iter().zip(&r).map(|(a, c)| a * c).collect()))
                    }
                }
            }
            "next" => {
                if args.len() != 1 {
                    return Err(CmdError::at(
                        "Invalid special function next() in variable formula",
                        name,
                    ));
                }
                self.vars.next_file_value(&args[0]).map(Val::S)
            }
            "is_file" => {
                if args.len() != 1 {
                    return Err(CmdError::at(
                        "Invalid is_file() function in variable formula",
                        name,
                    ));
                }
                Ok(Val::S(b(std::fs::File::open(&args[0]).is_ok())))
            }
            "is_os" => {
                if args.len() != 1 {
                    return Err(CmdError::at(
                        "Invalid is_os() function in variable formula",
                        name,
                    ));
                }
                let os = std::env::consts::OS;
                Ok(Val::S(b(os
                    .to_ascii_lowercase()
                    .contains(&args[0].to_ascii_lowercase()))))
            }
            "extract_setting" => {
                if args.len() != 1 {
                    return Err(CmdError::at(
                        "Invalid extract_setting() function syntax in variable formula",
                        name,
                    ));
                }
                if let Some(v) = self.env.extract_setting(&args[0]) {
                    return Ok(Val::S(v));
                }
                let v = match args[0].as_str() {
                    "dimension" => 3.0,
                    "box_exist" => b(self.env.box_exists()),
                    "world_size" | "universe_size" | "nthreads" => 1.0,
                    "world_rank" | "universe_rank" => 0.0,
                    "bigint" | "tagint" | "imageint" => 8.0,
                    "nlocal" | "nghost" | "nall" | "nmax" | "ntypes" | "nbondtypes"
                    | "nangletypes" | "ndihedraltypes" | "nimpropertypes" | "triclinic"
                    | "molecule_flag" | "q_flag" => 0.0,
                    other => {
                        return Err(CmdError::at(
                            format!("Unknown setting {other} for extract_setting()"),
                            other,
                        ))
                    }
                };
                Ok(Val::S(v))
            }
            "is_active" | "is_defined" | "is_available" => {
                if args.len() != 2 {
                    return Err(CmdError::at(
                        format!("Invalid {name}() function in variable formula"),
                        name,
                    ));
                }
                if name == "is_defined" && args[0] == "variable" {
                    return Ok(Val::S(b(self.vars.style(&args[1]).is_some())));
                }
                if name == "is_defined" && args[0] == "group" && args[1] == "all" {
                    return Ok(Val::S(1.0));
                }
                if name == "is_available"
                    && args[0] == "command"
                    && super::commands::INPUT_COMMANDS
                        .iter()
                        .any(|(c, _)| *c == args[1])
                {
                    return Ok(Val::S(1.0));
                }
                match self.env.feature(name, &args[0], &args[1]) {
                    Some(r) => Ok(Val::S(r?)),
                    None => Ok(Val::S(0.0)),
                }
            }
            _ => Err(CmdError::at(
                format!(
                    "Invalid math/group/special/feature function '{name}()' in variable formula"
                ),
                name,
            )),
        }
    }

    /// The global vector named by a special-function argument (`c_ID`, `c_ID[i]`, `f_ID`,
    /// `f_ID[i]`, `v_name` of a vector-style variable).
    fn global_vector(&mut self, arg: &str) -> CmdResult<Vec<f64>> {
        let (kind, rest) = match arg.get(..2) {
            Some("c_") => ('c', &arg[2..]),
            Some("f_") => ('f', &arg[2..]),
            Some("v_") => ('v', &arg[2..]),
            _ => {
                return Err(CmdError::at(
                    "Invalid special function argument in variable formula",
                    arg,
                )
                .hint("expected c_ID, c_ID[i], f_ID, f_ID[i] or v_name"))
            }
        };
        let (id, idx) = match rest.find('[') {
            Some(p) if rest.ends_with(']') => {
                let n: usize = rest[p + 1..rest.len() - 1].parse().map_err(|_| {
                    CmdError::at("Invalid special function argument in variable formula", arg)
                })?;
                (&rest[..p], Some(n))
            }
            _ => (rest, None),
        };
        if kind == 'v' {
            if self.vars.style(id) != Some(VarStyle::Vector) {
                return Err(CmdError::at(
                    format!("Mismatched variable in variable formula: {arg} is not vector-style"),
                    arg,
                ));
            }
            return self.vars.compute_vector(id, self.env);
        }
        if !self.env.box_exists() {
            return Err(CmdError::at(BOX_ERR, arg));
        }
        match self.env.global_vector(kind, id, idx) {
            Some(r) => r,
            None => Err(CmdError::at(
                format!(
                    "Invalid {} ID '{id}' in variable formula",
                    if kind == 'c' { "compute" } else { "fix" }
                ),
                arg,
            )),
        }
    }
}

fn reduce(name: &str, v: &[f64]) -> f64 {
    let n = v.len();
    match name {
        "sum" => v.iter().sum(),
        "min" => v.iter().copied().fold(f64::INFINITY, f64::min),
        "max" => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        "ave" => {
            if n == 0 {
                0.0
            } else {
                v.iter().sum::<f64>() / n as f64
            }
        }
        "trap" => {
            let mut s = 0.0;
            for (k, x) in v.iter().enumerate() {
                s += if k == 0 || k == n - 1 { 0.5 * x } else { *x };
            }
            s
        }
        _ => {
            // slope of a least-squares line through (i, v[i])
            if n < 2 {
                return 0.0;
            }
            let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
            for (k, y) in v.iter().enumerate() {
                let x = k as f64;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
            }
            let nf = n as f64;
            let d = nf * sxx - sx * sx;
            if d == 0.0 {
                0.0
            } else {
                (nf * sxy - sx * sy) / d
            }
        }
    }
}

/// Timestep-driven functions (`stagger`, `logfreq*`, `stride*`) at timestep `t`.
fn stepped(name: &str, v: &[i64], t: i64) -> CmdResult<f64> {
    let bad = || Err(invalid_math(name));
    match name {
        "stagger" => {
            let (x, y) = (v[0], v[1]);
            if x <= 0 || y <= 0 || x <= y {
                return bad();
            }
            let lower = t / x * x;
            let delta = t - lower;
            Ok(if delta < y { lower + y } else { lower + x } as f64)
        }
        "logfreq" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x <= 0 || y <= 0 || z <= 0 || y >= z {
                return bad();
            }
            if t < x {
                return Ok(x as f64);
            }
            let mut lower = x;
            while t >= z.saturating_mul(lower) {
                lower = lower.saturating_mul(z);
            }
            let multiple = t / lower;
            Ok(if multiple < y {
                (multiple + 1) * lower
            } else {
                lower * z
            } as f64)
        }
        "logfreq2" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x <= 0 || y <= 0 || z <= 0 {
                return bad();
            }
            if t < x {
                return Ok(x as f64);
            }
            let mut lower = x;
            while t >= z.saturating_mul(lower) {
                lower = lower.saturating_mul(z);
            }
            let delta = ((z - 1) * lower) as f64 / y as f64;
            let count = ((t - lower) as f64 / delta).floor();
            Ok((lower as f64 + (count + 1.0) * delta).ceil())
        }
        "logfreq3" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x <= 0 || y <= 1 || z <= x {
                return bad();
            }
            if t < x {
                return Ok(x as f64);
            }
            let ratio = (z as f64 / x as f64).powf(1.0 / (y - 1) as f64);
            let mut prev = x;
            for k in 1..y {
                let mut p = (x as f64 * ratio.powi(k as i32)).round() as i64;
                if p <= prev {
                    p = prev + 1;
                }
                if p > t {
                    return Ok(p.min(z) as f64);
                }
                prev = p;
            }
            Ok(MAXBIGINT)
        }
        "stride" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x < 0 || y < 0 || z <= 0 || x > y {
                return bad();
            }
            Ok(if t < x {
                x as f64
            } else if t < y {
                let val = x + (t - x) / z * z + z;
                if val > y {
                    MAXBIGINT
                } else {
                    val as f64
                }
            } else {
                MAXBIGINT
            })
        }
        _ => {
            let (x, y, z, a, bb, c) = (v[0], v[1], v[2], v[3], v[4], v[5]);
            if x < 0 || y < 0 || z <= 0 || x > y || a < x || bb > y || a > bb || c <= 0 {
                return bad();
            }
            Ok(if t < x {
                x as f64
            } else if t < y {
                if t < a || t > bb {
                    let mut val = x + (t - x) / z * z + z;
                    if t < a && val > a {
                        val = a;
                    }
                    if val > y {
                        MAXBIGINT
                    } else {
                        val as f64
                    }
                } else {
                    let val = a + (t - a) / c * c + c;
                    if val > bb {
                        let val = x + (bb - x) / z * z + z;
                        if val > y {
                            MAXBIGINT
                        } else {
                            val as f64
                        }
                    } else {
                        val as f64
                    }
                }
            } else {
                MAXBIGINT
            })
        }
    }
}

/// `%.15g` (how `${v}` shows an equal-style value).
pub fn g15(v: f64) -> String {
    fmt_g(v, 15)
}

// ---------------------------------------------------------------------------------------
// `if` conditions: LAMMPS's separate Boolean grammar (numbers or strings, no arithmetic)

#[derive(Debug, Clone, PartialEq)]
enum BTok {
    Open,
    Close,
    Op(&'static str),
    Num(f64),
    Str(String),
}

const BOOL_ERR: &str = "Invalid Boolean syntax in if command";

fn btokens(s: &str) -> CmdResult<Vec<BTok>> {
    let mut v = Vec::new();
    let c: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
            continue;
        }
        let two: String = c[i..(i + 2).min(c.len())].iter().collect();
        if ch == '(' {
            v.push(BTok::Open);
            i += 1;
        } else if ch == ')' {
            v.push(BTok::Close);
            i += 1;
        } else if let Some(op) = ["<=", ">=", "==", "!=", "&&", "||", "|^"]
            .into_iter()
            .find(|o| *o == two)
        {
            v.push(BTok::Op(op));
            i += 2;
        } else if let Some(op) = ["<", ">", "!"].into_iter().find(|o| o.starts_with(ch)) {
            v.push(BTok::Op(op));
            i += 1;
        } else if "=&|".contains(ch) {
            return Err(err(BOOL_ERR));
        } else if ch.is_ascii_digit() || ch == '.' || ch == '-' {
            // a number as LAMMPS scans it: one lead character, digits and dots, an exponent
            let st = i;
            i += 1;
            while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
                i += 1;
            }
            if i < c.len() && (c[i] == 'e' || c[i] == 'E') {
                i += 1;
                if i < c.len() && (c[i] == '+' || c[i] == '-') {
                    i += 1;
                }
                while i < c.len() && c[i].is_ascii_digit() {
                    i += 1;
                }
            }
            let w: String = c[st..i].iter().collect();
            v.push(BTok::Num(atof(&w)));
        } else if ch.is_ascii_alphabetic() {
            // a string: a letter, then letters, digits, '_' and '/' (lmp 22Jul2025)
            let st = i;
            i += 1;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_' || c[i] == '/') {
                i += 1;
            }
            v.push(BTok::Str(c[st..i].iter().collect()));
        } else {
            return Err(err(BOOL_ERR).hint(format!(
                "'{ch}' cannot start a number or a string here (strings start with a letter)"
            )));
        }
    }
    Ok(v)
}

#[derive(Debug, Clone)]
enum BVal {
    N(f64),
    S(String),
}

struct BParser {
    t: Vec<BTok>,
    p: usize,
}

impl BParser {
    fn peek_op(&self) -> Option<&'static str> {
        match self.t.get(self.p) {
            Some(BTok::Op(o)) => Some(o),
            _ => None,
        }
    }
    fn level(&mut self, lvl: usize) -> CmdResult<BVal> {
        const LEVELS: [&[&str]; 4] = [
            &["||", "|^"],
            &["&&"],
            &["==", "!="],
            &["<", "<=", ">", ">="],
        ];
        if lvl == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.level(lvl + 1)?;
        while let Some(op) = self.peek_op().filter(|o| LEVELS[lvl].contains(o)) {
            self.p += 1;
            let rhs = self.level(lvl + 1)?;
            lhs = bool_bin(op, lhs, rhs)?;
        }
        Ok(lhs)
    }
    fn unary(&mut self) -> CmdResult<BVal> {
        match self.t.get(self.p).cloned() {
            Some(BTok::Op("!")) => {
                self.p += 1;
                match self.unary()? {
                    BVal::N(x) => Ok(BVal::N(b(x == 0.0))),
                    BVal::S(_) => Err(err("If command boolean can only operate on numbers")),
                }
            }
            Some(BTok::Open) => {
                self.p += 1;
                let v = self.level(0)?;
                if self.t.get(self.p) != Some(&BTok::Close) {
                    return Err(err(BOOL_ERR));
                }
                self.p += 1;
                Ok(v)
            }
            Some(BTok::Num(x)) => {
                self.p += 1;
                Ok(BVal::N(x))
            }
            Some(BTok::Str(s)) => {
                self.p += 1;
                Ok(BVal::S(s))
            }
            _ => Err(err(BOOL_ERR)),
        }
    }
}

fn bool_bin(op: &str, a: BVal, c: BVal) -> CmdResult<BVal> {
    match (a, c) {
        (BVal::N(x), BVal::N(y)) => {
            let r = match op {
                "<" => x < y,
                "<=" => x <= y,
                ">" => x > y,
                ">=" => x >= y,
                "==" => x == y,
                "!=" => x != y,
                "&&" => x != 0.0 && y != 0.0,
                "||" => x != 0.0 || y != 0.0,
                _ => (x == 0.0) != (y == 0.0),
            };
            Ok(BVal::N(b(r)))
        }
        (BVal::S(x), BVal::S(y)) if op == "==" || op == "!=" => {
            Ok(BVal::N(b((x == y) == (op == "=="))))
        }
        (BVal::S(_), BVal::S(_)) => Err(err("If command boolean can only operate on numbers")),
        (BVal::S(x), _) | (_, BVal::S(x)) => Err(CmdError::new(BOOL_ERR).hint(format!(
            "'{x}' is not a number (if conditions do no arithmetic: use $(…) for that)"
        ))),
    }
}

/// Evaluate an `if`/`elif` condition.
pub fn eval_boolean(s: &str) -> CmdResult<f64> {
    let t = btokens(s)?;
    let mut p = BParser { t, p: 0 };
    let v = p.level(0)?;
    if p.p != p.t.len() {
        return Err(err(BOOL_ERR));
    }
    match v {
        BVal::N(x) => Ok(x),
        BVal::S(_) => Err(err("If command boolean cannot be a single string")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::NoEngine;

    fn ev(s: &str) -> f64 {
        let mut vars = Variables::new();
        vars.eval_formula(s, &mut NoEngine).unwrap()
    }
    fn ev_err(s: &str) -> String {
        let mut vars = Variables::new();
        vars.eval_formula(s, &mut NoEngine).unwrap_err().to_string()
    }

    #[test]
    fn precedence_and_assoc() {
        assert_eq!(ev("2^3^2"), 64.0);
        assert_eq!(ev("-2^2"), 4.0);
        assert_eq!(ev("2^-1"), 0.5);
        assert_eq!(ev("1+2*3"), 7.0);
        assert_eq!(ev("(1+2)*3"), 9.0);
        assert_eq!(ev("10-4-3"), 3.0);
        assert_eq!(ev("8/4/2"), 1.0);
        assert_eq!(ev("-5%3"), -2.0);
        assert_eq!(ev("1<2 && 2<3"), 1.0);
        assert_eq!(ev("1 || 0 && 0"), 1.0);
        assert_eq!(ev("1|^1"), 0.0);
        assert_eq!(ev("!0 == 1"), 1.0);
        assert_eq!(ev("!1+1"), 1.0);
        assert_eq!(ev(" 1.5e1 + .5"), 15.5);
        assert_eq!(ev("1 != 2"), 1.0);
        assert_eq!(ev("0^0"), 1.0);
    }

    #[test]
    fn functions() {
        assert_eq!(ev("sqrt(16)"), 4.0);
        assert_eq!(ev("log(100)"), 2.0);
        assert_eq!(ev("round(2.5)"), 3.0);
        assert_eq!(ev("round(-2.5)"), -2.0);
        assert_eq!(ev("ternary(1>2, 3, 4)"), 4.0);
        assert_eq!(ev("atan2(1,1)*4"), std::f64::consts::PI);
        assert_eq!(ev("sign(-3)"), -1.0);
        assert_eq!(ev("PI"), std::f64::consts::PI);
        assert_eq!(ev("stagger(1000,100)"), 100.0);
        assert_eq!(ev("logfreq(100,4,10)"), 100.0);
        assert_eq!(ev("stride(1000,2000,100)"), 1000.0);
        assert_eq!(ev("extract_setting(world_size)"), 1.0);
        assert_eq!(ev("is_defined(variable,nope)"), 0.0);
    }

    #[test]
    fn errors() {
        assert!(ev_err("1/0").contains("Divide by 0 in variable formula"));
        assert!(ev_err("1%0").contains("Modulo 0"));
        assert!(ev_err("sqrt(-1)").contains("Sqrt of negative"));
        assert!(ev_err("1 = 2").contains("Invalid syntax"));
        assert!(ev_err("+1").contains("Invalid syntax"));
        assert!(ev_err("(1").contains("Invalid syntax"));
        assert!(ev_err("foo(1)").contains("Invalid math/group/special/feature function 'foo()'"));
        assert!(ev_err("step").contains("before simulation box"));
        assert!(ev_err("v_nope").contains("Invalid variable reference v_nope"));
        assert!(ev_err("sqrt(1,2)").contains("Invalid math function"));
        assert!(ev_err("0^-1").contains("Invalid power"));
        assert!(ev_err("x").contains("Atom vector in equal-style"));
    }

    #[test]
    fn booleans() {
        assert_eq!(eval_boolean("1 < 2").unwrap(), 1.0);
        assert_eq!(eval_boolean("abc == abc").unwrap(), 1.0);
        assert_eq!(eval_boolean("abc != abd").unwrap(), 1.0);
        assert_eq!(eval_boolean("(1 < 2) && !(0)").unwrap(), 1.0);
        assert_eq!(eval_boolean("-1.5e0 < -1").unwrap(), 1.0);
        assert!(eval_boolean("2 > 1+1").is_err());
        assert!(eval_boolean("a < b").is_err());
        assert!(eval_boolean("1 = 1").is_err());
    }

    #[test]
    fn atof_prefix() {
        assert_eq!(atof("1.2.3"), 1.2);
        assert_eq!(atof("1e"), 1.0);
        assert_eq!(atof("abc"), 0.0);
        assert_eq!(atof("-3e2x"), -300.0);
        assert!(is_double("1e5"));
        assert!(!is_double("abc"));
        assert!(!is_double("0x10"));
    }
}
