//! References in formulas: `v_name` (by the referenced variable's style), `c_ID`/`f_ID`
//! (global or per-atom), and the group, special (`sum` … `next`) and feature (`is_*`,
//! `extract_setting`) functions.

use super::eval::{b, err, Cx, BOX_ERR};
use super::parse::{atof, is_double};
use super::{Mode, Val, VarStyle, GROUP_FUNCS};
use crate::api::{CmdError, CmdResult};

impl Cx<'_> {
    pub(super) fn reference(&mut self, k: char, id: &str, idx: Option<usize>) -> CmdResult<Val> {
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
                    self.env.compute_global(id, idx)
                } else {
                    self.env.fix_global(id, idx)
                };
                // a vector-style formula takes a global vector whole (a scalar first, as LAMMPS)
                if let (Err(e), Mode::Vector, None) = (&v, self.mode, idx) {
                    return match self.env.global_vector(k, id, None) {
                        Some(Ok(vec)) => Ok(Val::A(vec)),
                        _ => Err(e.clone()),
                    };
                }
                Ok(Val::S(v?))
            }
        }
    }

    /// `c_ID[i][j]` / `f_ID[i][j]`: an element of a global array.
    pub(super) fn reference2(&mut self, k: char, id: &str, i: usize, j: usize) -> CmdResult<Val> {
        if !self.env.box_exists() {
            return Err(CmdError::at(BOX_ERR, format!("{k}_{id}")));
        }
        let v = if k == 'c' {
            self.env.compute_array(id, i, j)?
        } else {
            self.env.fix_array(id, i, j)?
        };
        Ok(Val::S(v))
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
                    let m = if self.mode == Mode::Vector {
                        "vector"
                    } else {
                        "equal"
                    };
                    return Err(CmdError::at(
                        format!("Atom-style variable in {m}-style variable formula"),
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
                    None => Err(err("Invalid index into vector-style variable")),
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

    pub(super) fn call(&mut self, name: &str, args: &[String]) -> CmdResult<Val> {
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
                    && super::super::names::INPUT_COMMANDS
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
