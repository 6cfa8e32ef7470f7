//! Variables of the input language: every style LAMMPS has that makes sense in one partition
//! (index, loop, world, universe, uloop, string, getenv, file, format, equal, atom, vector,
//! internal), their redefinition rules, `next`, and the `${name}` string values.

use super::expr::{self, Cx, Expr, Mode, Val};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::format;
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::rc::Rc;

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

#[derive(Debug, Clone)]
struct Var {
    style: VarStyle,
    /// index/world/universe/file: the list; string/getenv: [value]; format: [var, fmt];
    /// equal/atom/vector: [formula].
    values: Vec<String>,
    /// Position in the list (index, loop, file ...).
    which: usize,
    /// loop: first, last, pad width (0: no padding).
    lp: (i64, i64, usize),
    /// internal-style value; vector-style constant values.
    dvalue: f64,
    constant: Option<Vec<f64>>,
    ast: Option<Rc<Expr>>,
    /// universe or uloop: counted together.
    universe: bool,
}

impl Var {
    fn new(style: VarStyle, values: Vec<String>) -> Self {
        Var {
            style,
            values,
            which: 0,
            lp: (0, 0, 0),
            dvalue: 0.0,
            constant: None,
            ast: None,
            universe: false,
        }
    }
}

/// Marsaglia's RANMAR generator, the one LAMMPS's `RanMars` uses for `random()` and `normal()`.
#[derive(Debug, Clone)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    cd: f64,
    cm: f64,
    second: Option<f64>,
}

impl RanMars {
    pub fn new(seed: i32) -> Self {
        let seed = seed.max(1);
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let mut i = (ij / 177) % 177 + 2;
        let mut j = ij % 177 + 2;
        let mut k = (kl / 169) % 178 + 1;
        let mut l = kl % 169;
        let mut u = [0.0; 98];
        for uu in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *uu = s;
        }
        let mut r = RanMars {
            u,
            i97: 97,
            j97: 33,
            c: 362436.0 / 16777216.0,
            cd: 7654321.0 / 16777216.0,
            cm: 16777213.0 / 16777216.0,
            second: None,
        };
        r.uniform();
        r
    }
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 -= 1;
        if self.i97 == 0 {
            self.i97 = 97;
        }
        self.j97 -= 1;
        if self.j97 == 0 {
            self.j97 = 97;
        }
        self.c -= self.cd;
        if self.c < 0.0 {
            self.c += self.cm;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.second.take() {
            return s;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.second = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}

/// The two generators of LAMMPS's `Variable` class: `randomequal` for random()/normal() in
/// equal-style formulas (seeded with the seed of the first call), `randomatom` for atom-style
/// ones (seeded with seed + rank, rank 0 here). Each is created at its first use and then
/// draws on through every later evaluation, whatever seed later calls give.
#[derive(Default, Debug)]
pub struct RandomGens {
    pub equal: Option<RanMars>,
    pub atom: Option<RanMars>,
}

/// `new RanMars(lmp, seed)`: LAMMPS's seed check, then the generator.
pub fn ranmars_checked(seed: f64) -> CmdResult<RanMars> {
    // static_cast<int>: truncation toward zero (seeds beyond int range are out of range anyway)
    let s = seed.trunc();
    if !(1.0..=900_000_000.0).contains(&s) {
        return Err(CmdError::new(
            "Invalid seed for Marsaglia random # generator",
        ));
    }
    Ok(RanMars::new(s as i32))
}

#[derive(Default, Clone)]
pub struct Variables {
    vars: HashMap<String, Var>,
    in_progress: HashSet<String>,
    /// Shared by every copy (the engine's snapshots and the interpreter's table), as LAMMPS has
    /// one `Variable` instance whose generators persist across evaluations.
    random: Rc<RefCell<RandomGens>>,
}

fn is_id(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn prefixed(name: &str, mut e: CmdError) -> CmdError {
    if !e.msg.starts_with("Variable ") {
        e.msg = format!("Variable {name}: {}", e.msg);
    }
    e
}

/// Whether a `$(x:fmt)` / format-style format is one LAMMPS accepts
/// (`%[0-9 ]*\.[0-9]+[efgEFG]` somewhere in it).
pub fn valid_float_format(f: &str) -> bool {
    let b = f.as_bytes();
    for s in 0..b.len() {
        if b[s] != b'%' {
            continue;
        }
        let mut i = s + 1;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b' ') {
            i += 1;
        }
        if i >= b.len() || b[i] != b'.' {
            continue;
        }
        i += 1;
        let ds = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i > ds && i < b.len() && b"efgEFG".contains(&b[i]) {
            return true;
        }
    }
    false
}

/// Whether a format-style variable's format is one LAMMPS accepts: the whole text must be
/// `%[0-9 -]*\.[0-9]+[efgEFG]` (no literal text around it).
pub fn valid_format_style(f: &str) -> bool {
    let Some(r) = f.strip_prefix('%') else {
        return false;
    };
    let Some((flags, rest)) = r.split_once('.') else {
        return false;
    };
    if !flags
        .chars()
        .all(|c| c.is_ascii_digit() || c == ' ' || c == '-')
    {
        return false;
    }
    let Some(conv) = rest.chars().last() else {
        return false;
    };
    let digits = &rest[..rest.len() - 1];
    "efgEFG".contains(conv) && !digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit())
}

impl Variables {
    pub fn new() -> Self {
        Variables::default()
    }

    pub fn style(&self, name: &str) -> Option<VarStyle> {
        self.vars.get(name).map(|v| v.style)
    }

    /// All variable names, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.vars.keys().cloned().collect();
        v.sort();
        v
    }

    /// `-var name v1 v2 …` on the command line: an index-style variable.
    pub fn set_index(&mut self, name: &str, values: Vec<String>) {
        if self.vars.contains_key(name) {
            return;
        }
        self.vars
            .insert(name.to_string(), Var::new(VarStyle::Index, values));
    }

    pub fn remove(&mut self, name: &str) {
        self.vars.remove(name);
    }

    /// One draw of random(lo,hi,seed) / normal(mu,sigma,seed) from the equal-style generator
    /// (Variable::math_function): the seed is read, and checked, only when it is created.
    pub(crate) fn draw_equal(&self, normal: bool, a: f64, b: f64, seed: f64) -> CmdResult<f64> {
        let mut g = self.random.borrow_mut();
        if g.equal.is_none() {
            if (seed.trunc() as i64) <= 0 {
                return Err(CmdError::new("Invalid math function in variable formula"));
            }
            g.equal = Some(ranmars_checked(seed)?);
        }
        let r = g.equal.as_mut().expect("just created");
        Ok(if normal {
            a + b * r.gaussian()
        } else {
            r.uniform() * (b - a) + a
        })
    }

    /// Whether the atom-style generator exists yet.
    pub(crate) fn atom_rng_seeded(&self) -> bool {
        self.random.borrow().atom.is_some()
    }

    /// Create the atom-style generator with `seed` + rank (rank 0) if it does not exist yet.
    pub(crate) fn seed_atom(&self, seed: f64) -> CmdResult {
        let mut g = self.random.borrow_mut();
        if g.atom.is_none() {
            if (seed.trunc() as i64) <= 0 {
                return Err(CmdError::new("Invalid math function in variable formula"));
            }
            g.atom = Some(ranmars_checked(seed)?);
        }
        Ok(())
    }

    /// One draw from the atom-style generator (seeded before).
    pub(crate) fn draw_atom(&self, normal: bool, a: f64, b: f64) -> CmdResult<f64> {
        let mut g = self.random.borrow_mut();
        let Some(r) = g.atom.as_mut() else {
            return Err(CmdError::new("Invalid math function in variable formula"));
        };
        Ok(if normal {
            a + b * r.gaussian()
        } else {
            r.uniform() * (b - a) + a
        })
    }

    /// The `variable` command (`args` after the command name). `substitute` is the
    /// interpreter's substitution with echo, used on string-style values.
    pub fn define(
        &mut self,
        args: &[String],
        env: &mut dyn EvalEnv,
        substitute: &mut dyn FnMut(&str, &mut Variables, &mut dyn EvalEnv) -> CmdResult<String>,
    ) -> CmdResult {
        if args.is_empty() {
            return Err(CmdError::new(
                "Illegal variable command: expected at least 2 arguments but found 0",
            ));
        }
        let name = args[0].as_str();
        if args.len() < 2 {
            return Err(CmdError::new(
                "Illegal variable command: expected at least 2 arguments but found 1",
            )
            .hint("usage: variable name style args"));
        }
        let sname = args[1].as_str();
        if sname == "delete" {
            if args.len() != 2 {
                return Err(CmdError::new(format!(
                    "Illegal variable command: expected 2 arguments but found {}",
                    args.len()
                )));
            }
            self.vars.remove(name);
            return Ok(());
        }
        if !is_id(name) {
            return Err(CmdError::at(
                format!("Variable name '{name}' must have only letters, numbers, or underscores"),
                name,
            ));
        }
        let style = match sname {
            "index" => VarStyle::Index,
            "loop" | "uloop" => VarStyle::Loop,
            "world" => VarStyle::World,
            "universe" => VarStyle::Universe,
            "string" => VarStyle::String,
            "getenv" => VarStyle::Getenv,
            "file" => VarStyle::File,
            "format" => VarStyle::Format,
            "equal" => VarStyle::Equal,
            "atom" => VarStyle::Atom,
            "vector" => VarStyle::Vector,
            "internal" => VarStyle::Internal,
            "atomfile" | "python" | "timer" => {
                return Err(CmdError::at(
                    format!("variable style '{sname}' is not supported by dmp"),
                    sname,
                ))
            }
            _ => {
                let styles = [
                    "index", "loop", "uloop", "world", "universe", "string", "getenv", "file",
                    "format", "equal", "atom", "vector", "internal", "delete",
                ];
                let mut e = CmdError::at(format!("Unknown variable style: {sname}"), sname);
                if let Some(s) = crate::api::suggest(sname, styles) {
                    e = e.hint(format!("did you mean '{s}'?"));
                }
                return Err(e);
            }
        };
        let rest = &args[2..];
        let exact = |n: usize| -> CmdResult {
            if args.len() != n {
                Err(CmdError::new(format!(
                    "Illegal variable command: expected {n} arguments but found {}",
                    args.len()
                )))
            } else {
                Ok(())
            }
        };
        let existing = self.vars.get(name).map(|v| v.style);
        let redefine_check = |want: VarStyle| -> CmdResult {
            match existing {
                Some(s) if s != want => Err(CmdError::at(
                    format!("Cannot redefine variable {name} with a different style"),
                    sname,
                )
                .hint(format!("{name} is already {}-style", s.name()))),
                _ => Ok(()),
            }
        };
        match style {
            VarStyle::Universe | VarStyle::Loop if sname != "loop" => {
                // universe and uloop variables must all have the same number of values
                let count = if style == VarStyle::Universe {
                    rest.len()
                } else {
                    rest.first()
                        .and_then(|s| s.parse::<usize>().ok())
                        .unwrap_or(0)
                };
                let clash = self.vars.iter().any(|(n, v)| {
                    n != name
                        && v.universe
                        && (if v.style == VarStyle::Universe {
                            v.values.len()
                        } else {
                            (v.lp.1 - v.lp.0 + 1) as usize
                        }) != count
                });
                if clash {
                    return Err(CmdError::new(
                        "All universe/uloop variables must have same # of values",
                    ));
                }
                if existing.is_some() {
                    return Ok(());
                }
                let mut v = if style == VarStyle::Universe {
                    if rest.is_empty() {
                        return Err(CmdError::new(
                            "Illegal variable command: expected at least 3 arguments but found 2",
                        ));
                    }
                    Var::new(style, rest.to_vec())
                } else {
                    if count == 0 || rest.len() > 2 || (rest.len() == 2 && rest[1] != "pad") {
                        return Err(CmdError::new("Invalid variable uloop argument")
                            .hint("usage: variable name uloop N [pad]"));
                    }
                    let mut v = Var::new(style, Vec::new());
                    v.lp = (
                        1,
                        count as i64,
                        if rest.len() == 2 {
                            count.to_string().len()
                        } else {
                            0
                        },
                    );
                    v
                };
                v.universe = true;
                self.vars.insert(name.to_string(), v);
            }
            VarStyle::Index | VarStyle::World | VarStyle::Universe => {
                if rest.is_empty() {
                    return Err(CmdError::new(
                        "Illegal variable command: expected at least 3 arguments but found 2",
                    ));
                }
                if style != VarStyle::Index && rest.len() != 1 {
                    return Err(CmdError::new(format!(
                        "{} variable count doesn't match # of partitions",
                        if style == VarStyle::World {
                            "World"
                        } else {
                            "Universe"
                        }
                    ))
                    .hint("dmp runs one partition"));
                }
                if existing.is_some() {
                    return Ok(());
                }
                self.vars
                    .insert(name.to_string(), Var::new(style, rest.to_vec()));
            }
            VarStyle::Loop => {
                if existing.is_some() {
                    return Ok(());
                }
                let mut r: Vec<&str> = rest.iter().map(String::as_str).collect();
                let pad = r.last() == Some(&"pad");
                if pad {
                    r.pop();
                }
                let int = |s: &str| -> CmdResult<i64> {
                    s.parse::<i64>().map_err(|_| {
                        CmdError::at(
                            format!("Expected integer parameter instead of '{s}' in input script or data file"),
                            s,
                        )
                    })
                };
                let (first, last) = match r.len() {
                    1 => (1, int(r[0])?),
                    2 => (int(r[0])?, int(r[1])?),
                    _ => {
                        return Err(CmdError::new(format!(
                            "Illegal variable command: expected 3 to 5 arguments but found {}",
                            args.len()
                        )))
                    }
                };
                if (r.len() == 1 && last <= 0) || (r.len() == 2 && (first < 0 || last < first)) {
                    return Err(CmdError::new("Invalid variable loop argument"));
                }
                let mut v = Var::new(VarStyle::Loop, Vec::new());
                v.lp = (first, last, if pad { last.to_string().len() } else { 0 });
                self.vars.insert(name.to_string(), v);
            }
            VarStyle::String | VarStyle::Getenv => {
                exact(3)?;
                redefine_check(style)?;
                let value = if style == VarStyle::String {
                    substitute(&rest[0], self, env)?
                } else {
                    rest[0].clone()
                };
                self.vars
                    .insert(name.to_string(), Var::new(style, vec![value]));
            }
            VarStyle::File => {
                exact(3)?;
                if existing.is_some() {
                    return Ok(());
                }
                let text = std::fs::read(&rest[0]).map_err(|e| {
                    CmdError::at(
                        format!("Cannot open file variable file {}: {e}", rest[0]),
                        rest[0].as_str(),
                    )
                })?;
                let text = String::from_utf8_lossy(&text);
                let lines: Vec<String> = text
                    .lines()
                    .map(|l| l.split('#').next().unwrap_or("").trim().to_string())
                    .filter(|l| !l.is_empty())
                    .collect();
                if lines.is_empty() {
                    return Err(CmdError::new(format!(
                        "File variable {name} could not read value"
                    )));
                }
                self.vars
                    .insert(name.to_string(), Var::new(VarStyle::File, lines));
            }
            VarStyle::Format => {
                exact(4)?;
                redefine_check(style)?;
                if let Some(s) = self.style(&rest[0]) {
                    if !matches!(s, VarStyle::Equal | VarStyle::Internal) {
                        return Err(CmdError::at(
                            format!(
                                "Variable {name}: format variable {} has incompatible style",
                                rest[0]
                            ),
                            rest[0].as_str(),
                        ));
                    }
                }
                if !valid_format_style(&rest[1]) {
                    return Err(CmdError::at(
                        format!("Incorrect conversion in format string {}", rest[1]),
                        rest[1].as_str(),
                    ));
                }
                self.vars
                    .insert(name.to_string(), Var::new(style, rest.to_vec()));
            }
            VarStyle::Equal | VarStyle::Atom | VarStyle::Vector => {
                exact(3)?;
                redefine_check(style)?;
                let mut v = Var::new(style, vec![rest[0].clone()]);
                if style == VarStyle::Vector {
                    let f = rest[0].trim();
                    if let Some(inner) = f.strip_prefix('[').and_then(|x| x.strip_suffix(']')) {
                        let mut c = Vec::new();
                        for item in inner.split(',') {
                            let item = item.trim();
                            if !expr::is_double(item) {
                                return Err(CmdError::at(
                                    format!("Expected floating point parameter instead of '{item}' in input script or data file"),
                                    item,
                                ));
                            }
                            c.push(expr::atof(item));
                        }
                        v.constant = Some(c);
                    }
                }
                self.vars.insert(name.to_string(), v);
            }
            VarStyle::Internal => {
                exact(3)?;
                redefine_check(style)?;
                if !expr::is_double(&rest[0]) {
                    return Err(CmdError::at(
                        format!(
                            "Expected floating point parameter instead of '{}' in input script or data file",
                            rest[0]
                        ),
                        rest[0].as_str(),
                    ));
                }
                let mut v = Var::new(style, Vec::new());
                v.dvalue = expr::atof(&rest[0]);
                self.vars.insert(name.to_string(), v);
            }
        }
        Ok(())
    }

    /// `next v1 v2 …`: advance; returns true when the (first) variable is exhausted, after
    /// deleting every exhausted one (the interpreter then skips the next `jump`).
    pub fn next(&mut self, names: &[String]) -> CmdResult<bool> {
        self.next_with_messages(names).map(|(f, _)| f)
    }

    /// `next`, also returning the lines LAMMPS prints for universe/uloop variables
    /// (`Increment via next: value N on partition 0`).
    pub fn next_with_messages(&mut self, names: &[String]) -> CmdResult<(bool, Vec<String>)> {
        if names.is_empty() {
            return Err(CmdError::new(
                "Illegal next command: expected at least 1 argument",
            ));
        }
        let mut style = None;
        for n in names {
            let Some(v) = self.vars.get(n) else {
                return Err(CmdError::at(
                    format!("Invalid variable '{n}' in next command"),
                    n.as_str(),
                ));
            };
            match style {
                None => style = Some(v.style),
                Some(s) if s != v.style => {
                    return Err(CmdError::at(
                        "All variables in next command must have same style",
                        n.as_str(),
                    ))
                }
                _ => {}
            }
            if !matches!(
                v.style,
                VarStyle::Index
                    | VarStyle::Loop
                    | VarStyle::World
                    | VarStyle::Universe
                    | VarStyle::File
            ) {
                return Err(CmdError::at(
                    format!(
                        "Invalid variable style with next command: {n} is {}-style",
                        v.style.name()
                    ),
                    n.as_str(),
                ));
            }
        }
        let mut flag = false;
        let mut msgs = Vec::new();
        for n in names {
            let Some(v) = self.vars.get_mut(n) else {
                continue;
            };
            v.which += 1;
            if v.universe && msgs.is_empty() {
                msgs.push(format!(
                    "Increment via next: value {} on partition 0",
                    v.which + 1
                ));
            }
            let count = match v.style {
                VarStyle::Loop => (v.lp.1 - v.lp.0 + 1).max(0) as usize,
                _ => v.values.len(),
            };
            if v.which >= count {
                flag = true;
                self.vars.remove(n);
            }
        }
        Ok((flag, msgs))
    }

    /// `next(v)` in a formula: the current value of a file-style variable, then advance.
    pub(crate) fn next_file_value(&mut self, name: &str) -> CmdResult<f64> {
        let Some(v) = self.vars.get_mut(name) else {
            return Err(CmdError::at(
                format!("Invalid variable name {name} in next() function in variable formula"),
                name,
            ));
        };
        if v.style != VarStyle::File {
            return Err(CmdError::at(
                "Invalid variable style in special function next",
                name,
            ));
        }
        let Some(s) = v.values.get(v.which) else {
            return Err(CmdError::new(format!(
                "File variable {name} has no more values"
            )));
        };
        let x = expr::atof(s);
        v.which += 1;
        Ok(x)
    }

    pub(crate) fn ast(&mut self, name: &str) -> CmdResult<(VarStyle, Rc<Expr>)> {
        let Some(v) = self.vars.get_mut(name) else {
            return Err(CmdError::new(format!("Variable {name} not found")));
        };
        if let Some(a) = &v.ast {
            return Ok((v.style, a.clone()));
        }
        let f = v.values.first().cloned().unwrap_or_default();
        let a = Rc::new(expr::parse(&f).map_err(|e| prefixed(name, e))?);
        v.ast = Some(a.clone());
        Ok((v.style, a))
    }

    fn eval_named(&mut self, name: &str, mode: Mode, env: &mut dyn EvalEnv) -> CmdResult<Val> {
        let (_, ast) = self.ast(name)?;
        if !self.in_progress.insert(name.to_string()) {
            return Err(CmdError::new(format!(
                "Variable {name}: has a circular dependency"
            )));
        }
        let r = Cx {
            vars: self,
            env,
            mode,
        }
        .eval(&ast);
        self.in_progress.remove(name);
        r.map_err(|e| prefixed(name, e))
    }

    /// Value of an equal-compatible variable at full precision.
    pub fn compute_equal(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<f64> {
        let Some(v) = self.vars.get(name) else {
            return Err(CmdError::at(format!("Variable {name} not found"), name));
        };
        match v.style {
            VarStyle::Internal => Ok(v.dvalue),
            VarStyle::Equal => match self.eval_named(name, Mode::Equal, env)? {
                Val::S(x) => Ok(x),
                Val::A(_) => Err(CmdError::new(format!(
                    "Variable {name}: equal-style formula gave per-atom values"
                ))),
            },
            VarStyle::Atom | VarStyle::Vector => Err(CmdError::at(
                format!(
                    "Variable {name} is {}-style, not equal-style",
                    v.style.name()
                ),
                name,
            )),
            _ => {
                let s = self.string_value(name, env)?;
                if expr::is_double(&s) {
                    Ok(expr::atof(&s))
                } else {
                    Err(CmdError::at(
                        format!("Variable {name}: Non-numeric variable value '{s}'"),
                        name,
                    ))
                }
            }
        }
    }

    /// Per-atom values of an atom-style variable (one per owned atom), over all atoms.
    pub fn compute_atom(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>> {
        self.compute_atom_in(name, env, None)
    }

    /// Per-atom values of an atom-style variable for the atoms `sel` selects (None: all), as
    /// Variable::compute_atom(ivar, igroup, ...) does for its caller's group. A formula with
    /// random() or normal() is evaluated atom by atom in index order, one draw per call per
    /// selected atom from the shared atom-style generator, with LAMMPS's evaluation order
    /// (eval_tree); atoms not selected get 0 and draw nothing. Other formulas are evaluated
    /// for all atoms at once (the values of unselected atoms are then left as computed).
    pub fn compute_atom_in(
        &mut self,
        name: &str,
        env: &mut dyn EvalEnv,
        sel: Option<&[bool]>,
    ) -> CmdResult<Vec<f64>> {
        let n = env.nlocal();
        let Some(style) = self.style(name) else {
            return Err(CmdError::at(format!("Variable {name} not found"), name));
        };
        if style != VarStyle::Atom {
            let x = self.compute_equal(name, env)?;
            return Ok(vec![x; n]);
        }
        let (_, ast) = self.ast(name)?;
        if expr::draws_random(&ast, self) {
            if !self.in_progress.insert(name.to_string()) {
                return Err(CmdError::new(format!(
                    "Variable {name}: has a circular dependency"
                )));
            }
            let r = (Cx {
                vars: self,
                env,
                mode: Mode::Atom,
            })
            .eval_per_atom(&ast, n, sel);
            self.in_progress.remove(name);
            return r.map_err(|e| prefixed(name, e));
        }
        match self.eval_named(name, Mode::Atom, env)? {
            Val::S(x) => Ok(vec![x; n]),
            Val::A(v) => Ok(v),
        }
    }

    /// Elements of a vector-style variable.
    pub fn compute_vector(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>> {
        let Some(v) = self.vars.get(name) else {
            return Err(CmdError::at(format!("Variable {name} not found"), name));
        };
        if v.style != VarStyle::Vector {
            return Err(CmdError::at(
                format!("Variable {name} is not vector-style"),
                name,
            ));
        }
        if let Some(c) = &v.constant {
            return Ok(c.clone());
        }
        match self.eval_named(name, Mode::Vector, env)? {
            Val::S(x) => Ok(vec![x]),
            Val::A(v) => Ok(v),
        }
    }

    /// Evaluate an equal-style formula text.
    pub fn eval_formula(&mut self, f: &str, env: &mut dyn EvalEnv) -> CmdResult<f64> {
        let ast = expr::parse(f)?;
        match (Cx {
            vars: self,
            env,
            mode: Mode::Equal,
        })
        .eval(&ast)?
        {
            Val::S(x) => Ok(x),
            Val::A(_) => Err(CmdError::new("Formula gave per-atom values")),
        }
    }

    /// `$x`, `${name}`, `$(expr)` substitution of a text (used by `fix print`), outside quotes.
    pub fn substitute(&mut self, text: &str, env: &mut dyn EvalEnv) -> CmdResult<String> {
        super::subst::substitute(text, self, env, &mut |_| {})
    }

    /// The string value of any variable as `${name}` gives it.
    pub fn string_value(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<String> {
        let Some(v) = self.vars.get(name) else {
            return Err(CmdError::at(
                format!("Substitution for illegal variable {name}"),
                name,
            ));
        };
        match v.style {
            VarStyle::Index | VarStyle::World | VarStyle::Universe | VarStyle::File => {
                Ok(v.values.get(v.which).cloned().unwrap_or_default())
            }
            VarStyle::String => Ok(v.values[0].clone()),
            VarStyle::Getenv => Ok(std::env::var(&v.values[0]).unwrap_or_default()),
            VarStyle::Loop => {
                let n = v.lp.0 + v.which as i64;
                Ok(if v.lp.2 > 0 {
                    format!("{n:0w$}", w = v.lp.2)
                } else {
                    n.to_string()
                })
            }
            VarStyle::Internal => Ok(format::fmt_g(v.dvalue, 15)),
            VarStyle::Equal => Ok(format::fmt_g(self.compute_equal(name, env)?, 15)),
            VarStyle::Format => {
                let (src, fmt) = (v.values[0].clone(), v.values[1].clone());
                let Some(s) = self.style(&src) else {
                    return Err(CmdError::at(
                        format!("Variable {name}: format variable {src} does not exist"),
                        src.as_str(),
                    ));
                };
                if !matches!(s, VarStyle::Equal | VarStyle::Internal) {
                    return Err(CmdError::new(format!(
                        "Variable {name}: format variable {src} has incompatible style"
                    )));
                }
                let x = self.compute_equal(&src, env)?;
                format::sprintf(&fmt, x).map_err(CmdError::new)
            }
            VarStyle::Vector => {
                let v = self.compute_vector(name, env)?;
                let items: Vec<String> = v.iter().map(|x| format::fmt_g(*x, 15)).collect();
                Ok(format!("[{}]", items.join(",")))
            }
            VarStyle::Atom => Err(CmdError::at(
                format!("Substitution for illegal variable {name}"),
                name,
            )
            .hint(
                "an atom-style variable has one value per atom; use it in dump or compute reduce",
            )),
        }
    }

    /// Define or overwrite an internal-style variable.
    pub fn set_internal(&mut self, name: &str, value: f64) {
        match self.vars.get_mut(name) {
            Some(v) if v.style == VarStyle::Internal => v.dvalue = value,
            _ => {
                let mut v = Var::new(VarStyle::Internal, Vec::new());
                v.dvalue = value;
                self.vars.insert(name.to_string(), v);
            }
        }
    }

    /// The formula (or first value) a variable was defined with, for messages and `info`.
    pub fn definition(&self, name: &str) -> Option<String> {
        self.vars.get(name).map(|v| v.values.join(" "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::NoEngine;

    fn def(v: &mut Variables, line: &str) -> CmdResult {
        let args: Vec<String> = line.split_whitespace().map(String::from).collect();
        v.define(&args, &mut NoEngine, &mut |s, vars, env| {
            super::super::subst::substitute(s, vars, env, &mut |_| {})
        })
    }

    #[test]
    fn precision_quirk() {
        let mut v = Variables::new();
        def(&mut v, "w equal 1/3").unwrap();
        def(&mut v, "w3 equal v_w*3").unwrap();
        assert_eq!(
            v.string_value("w3", &mut NoEngine).unwrap(),
            "0.999999999999999"
        );
        def(&mut v, "x equal 0.1").unwrap();
        def(&mut v, "y equal v_x*3").unwrap();
        let y = v.compute_equal("y", &mut NoEngine).unwrap();
        assert_eq!(format::fmt_g(y, 20), "0.30000000000000004441");
        assert_eq!(
            format::fmt_g(v.eval_formula("v_w*3", &mut NoEngine).unwrap(), 20),
            "0.99999999999999888978"
        );
    }

    #[test]
    fn styles_and_next() {
        let mut v = Variables::new();
        def(&mut v, "a index x y").unwrap();
        def(&mut v, "a index z").unwrap();
        assert_eq!(v.string_value("a", &mut NoEngine).unwrap(), "x");
        assert!(!v.next(&["a".into()]).unwrap());
        assert_eq!(v.string_value("a", &mut NoEngine).unwrap(), "y");
        assert!(v.next(&["a".into()]).unwrap());
        assert!(v.style("a").is_none());
        def(&mut v, "l loop 8 12 pad").unwrap();
        assert_eq!(v.string_value("l", &mut NoEngine).unwrap(), "08");
        assert!(def(&mut v, "l string q").is_err());
        def(&mut v, "c equal 1").unwrap();
        def(&mut v, "c equal c+").unwrap();
        assert!(v.compute_equal("c", &mut NoEngine).is_err());
        def(&mut v, "r equal v_r+1").unwrap();
        assert!(v
            .compute_equal("r", &mut NoEngine)
            .unwrap_err()
            .msg
            .contains("circular"));
    }

    #[test]
    fn ranmars_matches_lammps() {
        let mut r = RanMars::new(12345);
        assert_eq!(format::fmt_g(r.uniform(), 20), "0.86995309591293334961");
        assert_eq!(format::fmt_g(r.uniform(), 20), "0.010425925254821777344");
    }
}
