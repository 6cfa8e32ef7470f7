//! `$x`, `${name}`, `$(expr)` and `$(expr:fmt)` substitution, left to right, outside quotes,
//! not recursive (an inserted value is never scanned again), as `Input::substitute` does it.

use super::expr::{eval_formula, VarScope};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::format::{self, valid_float_format};

/// Substitute `text`. After each substitution `progress` gets the line as it stands (LAMMPS
/// echoes that when substituting a command line).
pub fn substitute(
    text: &str,
    vars: &mut dyn VarScope,
    env: &mut dyn EvalEnv,
    progress: &mut dyn FnMut(&str),
) -> CmdResult<String> {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    // 0: none, 1: single, 2: double, 3: triple
    let mut quote = 0u8;
    while let Some(c) = rest.chars().next() {
        if c == '$' && quote == 0 {
            let after = &rest[1..];
            let (value, beyond) = if let Some(body) = after.strip_prefix('{') {
                let Some(end) = body.find('}') else {
                    return Err(CmdError::at("Invalid variable name", rest)
                        .hint("'${' without a closing '}'"));
                };
                let name = &body[..end];
                (lookup(name, vars, env)?, &body[end + 1..])
            } else if let Some(body) = after.strip_prefix('(') {
                let mut depth = 0i32;
                let mut end = None;
                for (k, ch) in body.char_indices() {
                    match ch {
                        '(' => depth += 1,
                        ')' if depth == 0 => {
                            end = Some(k);
                            break;
                        }
                        ')' => depth -= 1,
                        _ => {}
                    }
                }
                let Some(end) = end else {
                    return Err(CmdError::at("Invalid immediate variable", rest)
                        .hint("'$(' without a matching ')'"));
                };
                let mut formula = &body[..end];
                let mut fmt = "%.20g";
                if let Some(p) = formula.rfind(':') {
                    if formula[p + 1..].starts_with('%') {
                        fmt = &formula[p + 1..];
                        formula = &formula[..p];
                    }
                }
                if !valid_float_format(fmt) {
                    return Err(CmdError::at("Incorrect conversion in format string", fmt)
                        .hint("immediate variables take a %f, %e or %g format with a precision, e.g. $(v_x:%.3f)"));
                }
                let v = eval_formula(formula, vars, env)?;
                let s = format::sprintf(fmt, v).map_err(|e| CmdError::at(e, fmt))?;
                // lmp formats an immediate into a buffer of 256 bytes
                let s = format::truncate(s, 255);
                (s, &body[end + 1..])
            } else {
                let mut it = after.char_indices();
                match it.next() {
                    Some((_, ch)) => {
                        let n = ch.len_utf8();
                        (lookup(&after[..n], vars, env)?, &after[n..])
                    }
                    None => {
                        return Err(CmdError::new("Substitution for illegal variable ")
                            .hint("a '$' at the end of a line names no variable"))
                    }
                }
            };
            out.push_str(&value);
            rest = beyond;
            let mut shown = out.clone();
            shown.push_str(rest);
            progress(&shown);
            continue;
        }
        if quote == 0 {
            unmatched(rest)?;
            if rest.starts_with("\"\"\"") {
                quote = 3;
                out.push_str("\"\"");
                rest = &rest[2..];
            } else if c == '"' {
                quote = 2;
            } else if c == '\'' {
                quote = 1;
            }
        } else if quote == 3 && rest.starts_with("\"\"\"") {
            quote = 0;
            out.push_str("\"\"");
            rest = &rest[2..];
        } else if (quote == 2 && c == '"') || (quote == 1 && c == '\'') {
            quote = 0;
        }
        let c = rest.chars().next().unwrap_or(' ');
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    Ok(out)
}

/// LAMMPS refuses a quote that opens and is never closed in the text it substitutes.
fn unmatched(rest: &str) -> CmdResult {
    let (what, close, open_len) = if rest.starts_with("\"\"\"") {
        ("triple", "\"\"\"", 3)
    } else if rest.starts_with('"') {
        ("double", "\"", 1)
    } else if rest.starts_with('\'') {
        ("single", "'", 1)
    } else {
        return Ok(());
    };
    if rest[open_len..].contains(close) {
        Ok(())
    } else {
        Err(CmdError::new(format!("Unmatched {what} quote in command"))
            .hint("every quote needs its closing quote on the same input line"))
    }
}

fn lookup(name: &str, vars: &mut dyn VarScope, env: &mut dyn EvalEnv) -> CmdResult<String> {
    if vars.style(name).is_none() {
        let mut e = CmdError::at(format!("Substitution for illegal variable {name}"), name);
        let names = vars.names();
        if let Some(s) = crate::api::suggest(name, names.iter().map(String::as_str)) {
            e = e.hint(format!("did you mean '{s}'?"));
        } else {
            e = e.hint(format!("variable '{name}' is not defined"));
        }
        return Err(e);
    }
    vars.string_value(name, env)
}
