//! The variable table of the input language (owned here: which variables exist, their style
//! and values, the redefinition rules, `next`). Every style LAMMPS has that makes sense in one
//! partition: index, loop, world, universe, uloop, string, getenv, file, format, equal, atom,
//! vector, internal.
//!
//! `define` is the `variable` command, `eval` the value of each style (formulas, `${name}`
//! strings) and the table's `VarScope` for the evaluator, `random` the generators of
//! `random()` and `normal()`.

mod define;
mod eval;
mod random;
#[cfg(test)]
mod tests;

pub use super::expr::VarStyle;
pub use random::{ranmars_checked, RanMars, RandomGens};

use super::expr::{self, Expr};
use crate::api::{CmdError, CmdResult};
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::rc::Rc;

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

#[derive(Default, Clone)]
pub struct Variables {
    vars: HashMap<String, Var>,
    in_progress: HashSet<String>,
    /// Shared by every copy (the engine's snapshots and the interpreter's table), as LAMMPS has
    /// one `Variable` instance whose generators persist across evaluations.
    random: Rc<RefCell<RandomGens>>,
    /// Vector-style values by name with the step they were evaluated on, shared by every
    /// copy: LAMMPS evaluates a vector-style variable once per timestep (`vecs[i].currentstep`).
    vcache: Rc<RefCell<HashMap<String, (u64, Vec<f64>)>>>,
}

fn is_id(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// LAMMPS's print_var_error: an error met while evaluating variable `name` says so, once (the
/// innermost variable names itself: "Variable b: …" stays as it is inside `a`), also before
/// messages that begin with the word "Variable" ("Variable a: Variable evaluation before …").
fn prefixed(name: &str, mut e: CmdError) -> CmdError {
    let named = e.msg.strip_prefix("Variable ").is_some_and(|r| {
        r.split_once(": ")
            .is_some_and(|(v, _)| !v.is_empty() && is_id(v))
    });
    if !named {
        e.msg = format!("Variable {name}: {}", e.msg);
    }
    e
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
