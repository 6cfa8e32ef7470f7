//! Equal-, atom- and vector-style formulas (owned here: the syntax tree, the values a formula
//! yields, the evaluation modes, and `VarScope`, the variable table as the evaluator sees it).
//! LAMMPS's semantics: unary operators bind tightest, every binary operator is
//! left-associative including `^`, booleans are 1.0/0.0, LAMMPS's error texts.
//!
//! `parse` is the grammar, `eval` the evaluator, `math` the math and time functions, `refs`
//! the `v_`/`c_`/`f_` references and group/special/feature functions, `boolean` the separate
//! grammar of `if` conditions. The evaluator reaches variables only through `VarScope`, so the
//! table (`input::variables`) sits above this module and implements it.

mod boolean;
mod eval;
mod math;
mod parse;
mod refs;

pub use boolean::eval_boolean;
pub use eval::{draws_random, eval_formula, Cx};
pub use parse::{atof, is_double, parse};

use crate::api::{CmdResult, EvalEnv};
use crate::format::fmt_g;
use std::rc::Rc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BOp {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    /// A comparison, or `|^`.
    Cmp(Cmp),
    And,
    Or,
}

/// LAMMPS's tests of two numbers: the comparisons and `|^` (exclusive or: exactly one of them
/// is 0). Formulas, `if` conditions and `dump_modify thresh` share them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cmp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    Xor,
}

impl Cmp {
    /// The operator a word spells (`<`, `<=`, `>`, `>=`, `==`, `!=`, `|^`).
    pub fn parse(word: &str) -> Option<Cmp> {
        Some(match word {
            "<" => Cmp::Lt,
            "<=" => Cmp::Le,
            ">" => Cmp::Gt,
            ">=" => Cmp::Ge,
            "==" => Cmp::Eq,
            "!=" => Cmp::Ne,
            "|^" => Cmp::Xor,
            _ => return None,
        })
    }
    /// Whether `a op c` holds.
    pub fn holds(self, a: f64, c: f64) -> bool {
        match self {
            Cmp::Lt => a < c,
            Cmp::Le => a <= c,
            Cmp::Gt => a > c,
            Cmp::Ge => a >= c,
            Cmp::Eq => a == c,
            Cmp::Ne => a != c,
            Cmp::Xor => (a == 0.0) != (c == 0.0),
        }
    }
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
    /// `c_ID[i][j]` / `f_ID[i][j]`: element of a global array (1-based).
    Ref2(char, String, usize, usize),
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

/// Dropped with a work list: the tree of a 100,000-term sum is 100,000 deep, and the
/// recursive drop of nested boxes would overflow the stack.
impl Drop for Expr {
    fn drop(&mut self) {
        fn take(e: &mut Expr, out: &mut Vec<Expr>) {
            match e {
                Expr::Unary(_, a) => out.push(std::mem::replace(&mut **a, Expr::Num(0.0))),
                Expr::Bin(_, a, c) => {
                    out.push(std::mem::replace(&mut **a, Expr::Num(0.0)));
                    out.push(std::mem::replace(&mut **c, Expr::Num(0.0)));
                }
                Expr::Math(_, args) => out.append(args),
                _ => {}
            }
        }
        if !matches!(self, Expr::Unary(..) | Expr::Bin(..) | Expr::Math(..)) {
            return;
        }
        let mut work = Vec::new();
        take(self, &mut work);
        while let Some(mut e) = work.pop() {
            take(&mut e, &mut work);
        }
    }
}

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

/// Styles of variables (the table's, named here because formulas dispatch on them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarStyle {
    Index,
    Loop,
    World,
    Universe,
    String,
    Getenv,
    Format,
    Equal,
    Atom,
    Vector,
    Internal,
    File,
}

impl VarStyle {
    pub fn name(self) -> &'static str {
        match self {
            VarStyle::Index => "index",
            VarStyle::Loop => "loop",
            VarStyle::World => "world",
            VarStyle::Universe => "universe",
            VarStyle::String => "string",
            VarStyle::Getenv => "getenv",
            VarStyle::Format => "format",
            VarStyle::Equal => "equal",
            VarStyle::Atom => "atom",
            VarStyle::Vector => "vector",
            VarStyle::Internal => "internal",
            VarStyle::File => "file",
        }
    }
}

/// What formulas (and `$` substitution) need of the variable table: styles, parsed formulas,
/// values, `next()` of file-style variables, and the two random generators LAMMPS's
/// `Variable` class holds. `input::variables::Variables` implements it.
pub trait VarScope {
    fn style(&self, name: &str) -> Option<VarStyle>;
    /// All variable names, sorted (for "did you mean").
    fn names(&self) -> Vec<String>;
    /// The parsed formula of an equal-, atom- or vector-style variable (cached).
    fn ast(&mut self, name: &str) -> CmdResult<(VarStyle, Rc<Expr>)>;
    fn compute_equal(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<f64>;
    fn compute_atom(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>>;
    fn compute_vector(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>>;
    /// The value `${name}` gives.
    fn string_value(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<String>;
    /// `next(v)`: the current value of a file-style variable, then advance.
    fn next_file_value(&mut self, name: &str) -> CmdResult<f64>;
    /// One draw from the equal-style generator (created from `seed` at first use).
    fn draw_equal(&self, normal: bool, a: f64, b: f64, seed: f64) -> CmdResult<f64>;
    fn atom_rng_seeded(&self) -> bool;
    /// Create the atom-style generator from `seed` if it does not exist yet.
    fn seed_atom(&self, seed: f64) -> CmdResult;
    /// One draw from the atom-style generator.
    fn draw_atom(&self, normal: bool, a: f64, b: f64) -> CmdResult<f64>;
}

/// `%.15g` (how `${v}` shows an equal-style value).
pub fn g15(v: f64) -> String {
    fmt_g(v, 15)
}
