//! The formula grammar (nom 8): text to `Expr`, and C's `atof` / LAMMPS's `is_double` for
//! numbers met in formulas and variable values.

use super::{BOp, Cmp, Expr, UOp, MATH_FUNCS};
use crate::api::{CmdError, CmdResult};
use nom::branch::alt;
use nom::bytes::complete::{tag, take_while, take_while1};
use nom::character::complete::{char as nchar, multispace0, satisfy};
use nom::combinator::{opt, recognize};
use nom::sequence::pair;
use nom::{IResult, Parser};

type PRes<'a, T> = IResult<&'a str, T>;

/// Parentheses nested deeper than this are refused (lmp itself overflows its stack near
/// 50,000; 5,000 work there and here).
pub const MAX_NESTING: usize = 10_000;
/// Deepest recursion the evaluator may need (`eval_depth`, in right-operand levels of about
/// 450 bytes of stack each, measured): 5,000 take some 2.3 MiB of the 8 MiB main thread.
pub const MAX_DEPTH: usize = 5_000;
/// What one level of function-call nesting costs in those units (measured: 1.9 KiB).
const CALL_LEVEL: usize = 4;
/// Nesting up to this depth is parsed on the caller's stack; deeper on a thread of its own.
const INLINE_NESTING: usize = 64;
/// Stack a parser thread gets per level of nesting (the grammar's frames per level, measured
/// at under 2 KiB in release builds, with room to spare for debug builds).
const STACK_PER_LEVEL: usize = 8 << 10;

/// Parse a whole formula.
pub fn parse(text: &str) -> CmdResult<Expr> {
    let depth = nesting(text);
    if depth <= INLINE_NESTING {
        return parse_here(text);
    }
    if depth > MAX_NESTING {
        return Err(
            CmdError::new("Variable formula is nested too deeply").hint(format!(
                "{depth} levels of parentheses; at most {MAX_NESTING} are allowed"
            )),
        );
    }
    // The grammar recurses once per level of parentheses: deep formulas get a stack that
    // fits them instead of overflowing the caller's.
    let owned = text.to_string();
    let stack = (1 << 20) + depth * STACK_PER_LEVEL;
    match std::thread::Builder::new()
        .stack_size(stack)
        .spawn(move || parse_here(&owned))
    {
        Ok(h) => h
            .join()
            .unwrap_or_else(|_| Err(CmdError::new("Invalid syntax in variable formula"))),
        Err(e) => Err(CmdError::new(format!(
            "Cannot parse a formula nested {depth} deep: {e}"
        ))),
    }
}

/// Deepest nesting of parentheses in a text.
fn nesting(text: &str) -> usize {
    let (mut d, mut max) = (0usize, 0usize);
    for c in text.bytes() {
        match c {
            b'(' => {
                d += 1;
                max = max.max(d);
            }
            b')' => d = d.saturating_sub(1),
            _ => {}
        }
    }
    max
}

/// How deep evaluating `e` recurses: operator chains along first operands are evaluated in
/// a loop, every other operand nests: a right operand one level, a function argument
/// `CALL_LEVEL`.
pub fn eval_depth(e: &Expr) -> usize {
    let mut max = 0;
    let mut work = vec![(e, 0usize)];
    while let Some((n, d)) = work.pop() {
        max = max.max(d);
        match n {
            Expr::Unary(_, a) => work.push((a, d)),
            Expr::Bin(_, a, c) => {
                work.push((a, d));
                work.push((c, d + 1));
            }
            Expr::Math(_, args) => work.extend(args.iter().map(|a| (a, d + CALL_LEVEL))),
            _ => {}
        }
    }
    max
}

fn parse_here(text: &str) -> CmdResult<Expr> {
    match expr(text) {
        Ok((rest, e)) => {
            let rest = rest.trim_start();
            if rest.is_empty() {
                let depth = eval_depth(&e);
                if depth > MAX_DEPTH {
                    return Err(CmdError::new("Variable formula is nested too deeply").hint(
                        format!(
                            "its operands nest {depth} levels deep (a function call counts \
                             {CALL_LEVEL}); at most {MAX_DEPTH} are allowed"
                        ),
                    ));
                }
                Ok(e)
            } else {
                Err(syntax_error(rest))
            }
        }
        Err(nom::Err::Failure(e)) | Err(nom::Err::Error(e)) => {
            if e.code == nom::error::ErrorKind::TooLarge {
                return Err(out_of_range(e.input));
            }
            Err(syntax_error(e.input))
        }
        Err(nom::Err::Incomplete(_)) => Err(syntax_error("")),
    }
}

/// A number that is no finite, normal double (lmp aborts on it: `std::stod` throws).
fn out_of_range(at: &str) -> CmdError {
    // the number's text: digits and dots, then an exponent with its sign
    let b = at.as_bytes();
    let mut n = 0;
    while n < b.len() && (b[n].is_ascii_digit() || b[n] == b'.') {
        n += 1;
    }
    if n < b.len() && (b[n] == b'e' || b[n] == b'E') {
        n += 1;
        if n < b.len() && (b[n] == b'+' || b[n] == b'-') {
            n += 1;
        }
        while n < b.len() && b[n].is_ascii_digit() {
            n += 1;
        }
    }
    let shown: String = at[..n].chars().take(40).collect();
    CmdError::at(
        format!("Number {shown} is out of range in variable formula"),
        shown.as_str(),
    )
    .hint("a double holds magnitudes from about 2.2e-308 to 1.8e308")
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
    level(i, &[("||", BOp::Or), ("|^", BOp::Cmp(Cmp::Xor))], and_expr)
}
fn and_expr(i: &str) -> PRes<'_, Expr> {
    level(i, &[("&&", BOp::And)], eq_expr)
}
fn eq_expr(i: &str) -> PRes<'_, Expr> {
    level(
        i,
        &[("==", BOp::Cmp(Cmp::Eq)), ("!=", BOp::Cmp(Cmp::Ne))],
        cmp_expr,
    )
}
fn cmp_expr(i: &str) -> PRes<'_, Expr> {
    level(
        i,
        &[
            ("<=", BOp::Cmp(Cmp::Le)),
            (">=", BOp::Cmp(Cmp::Ge)),
            ("<", BOp::Cmp(Cmp::Lt)),
            (">", BOp::Cmp(Cmp::Gt)),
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
    // a run of prefix operators is read in a loop (100,000 of them must not recurse)
    let mut ops = Vec::new();
    let mut i = i;
    loop {
        let (r, _) = multispace0(i)?;
        if let Some(r) = r.strip_prefix('-') {
            ops.push(UOp::Neg);
            i = r;
        } else if r.starts_with('!') && !r.starts_with("!=") {
            // `!` must not be the start of `!=`
            ops.push(UOp::Not);
            i = &r[1..];
        } else {
            i = r;
            break;
        }
    }
    let (r, mut e) = primary(i)?;
    for op in ops.into_iter().rev() {
        e = Expr::Unary(op, Box::new(e));
    }
    Ok((r, e))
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
    let start = i;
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
    let v = atof(text);
    // what std::stod refuses: overflow to inf, and underflow below the normal range
    if v.is_infinite() || (v != 0.0 && !v.is_normal()) || (v == 0.0 && has_nonzero_digit(text)) {
        return Err(nom::Err::Failure(nom::error::Error::new(
            start,
            nom::error::ErrorKind::TooLarge,
        )));
    }
    Ok((i, Expr::Num(v)))
}

/// Whether the mantissa of a number's text has a digit other than 0.
fn has_nonzero_digit(text: &str) -> bool {
    let m = text.split(['e', 'E']).next().unwrap_or("");
    m.bytes().any(|c| (b'1'..=b'9').contains(&c))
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
                if r.starts_with('[') && k != 'v' {
                    let (r2, m) = bracket_int(r).map_err(to_failure)?;
                    if m < 1 {
                        return Err(nom::Err::Failure(nom::error::Error::new(
                            r,
                            nom::error::ErrorKind::Verify,
                        )));
                    }
                    return Ok((r2, Expr::Ref2(k, id.to_string(), n as usize, m as usize)));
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

#[cfg(test)]
mod tests {
    use super::*;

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
