//! The value of a variable of each style: formulas evaluated (equal, atom, vector), `${name}`
//! strings, and the table as the evaluator's `VarScope`.

use super::{expr, prefixed, VarStyle, Variables};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::format;
use crate::input::expr::{Cx, Expr, Mode, Val, VarScope};
use std::rc::Rc;

impl Variables {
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
        // Variable::compute_vector: once per timestep
        let step = env.ntimestep();
        if let Some((s, v)) = self.vcache.borrow().get(name) {
            if *s == step {
                return Ok(v.clone());
            }
        }
        let (_, ast) = self.ast(name)?;
        if !self.in_progress.insert(name.to_string()) {
            return Err(CmdError::new(format!(
                "Variable {name}: has a circular dependency"
            )));
        }
        let random = expr::draws_random(&ast, self);
        let mut cx = Cx {
            vars: self,
            env,
            mode: Mode::Vector,
        };
        // the tree's length (size_tree_vector), then its value element by element: each
        // random()/normal() draws once per element, in element order
        let r = cx.vector_len(&ast).and_then(|n| {
            if n == 0 {
                // LAMMPS builds the tree (and reports what is wrong in it) before sizing it
                cx.eval(&ast)?;
                return Err(CmdError::new("Vector-style variable has zero length"));
            }
            if random {
                return cx.eval_per_atom(&ast, n, None);
            }
            match cx.eval(&ast)? {
                Val::S(x) => Ok(vec![x; n]),
                Val::A(v) => Ok(v),
            }
        });
        self.in_progress.remove(name);
        let v = r.map_err(|e| prefixed(name, e))?;
        self.vcache
            .borrow_mut()
            .insert(name.to_string(), (step, v.clone()));
        Ok(v)
    }

    /// Evaluate an equal-style formula text.
    pub fn eval_formula(&mut self, f: &str, env: &mut dyn EvalEnv) -> CmdResult<f64> {
        expr::eval_formula(f, self, env)
    }

    /// `$x`, `${name}`, `$(expr)` substitution of a text (used by `fix print`), outside quotes.
    pub fn substitute(&mut self, text: &str, env: &mut dyn EvalEnv) -> CmdResult<String> {
        crate::input::subst::substitute(text, self, env, &mut |_| {})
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
                // lmp keeps a format-style value in a buffer of 64 bytes
                let s = format::sprintf(&fmt, x).map_err(|e| CmdError::at(e, fmt.as_str()))?;
                Ok(format::truncate(s, 63))
            }
            VarStyle::Vector => {
                let v = self.compute_vector(name, env)?;
                let items: Vec<String> = v.iter().map(|x| format::fmt_shortest(*x)).collect();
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
}

/// The evaluator's view of the table; each method is the inherent one of the same name.
impl VarScope for Variables {
    fn style(&self, name: &str) -> Option<VarStyle> {
        Variables::style(self, name)
    }
    fn names(&self) -> Vec<String> {
        Variables::names(self)
    }
    fn ast(&mut self, name: &str) -> CmdResult<(VarStyle, Rc<Expr>)> {
        Variables::ast(self, name)
    }
    fn compute_equal(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<f64> {
        Variables::compute_equal(self, name, env)
    }
    fn compute_atom(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>> {
        Variables::compute_atom(self, name, env)
    }
    fn compute_vector(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<Vec<f64>> {
        Variables::compute_vector(self, name, env)
    }
    fn string_value(&mut self, name: &str, env: &mut dyn EvalEnv) -> CmdResult<String> {
        Variables::string_value(self, name, env)
    }
    fn next_file_value(&mut self, name: &str) -> CmdResult<f64> {
        Variables::next_file_value(self, name)
    }
    fn draw_equal(&self, normal: bool, a: f64, b: f64, seed: f64) -> CmdResult<f64> {
        Variables::draw_equal(self, normal, a, b, seed)
    }
    fn atom_rng_seeded(&self) -> bool {
        Variables::atom_rng_seeded(self)
    }
    fn seed_atom(&self, seed: f64) -> CmdResult {
        Variables::seed_atom(self, seed)
    }
    fn draw_atom(&self, normal: bool, a: f64, b: f64) -> CmdResult<f64> {
        Variables::draw_atom(self, normal, a, b)
    }
}
