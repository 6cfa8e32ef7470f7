//! Variables (placeholder; replaced by the input layer).
use crate::api::{CmdError, CmdResult, EvalEnv};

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

#[derive(Default)]
pub struct Variables {}

impl Variables {
    pub fn new() -> Self {
        Variables {}
    }
    pub fn style(&self, _name: &str) -> Option<VarStyle> {
        None
    }
    /// Value of an equal-compatible variable at full precision.
    pub fn compute_equal(&mut self, name: &str, _env: &mut dyn EvalEnv) -> CmdResult<f64> {
        Err(CmdError::new(format!("Variable {name} not found")))
    }
    /// Per-atom values of an atom-style variable (one per owned atom).
    pub fn compute_atom(&mut self, name: &str, _env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>> {
        Err(CmdError::new(format!("Variable {name} not found")))
    }
    /// Evaluate an equal-style formula text.
    pub fn eval_formula(&mut self, f: &str, _env: &mut dyn EvalEnv) -> CmdResult<f64> {
        Err(CmdError::new(format!("cannot evaluate {f}")))
    }
    /// `$x`, `${name}`, `$(expr)` substitution of a text (used by `fix print`).
    pub fn substitute(&mut self, text: &str, _env: &mut dyn EvalEnv) -> CmdResult<String> {
        Ok(text.to_string())
    }
    /// The string value of any variable as `${name}` gives it.
    pub fn string_value(&mut self, name: &str, _env: &mut dyn EvalEnv) -> CmdResult<String> {
        Err(CmdError::new(format!("Variable {name} not found")))
    }
    /// Define or overwrite an internal-style variable.
    pub fn set_internal(&mut self, _name: &str, _value: f64) {}
}
