//! `$x`, `${name}`, `$(expr)` and `$(expr:fmt)` substitution, left to right, outside quotes,
//! not recursive (an inserted value is never scanned again), as `Input::substitute` does it.

use super::variables::{valid_float_format, Variables};
use crate::api::{CmdError, CmdResult, EvalEnv};
use crate::format;

/// Substitute `text`. After each substitution `progress` gets the line as it stands (LAMMPS
/// echoes that when substituting a command line).
pub fn substitute(
    text: &str,
    vars: &mut Variables,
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
                let v = vars.eval_formula(formula, env)?;
                let s = format::sprintf(fmt, v).map_err(|e| CmdError::at(e, fmt))?;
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

fn lookup(name: &str, vars: &mut Variables, env: &mut dyn EvalEnv) -> CmdResult<String> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::NoEngine;

    fn sub(vars: &mut Variables, s: &str) -> CmdResult<String> {
        substitute(s, vars, &mut NoEngine, &mut |_| {})
    }

    #[test]
    fn forms() {
        let mut v = Variables::new();
        v.set_index("a", vec!["2".into()]);
        v.set_index("s", vec!["${a}".into()]);
        assert_eq!(
            sub(&mut v, "x $abc ${a} '$a' \"${a}\"").unwrap(),
            "x 2bc 2 '$a' \"${a}\""
        );
        assert_eq!(sub(&mut v, "$(1/3)").unwrap(), "0.33333333333333331483");
        assert_eq!(sub(&mut v, "$(1/3:%.3f)").unwrap(), "0.333");
        assert_eq!(sub(&mut v, "$((1+2)*3)").unwrap(), "9");
        assert_eq!(sub(&mut v, "${s}").unwrap(), "${a}");
        assert_eq!(
            sub(&mut v, "\"\"\"$a\"\"\" $a").unwrap(),
            "\"\"\"$a\"\"\" 2"
        );
        assert!(sub(&mut v, "${b").is_err());
        assert!(sub(&mut v, "$(1").is_err());
        assert!(sub(&mut v, "$").is_err());
        assert!(sub(&mut v, "$(1:%d)").is_err());
        assert!(sub(&mut v, "${zz}")
            .unwrap_err()
            .msg
            .contains("illegal variable zz"));
    }

    #[test]
    fn progress_lines() {
        let mut v = Variables::new();
        v.set_index("a", vec!["1".into()]);
        let mut seen = Vec::new();
        substitute("p $a $a", &mut v, &mut NoEngine, &mut |s| {
            seen.push(s.to_string())
        })
        .unwrap();
        assert_eq!(seen, vec!["p 1 $a", "p 1 1"]);
    }
}
