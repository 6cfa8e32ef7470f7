//! Wildcard expansion of value words (LAMMPS `utils::expand_args`): `c_ID[*]`, `f_ID[2*]`,
//! `c_ID[*3]`, `v_name[1*4]` become one word per index, before the command parses its values.
//! `mode_vector` (fix ave/time mode vector) expands a global array's columns instead of a
//! global vector's elements; per-atom and local arrays expand their columns in either mode.

use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use crate::input::variables::VarStyle;

/// The words with every wildcard reference expanded; a word that names nothing expandable is
/// kept as it is (the command then reports it).
pub fn expand_args(sim: &Sim, words: &[String], mode_vector: bool) -> CmdResult<Vec<String>> {
    let mut out = Vec::with_capacity(words.len());
    for w in words {
        match wildcard(w) {
            Some((kind, id, wc, tail)) => match nmax(sim, kind, id, wc, mode_vector)? {
                Some(n) => {
                    let (lo, hi) = bounds(wc, 1, n)?;
                    for k in lo..=hi {
                        out.push(format!("{kind}_{id}[{k}]{tail}"));
                    }
                }
                None => out.push(w.clone()),
            },
            None => out.push(w.clone()),
        }
    }
    Ok(out)
}

/// `[cfv]_ID[range]tail` with a `*` in the range: (kind, ID, range, tail).
fn wildcard(w: &str) -> Option<(char, &str, &str, &str)> {
    let kind = w.chars().next()?;
    if !matches!(kind, 'c' | 'f' | 'v') || w.as_bytes().get(1) != Some(&b'_') {
        return None;
    }
    let open = w.find('[')?;
    let close = open + 1 + w[open + 1..].find(']')?;
    let id = &w[2..open];
    let wc = &w[open + 1..close];
    let id_ok = !id.is_empty() && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let wc_ok = wc.contains('*') && wc.chars().all(|c| c.is_ascii_digit() || c == '*');
    (id_ok && wc_ok && wc.matches('*').count() == 1).then(|| (kind, id, wc, &w[close + 1..]))
}

/// How far the wildcard of `kind_id` reaches, None if it names nothing expandable.
fn nmax(sim: &Sim, kind: char, id: &str, wc: &str, vector: bool) -> CmdResult<Option<usize>> {
    Ok(match kind {
        'c' => sim
            .find_compute(id)
            .and_then(|k| sim.computes[k].as_ref())
            .and_then(|c| {
                if !vector && c.vector_len() > 0 {
                    Some(c.vector_len())
                } else if vector && c.array_cols() > 0 {
                    Some(c.array_cols())
                } else if let Some(n @ 1..) = c.peratom_cols() {
                    Some(n)
                } else if let Some(n @ 1..) = c.local_cols() {
                    Some(n)
                } else {
                    None
                }
            }),
        'f' => sim
            .find_fix(id)
            .and_then(|k| sim.fixes[k].as_ref())
            .and_then(|f| {
                if !vector && f.vector_len() > 0 {
                    Some(f.vector_len())
                } else if vector && f.array_cols() > 0 {
                    Some(f.array_cols())
                } else {
                    None
                }
            }),
        _ => {
            // a vector-style variable expands in mode scalar only, and only over a closed range
            if vector || sim.var_style(id) != Some(VarStyle::Vector) {
                None
            } else {
                let (_, hi) = bounds(wc, 1, i32::MAX as usize)?;
                (hi < i32::MAX as usize).then_some(hi)
            }
        }
    })
}

/// LAMMPS `utils::bounds`: `*`, `i*`, `*j`, `i*j` (or a plain number) within nmin..=nmax.
pub fn bounds(s: &str, nmin: usize, nmax: usize) -> CmdResult<(usize, usize)> {
    if s.is_empty()
        || !s
            .chars()
            .all(|c| c.is_ascii_digit() || c == '*' || c == '-')
    {
        return Err(CmdError::at(format!("Invalid range string: {s}"), s));
    }
    let num = |t: &str| -> i64 { t.parse::<i64>().unwrap_or(0) };
    let (lo, hi) = match s.find('*') {
        None => (num(s), num(s)),
        Some(_) if s.len() == 1 => (nmin as i64, nmax as i64),
        Some(0) => (nmin as i64, num(&s[1..])),
        Some(p) if p + 1 == s.len() => (num(&s[..p]), nmax as i64),
        Some(p) => (num(&s[..p]), num(&s[p + 1..])),
    };
    if lo <= 0 || hi <= 0 {
        return Err(CmdError::at(format!("Invalid range string: {s}"), s));
    }
    let (lo, hi) = (lo as usize, hi as usize);
    if lo < nmin {
        Err(CmdError::at(
            format!("Numeric index {lo} is out of bounds ({nmin}-{nmax})"),
            s,
        ))
    } else if hi > nmax {
        Err(CmdError::at(
            format!("Numeric index {hi} is out of bounds ({nmin}-{nmax})"),
            s,
        ))
    } else if lo > hi {
        Err(CmdError::at(
            format!("Numeric index {lo} is out of bounds ({nmin}-{hi})"),
            s,
        ))
    } else {
        Ok((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::{bounds, wildcard};

    #[test]
    fn bounds_like_lammps() {
        assert_eq!(bounds("*", 1, 4).unwrap(), (1, 4));
        assert_eq!(bounds("2*", 1, 4).unwrap(), (2, 4));
        assert_eq!(bounds("*3", 1, 4).unwrap(), (1, 3));
        assert_eq!(bounds("2*3", 1, 4).unwrap(), (2, 3));
        assert!(bounds("*5", 1, 4)
            .unwrap_err()
            .msg
            .contains("Numeric index 5 is out of bounds (1-4)"));
        assert!(bounds("0*", 1, 4).is_err());
    }

    #[test]
    fn wildcard_words() {
        assert_eq!(wildcard("c_a[*]"), Some(('c', "a", "*", "")));
        assert_eq!(wildcard("f_x1[2*]"), Some(('f', "x1", "2*", "")));
        assert_eq!(wildcard("c_a[2]"), None);
        assert_eq!(wildcard("x_a[*]"), None);
    }
}
