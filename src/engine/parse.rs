//! Numeric and yes/no arguments the way LAMMPS's numeric(), inumeric() and logical() take
//! them, with its error texts.

use crate::api::{CmdError, CmdResult};

/// Parse a float the way LAMMPS's numeric() accepts it.
pub fn parse_f64(word: &str) -> CmdResult<f64> {
    let w = word.trim();
    let ok = !w.is_empty()
        && w.chars().all(|c| c.is_ascii_digit() || "+-.eE".contains(c))
        && w.chars().any(|c| c.is_ascii_digit());
    match (ok, w.parse::<f64>()) {
        (true, Ok(v)) => Ok(v),
        _ => Err(CmdError::at(
            format!("Expected floating point parameter instead of '{word}' in input script or data file"),
            word,
        )),
    }
}

/// Parse an integer the way LAMMPS's inumeric() accepts it.
pub fn parse_i64(word: &str) -> CmdResult<i64> {
    word.trim().parse::<i64>().map_err(|_| {
        CmdError::at(
            format!("Expected integer parameter instead of '{word}' in input script or data file"),
            word,
        )
    })
}

/// Parse an integer the way LAMMPS's inumeric() does: a C int, so beyond ±2³¹ it is LAMMPS's
/// "out of range" (counts, periods and seeds; `parse_i64` takes bnumeric's 64-bit ones).
pub fn parse_int(word: &str) -> CmdResult<i64> {
    let v = parse_i64(word)?;
    if i32::try_from(v).is_err() {
        return Err(CmdError::at(
            format!(
                "Integer {} in input script or data file is out of range",
                word.trim()
            ),
            word,
        ));
    }
    Ok(v)
}

pub fn parse_usize(word: &str) -> CmdResult<usize> {
    let v = parse_i64(word)?;
    usize::try_from(v).map_err(|_| {
        CmdError::at(
            format!("Expected a non-negative integer instead of '{word}'"),
            word,
        )
    })
}

/// Parse a yes/no keyword value.
pub fn parse_bool(word: &str) -> CmdResult<bool> {
    match word {
        "yes" | "on" | "true" => Ok(true),
        "no" | "off" | "false" => Ok(false),
        _ => Err(CmdError::at(
            format!("Expected boolean parameter instead of '{word}' in input script"),
            word,
        )),
    }
}
