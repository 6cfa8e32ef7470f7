//! The `variable` command: parse a definition, check it as LAMMPS does, and enter it into
//! the table (or leave an existing one, by LAMMPS's redefinition rules).

use super::{expr, is_id, Var, VarStyle, Variables};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::format::valid_format_style;

impl Variables {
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
        self.vcache.borrow_mut().remove(name);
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
                    // lmp reads a formula that opens with '[' as a literal vector
                    if f.starts_with('[') && !f.ends_with(']') {
                        return Err(CmdError::at(
                            format!(
                                "Vector variable formula lacks opening or closing brace: {}",
                                shown(f)
                            ),
                            rest[0].as_str(),
                        ));
                    }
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
                            let x = expr::atof(item);
                            if !x.is_finite() {
                                return Err(CmdError::at(
                                    format!("Floating point number {item} in input script or data file is out of range"),
                                    item,
                                ));
                            }
                            c.push(x);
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
}

/// At most 40 characters of a user's text, for a message.
fn shown(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_string()
    } else {
        format!("{}...", s.chars().take(40).collect::<String>())
    }
}
