//! `if` conditions: LAMMPS's separate Boolean grammar (numbers or strings, no arithmetic).

use super::parse::atof;
use super::Cmp;
use crate::api::{CmdError, CmdResult};

fn err(msg: &str) -> CmdError {
    CmdError::new(msg)
}
fn b(x: bool) -> f64 {
    if x {
        1.0
    } else {
        0.0
    }
}

#[derive(Debug, Clone, PartialEq)]
enum BTok {
    Open,
    Close,
    Op(&'static str),
    Num(f64),
    Str(String),
}

const BOOL_ERR: &str = "Invalid Boolean syntax in if command";

fn btokens(s: &str) -> CmdResult<Vec<BTok>> {
    let mut v = Vec::new();
    let c: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
            continue;
        }
        let two: String = c[i..(i + 2).min(c.len())].iter().collect();
        if ch == '(' {
            v.push(BTok::Open);
            i += 1;
        } else if ch == ')' {
            v.push(BTok::Close);
            i += 1;
        } else if let Some(op) = ["<=", ">=", "==", "!=", "&&", "||", "|^"]
            .into_iter()
            .find(|o| *o == two)
        {
            v.push(BTok::Op(op));
            i += 2;
        } else if let Some(op) = ["<", ">", "!"].into_iter().find(|o| o.starts_with(ch)) {
            v.push(BTok::Op(op));
            i += 1;
        } else if "=&|".contains(ch) {
            return Err(err(BOOL_ERR));
        } else if ch.is_ascii_digit() || ch == '.' || ch == '-' {
            // a number as LAMMPS scans it: one lead character, digits and dots, an exponent
            let st = i;
            i += 1;
            while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
                i += 1;
            }
            if i < c.len() && (c[i] == 'e' || c[i] == 'E') {
                i += 1;
                if i < c.len() && (c[i] == '+' || c[i] == '-') {
                    i += 1;
                }
                while i < c.len() && c[i].is_ascii_digit() {
                    i += 1;
                }
            }
            let w: String = c[st..i].iter().collect();
            v.push(BTok::Num(atof(&w)));
        } else if ch.is_ascii_alphabetic() {
            // a string: a letter, then letters, digits, '_' and '/' (lmp 22Jul2025)
            let st = i;
            i += 1;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_' || c[i] == '/') {
                i += 1;
            }
            v.push(BTok::Str(c[st..i].iter().collect()));
        } else {
            return Err(err(BOOL_ERR).hint(format!(
                "'{ch}' cannot start a number or a string here (strings start with a letter)"
            )));
        }
    }
    Ok(v)
}

#[derive(Debug, Clone)]
enum BVal {
    N(f64),
    S(String),
}

struct BParser {
    t: Vec<BTok>,
    p: usize,
}

impl BParser {
    fn peek_op(&self) -> Option<&'static str> {
        match self.t.get(self.p) {
            Some(BTok::Op(o)) => Some(o),
            _ => None,
        }
    }
    fn level(&mut self, lvl: usize) -> CmdResult<BVal> {
        const LEVELS: [&[&str]; 4] = [
            &["||", "|^"],
            &["&&"],
            &["==", "!="],
            &["<", "<=", ">", ">="],
        ];
        if lvl == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.level(lvl + 1)?;
        while let Some(op) = self.peek_op().filter(|o| LEVELS[lvl].contains(o)) {
            self.p += 1;
            let rhs = self.level(lvl + 1)?;
            lhs = bool_bin(op, lhs, rhs)?;
        }
        Ok(lhs)
    }
    fn unary(&mut self) -> CmdResult<BVal> {
        match self.t.get(self.p).cloned() {
            Some(BTok::Op("!")) => {
                self.p += 1;
                match self.unary()? {
                    BVal::N(x) => Ok(BVal::N(b(x == 0.0))),
                    BVal::S(_) => Err(err("If command boolean can only operate on numbers")),
                }
            }
            Some(BTok::Open) => {
                self.p += 1;
                let v = self.level(0)?;
                if self.t.get(self.p) != Some(&BTok::Close) {
                    return Err(err(BOOL_ERR));
                }
                self.p += 1;
                Ok(v)
            }
            Some(BTok::Num(x)) => {
                self.p += 1;
                Ok(BVal::N(x))
            }
            Some(BTok::Str(s)) => {
                self.p += 1;
                Ok(BVal::S(s))
            }
            _ => Err(err(BOOL_ERR)),
        }
    }
}

fn bool_bin(op: &str, a: BVal, c: BVal) -> CmdResult<BVal> {
    match (a, c) {
        (BVal::N(x), BVal::N(y)) => {
            let r = match op {
                "&&" => x != 0.0 && y != 0.0,
                "||" => x != 0.0 || y != 0.0,
                _ => Cmp::parse(op).unwrap_or(Cmp::Xor).holds(x, y),
            };
            Ok(BVal::N(b(r)))
        }
        (BVal::S(x), BVal::S(y)) if op == "==" || op == "!=" => {
            Ok(BVal::N(b((x == y) == (op == "=="))))
        }
        (BVal::S(_), BVal::S(_)) => Err(err("If command boolean can only operate on numbers")),
        (BVal::S(x), _) | (_, BVal::S(x)) => Err(CmdError::new(BOOL_ERR).hint(format!(
            "'{x}' is not a number (if conditions do no arithmetic: use $(…) for that)"
        ))),
    }
}

/// Evaluate an `if`/`elif` condition.
pub fn eval_boolean(s: &str) -> CmdResult<f64> {
    let t = btokens(s)?;
    let mut p = BParser { t, p: 0 };
    let v = p.level(0)?;
    if p.p != p.t.len() {
        return Err(err(BOOL_ERR));
    }
    match v {
        BVal::N(x) => Ok(x),
        BVal::S(_) => Err(err("If command boolean cannot be a single string")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn booleans() {
        assert_eq!(eval_boolean("1 < 2").unwrap(), 1.0);
        assert_eq!(eval_boolean("abc == abc").unwrap(), 1.0);
        assert_eq!(eval_boolean("abc != abd").unwrap(), 1.0);
        assert_eq!(eval_boolean("(1 < 2) && !(0)").unwrap(), 1.0);
        assert_eq!(eval_boolean("-1.5e0 < -1").unwrap(), 1.0);
        assert!(eval_boolean("2 > 1+1").is_err());
        assert!(eval_boolean("a < b").is_err());
        assert!(eval_boolean("1 = 1").is_err());
    }
}
