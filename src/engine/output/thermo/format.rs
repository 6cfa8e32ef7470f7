//! Thermo line layout: the fields of the current style, their C formats (LAMMPS
//! Thermo::init precedence: per-column, int/float, line, then the style's default), the header
//! and the text of one thermo line.

use super::keywords::{cpu_now, field_value, header_of, VType};
use super::{words, LineStyle};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use crate::format;

/// Fields with their types: keywords plus Volume for non-custom styles with a changing box.
pub(super) fn fields(sim: &Sim) -> Vec<(String, String, VType)> {
    let th = &sim.thermo;
    let mut v: Vec<(String, String, VType)> = th
        .keywords
        .iter()
        .enumerate()
        .map(|(i, kw)| {
            let (h, t) =
                header_of(kw).map_or((kw.clone(), VType::Float), |(h, t)| (h.to_string(), t));
            let h = th.colname.get(i).cloned().flatten().unwrap_or(h);
            (kw.clone(), h, t)
        })
        .collect();
    if th.style != "custom" && sim.domain.nonperiodic_shrink() {
        v.push(("vol".into(), "Volume".into(), VType::Float));
    }
    v
}

/// The per-field formats (LAMMPS Thermo::init).
fn formats(sim: &Sim, f: &[(String, String, VType)]) -> Vec<String> {
    let th = &sim.thermo;
    let line_tokens: Vec<String> = th.format_line.as_deref().map(words).unwrap_or_default();
    let nf = f.len();
    let mut out = Vec::with_capacity(nf);
    for (i, (_, head, t)) in f.iter().enumerate() {
        let mut s = String::new();
        if th.line == LineStyle::Multi && i % 3 == 0 {
            s.push('\n');
        }
        if th.line == LineStyle::Yaml && i == 0 {
            s.push_str("  - [");
        }
        let user_line = line_tokens.get(i).cloned();
        let this = if let Some(c) = th.format_col.get(i).cloned().flatten() {
            c
        } else if *t == VType::Float {
            th.format_float.clone().or(user_line).unwrap_or_else(|| {
                match th.line {
                    LineStyle::One => "% -14.8g",
                    LineStyle::Multi => "%14.4f",
                    LineStyle::Yaml => "%.15g",
                }
                .to_string()
            })
        } else {
            th.format_int.clone().or(user_line).unwrap_or_else(|| {
                match th.line {
                    LineStyle::One => "%10d ",
                    LineStyle::Multi => "%14d",
                    LineStyle::Yaml => "%d",
                }
                .to_string()
            })
        };
        match th.line {
            LineStyle::One => s += &format!("{this} "),
            LineStyle::Yaml => s += &format!("{this}, "),
            LineStyle::Multi => s += &format!("{head:<8} = {this} "),
        }
        out.push(s);
    }
    if let Some(last) = out.last_mut() {
        match th.line {
            LineStyle::One | LineStyle::Multi => {
                last.pop();
            }
            LineStyle::Yaml => last.push(']'),
        }
        last.push('\n');
    }
    out
}

/// Header text (one/yaml; nothing for multi).
pub fn header_text(sim: &Sim) -> String {
    let f = fields(sim);
    match sim.thermo.line {
        LineStyle::Multi => String::new(),
        LineStyle::Yaml => {
            let mut h = String::from("---\nkeywords: [");
            for (_, head, _) in &f {
                h += &format!("'{head}', ");
            }
            h + "]\ndata:\n"
        }
        LineStyle::One => {
            let mut h = String::new();
            for (_, head, t) in &f {
                match t {
                    VType::Float => h += &format!("{head:^14} "),
                    VType::Int => h += &format!("{head:^11} "),
                }
            }
            h.pop();
            h + "\n"
        }
    }
}

/// Format one value with a C format that holds one conversion plus literal text.
fn cfmt(fmt: &str, v: f64) -> CmdResult<String> {
    format::sprintf(fmt, v)
        .map_err(|e| CmdError::new(format!("Invalid thermo format '{fmt}': {e}")))
}

/// The thermo line(s) for the current step.
pub fn line_text(sim: &mut Sim, first: bool) -> CmdResult<String> {
    let f = fields(sim);
    let fm = formats(sim, &f);
    let mut line = String::new();
    if sim.thermo.line == LineStyle::Multi {
        let cpu = if first { 0.0 } else { cpu_now(sim) };
        line += &format!(
            "------------ Step {:>14} ----- CPU = {:>12} (sec) -------------",
            sim.ntimestep,
            format::fmt_g(cpu, 7)
        );
    }
    for (k, (kw, _, t)) in f.iter().enumerate() {
        let v = field_value(sim, kw, first)?;
        let v = if *t == VType::Int { v.trunc() } else { v };
        line += &cfmt(&fm[k], v)?;
    }
    Ok(line)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_one_default() {
        let sim = Sim::new();
        assert_eq!(
            header_text(&sim),
            "   Step          Temp          E_pair         E_mol          TotEng         Press     \n"
        );
    }
}
